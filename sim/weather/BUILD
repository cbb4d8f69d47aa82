load("@rules_cc//cc:defs.bzl", "cc_library", "cc_test")

package(default_visibility = ["//visibility:public"])

cc_library(
    name = "weather",
    srcs = ["weather.cc"],
    hdrs = ["weather.h"],
    deps = ["//core/base:result"],
)

cc_library(
    name = "lidar_weather",
    srcs = ["lidar_weather.cc"],
    hdrs = ["lidar_weather.h"],
    deps = [
        ":weather",
        "//sim/world:random",
    ],
)

cc_test(
    name = "lidar_weather_test",
    srcs = ["lidar_weather_test.cc"],
    deps = [
        ":lidar_weather",
        "//third_party:doctest_main",
    ],
)

cc_test(
    name = "weather_test",
    srcs = ["weather_test.cc"],
    deps = [
        ":weather",
        "//third_party:doctest_main",
    ],
)
