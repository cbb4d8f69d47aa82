load("@rules_cc//cc:defs.bzl", "cc_library", "cc_test")

package(default_visibility = ["//visibility:public"])

cc_library(
    name = "result",
    hdrs = ["result.h"],
)

cc_test(
    name = "result_test",
    srcs = ["result_test.cc"],
    deps = [":result", "//third_party:doctest_main"],
)
