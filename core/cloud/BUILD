load("@rules_cc//cc:defs.bzl", "cc_library")

package(default_visibility = ["//visibility:public"])

cc_library(
    name = "point_cloud",
    hdrs = ["point_cloud.h"],
    deps = ["@eigen"],
)
