load("@rules_cc//cc:defs.bzl", "cc_library")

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
