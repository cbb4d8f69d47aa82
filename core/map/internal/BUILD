load("@rules_cc//cc:defs.bzl", "cc_library")

# core/map's private pieces: the submap byte format and number formatting.
cc_library(
    name = "internal",
    srcs = ["submap_file.cc"],
    hdrs = [
        "format.h",
        "submap_file.h",
    ],
    visibility = ["//core/map:__subpackages__"],
    deps = [
        "//core/base:result",
        "//core/cloud:point_cloud",
    ],
)

# Synthetic teach/repeat graphs for the tests.
cc_library(
    name = "test_chain",
    testonly = True,
    hdrs = ["test_chain.h"],
    visibility = ["//core/map:__subpackages__"],
    deps = [
        "//core/geometry",
        "//core/map",
    ],
)
