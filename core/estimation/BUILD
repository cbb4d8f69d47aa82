load("@rules_cc//cc:defs.bzl", "cc_binary", "cc_library", "cc_test")

package(default_visibility = ["//visibility:public"])

cc_library(
    name = "lie_series",
    srcs = ["internal/lie_series.cc"],
    hdrs = ["internal/lie_series.h"],
    visibility = ["//visibility:private"],
    deps = ["//core/geometry"],
)

cc_library(
    name = "wnoa_trajectory",
    srcs = ["wnoa_trajectory.cc"],
    hdrs = ["wnoa_trajectory.h"],
    deps = [
        ":lie_series",
        "//core/geometry",
        "@eigen",
    ],
)

cc_test(
    name = "wnoa_trajectory_test",
    srcs = ["wnoa_trajectory_test.cc"],
    deps = [
        ":lie_series",
        ":wnoa_trajectory",
        "//third_party:doctest_main",
    ],
)
