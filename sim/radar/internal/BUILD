load("@rules_cc//cc:defs.bzl", "cc_library")

package(default_visibility = ["//sim/radar:__subpackages__"])

cc_library(
    name = "fast_random",
    hdrs = ["fast_random.h"],
)
