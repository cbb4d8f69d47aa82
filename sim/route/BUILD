load("@rules_cc//cc:defs.bzl", "cc_library", "cc_test")

package(default_visibility = ["//visibility:public"])

# Continuous trajectories (real Boreas ground truth or synthetic splines) and the
# sensor frame times along them.
cc_library(
    name = "route",
    srcs = [
        "route.cc",
        "trajectory.cc",
    ],
    hdrs = [
        "route.h",
        "trajectory.h",
    ],
    deps = [
        "//core/base:result",
        "//core/geometry",
        "//sensors/boreas:types",
        "//sensors/boreas:calib_file",
        "//sensors/boreas:pose_csv",
    ],
)

cc_test(
    name = "trajectory_test",
    srcs = ["trajectory_test.cc"],
    deps = [
        ":route",
        "//third_party:doctest_main",
    ],
)

cc_test(
    name = "route_test",
    srcs = ["route_test.cc"],
    deps = [
        ":route",
        "//sensors/boreas:pose_csv",
        "//tests/support:shared_data",
        "//third_party:doctest_main",
    ],
)
