# whiteout: all-weather mapping and localization with lidar and radar.
# Crates: //core, //sensors, //sim, //eval, //apps; end-to-end tests in //tests.
exports_files(["whiteout"])
