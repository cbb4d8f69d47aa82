load("@rules_cc//cc:defs.bzl", "cc_library", "cc_test")

package(default_visibility = ["//visibility:public"])

# Radar and lidar sensor models (bins, range, azimuths, timing), the checks every scan
# must pass against its model, and per-point lidar time from azimuth.
cc_library(
    name = "sensor_model",
    srcs = ["sensor_model.cc"],
    hdrs = ["sensor_model.h"],
    deps = [
        "//core/base:result",
        "//sensors/boreas:types",
    ],
)

# sensors.yaml: a sequence folder's own sensor description.
cc_library(
    name = "sensors_yaml",
    srcs = ["sensors_yaml.cc"],
    hdrs = ["sensors_yaml.h"],
    deps = [
        ":sensor_model",
        "//core/base:result",
        "@yaml_cpp",
    ],
)

cc_test(
    name = "sensor_model_test",
    size = "small",
    srcs = ["sensor_model_test.cc"],
    deps = [
        ":sensor_model",
        ":sensors_yaml",
        "//tests/support:test_dir",
        "//third_party:doctest_main",
    ],
)
