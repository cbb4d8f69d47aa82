load("@rules_cc//cc:defs.bzl", "cc_library", "cc_test")

package(default_visibility = ["//visibility:public"])

# Bare float32 x y z intensity clouds: KITTI-style (interleaved) and Oxford (planar) .bin.
cc_library(
    name = "float_cloud_bin",
    srcs = ["float_cloud_bin.cc"],
    hdrs = ["float_cloud_bin.h"],
    deps = [
        "//core/base:result",
        "//sensors/boreas:types",
        "//sensors/model:sensor_model",
    ],
)

cc_test(
    name = "float_cloud_bin_test",
    size = "small",
    srcs = ["float_cloud_bin_test.cc"],
    deps = [
        ":float_cloud_bin",
        "//tests/support:test_dir",
        "//third_party:doctest_main",
    ],
)

# An 8-bit grey PNG (polar radar images of RADIATE and MulRan) with errors naming the file.
cc_library(
    name = "gray8_png",
    srcs = ["gray8_png.cc"],
    hdrs = ["gray8_png.h"],
    deps = [
        "//core/base:result",
        "@opencv",
    ],
)
