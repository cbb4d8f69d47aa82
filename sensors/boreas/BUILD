load("@rules_cc//cc:defs.bzl", "cc_library", "cc_test")

package(default_visibility = ["//visibility:public"])

# The in-memory form of every Boreas file. Readers and writers build on these.
cc_library(
    name = "types",
    hdrs = [
        "calibration.h",
        "lidar_scan.h",
        "pose.h",
        "radar_scan.h",
    ],
    deps = ["//core/geometry"],
)

# lidar/<timestamp_us>.bin
cc_library(
    name = "lidar_bin",
    srcs = ["lidar_bin.cc"],
    hdrs = ["lidar_bin.h"],
    deps = [
        ":types",
        "//core/base:result",
        "//sensors/boreas/internal:file_io",
    ],
)

cc_test(
    name = "lidar_bin_test",
    size = "small",
    srcs = ["lidar_bin_test.cc"],
    deps = [":lidar_bin", "//third_party:doctest_main"],
)
