load("@rules_cc//cc:defs.bzl", "cc_library", "cc_test")

package(default_visibility = ["//visibility:public"])

# A Sequence whose frames are simulated on demand (lidar + radar along a route).
# Ground-truth, calibration and clock errors of a real benchmark.
cc_library(
    name = "ground_truth_error",
    srcs = ["ground_truth_error.cc"],
    hdrs = ["ground_truth_error.h"],
    deps = [
        "//core/geometry",
        "//sensors/boreas:types",
        "//sim/world:random",
    ],
)

cc_test(
    name = "ground_truth_error_test",
    srcs = ["ground_truth_error_test.cc"],
    deps = [
        ":ground_truth_error",
        ":sequence",
        "//sim/route",
        "//tests/support:shared_data",
        "//third_party:doctest_main",
    ],
)

cc_library(
    name = "sequence",
    srcs = ["simulated_sequence.cc"],
    hdrs = ["simulated_sequence.h"],
    deps = [
        ":ground_truth_error",
        "//core/base:result",
        "//sensors/sequence",
        "//sim/lidar",
        "//sim/radar",
        "//sim/radar:world_scene",
        "//sim/route",
        "//sim/weather",
        "//sim/world",
    ],
)

cc_test(
    name = "simulated_sequence_test",
    srcs = ["simulated_sequence_test.cc"],
    deps = [
        ":sequence",
        "//sensors/radar",
        "//sensors/sequence:boreas_folder",
        "//sensors/sequence:write_sequence",
        "//tests/support:shared_data",
        "//third_party:doctest_main",
    ],
)

# Renders a sequence's frames ahead of its reader on worker threads (whiteout sim).
cc_library(
    name = "read_ahead_sequence",
    srcs = ["read_ahead_sequence.cc"],
    hdrs = ["read_ahead_sequence.h"],
    linkopts = ["-pthread"],
    deps = ["//sensors/sequence"],
)

cc_test(
    name = "read_ahead_sequence_test",
    srcs = ["read_ahead_sequence_test.cc"],
    deps = [
        ":read_ahead_sequence",
        ":sequence",
        "//sensors/sequence:boreas_folder",
        "//sensors/sequence:write_sequence",
        "//tests/support:shared_data",
        "//third_party:doctest_main",
        "@tbb",
    ],
)
