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
