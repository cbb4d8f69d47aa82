load("@rules_cc//cc:defs.bzl", "cc_binary", "cc_library", "cc_test")

package(default_visibility = ["//eval/report:__subpackages__"])

# Turns a text asset into a C++ string_view (the page's script, styles and Chart.js).
cc_binary(
    name = "embed_file",
    srcs = ["embed_file.cc"],
)

cc_library(
    name = "json_writer",
    srcs = ["json_writer.cc"],
    hdrs = ["json_writer.h"],
    deps = ["@fmt"],
)

cc_test(
    name = "json_writer_test",
    size = "small",
    srcs = ["json_writer_test.cc"],
    deps = [":json_writer", "//third_party:doctest_main"],
)
