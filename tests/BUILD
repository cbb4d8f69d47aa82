load("@rules_cc//cc:defs.bzl", "cc_test")

# End-to-end tests across crates; unit tests sit beside their code.

# Simulator -> Sequence interface -> preprocessing -> CT-ICP -> devkit metric, in memory,
# on a short window of the real 2021-08-05 Glen Shields drive.
cc_test(
    name = "simulated_odometry_test",
    size = "large",
    srcs = ["simulated_odometry_test.cc"],
    deps = [
        "//apps/runner:simulated_odometry",
        "//sim/route",
        "//sim/sequence",
        "//tests/support:shared_data",
        "//third_party:doctest_main",
    ],
)
