# End-to-end tests across crates live here; unit tests sit beside their code.
