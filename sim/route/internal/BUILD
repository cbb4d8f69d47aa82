load("@rules_cc//cc:defs.bzl", "cc_library")

package(default_visibility = ["//sim/route:__subpackages__"])

cc_library(
    name = "gt_files",
    srcs = ["gt_files.cc"],
    hdrs = ["gt_files.h"],
    deps = [
        "//core/base:result",
        "//core/geometry",
        "//sensors/boreas:types",
    ],
)
