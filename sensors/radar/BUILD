load("@rules_cc//cc:defs.bzl", "cc_binary", "cc_library", "cc_test")

package(default_visibility = ["//visibility:public"])

# Radar preprocessing: CA/GO-CFAR and BFAR per azimuth, peak detection, polar to Cartesian.
cc_library(
    name = "radar",
    srcs = [
        "cfar.cc",
        "radar_detect.cc",
        "radar_detect_config.cc",
    ],
    hdrs = [
        "cfar.h",
        "radar_detect.h",
        "radar_detect_config.h",
    ],
    deps = [
        "//core/base:result",
        "//core/cloud:point_cloud",
        "//sensors/boreas:types",
        "@eigen",
        "@tbb",
    ],
)

cc_test(
    name = "cfar_test",
    srcs = ["cfar_test.cc"],
    deps = [":radar", "//third_party:doctest_main"],
)

cc_test(
    name = "radar_detect_test",
    srcs = ["radar_detect_test.cc"],
    deps = [":radar", "//third_party:doctest_main"],
)

cc_binary(
    name = "detect_bench",
    srcs = ["detect_bench.cc"],
    tags = ["whiteout_bench"],
    deps = [
        ":radar",
        "//core/base:run_timer",
    ],
)
