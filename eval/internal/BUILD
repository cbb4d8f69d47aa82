load("@rules_cc//cc:defs.bzl", "cc_library", "cc_test")

package(default_visibility = ["//eval:__subpackages__"])

cc_library(
    name = "text_fields",
    srcs = ["text_fields.cc"],
    hdrs = ["text_fields.h"],
)

cc_test(
    name = "text_fields_test",
    srcs = ["text_fields_test.cc"],
    deps = [":text_fields", "//third_party:doctest_main"],
)

cc_library(
    name = "block_tridiagonal",
    srcs = ["block_tridiagonal.cc"],
    hdrs = ["block_tridiagonal.h"],
    deps = ["//core/base:result", "@eigen"],
)

cc_test(
    name = "block_tridiagonal_test",
    size = "small",
    srcs = ["block_tridiagonal_test.cc"],
    deps = [":block_tridiagonal", "//third_party:doctest_main"],
)
