load("@rules_cc//cc:defs.bzl", "cc_library")

package(default_visibility = ["//visibility:public"])

cc_library(
    name = "sequence",
    hdrs = ["sequence.h"],
    deps = [
        "//core/base:result",
        "//sensors/boreas:types",
    ],
)
