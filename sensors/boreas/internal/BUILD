load("@rules_cc//cc:defs.bzl", "cc_library", "cc_test")

package(default_visibility = [
    "//sensors/boreas:__subpackages__",
    "//sensors/sequence:__subpackages__",
])

# Whole-file reads, temp-then-rename writes, and `<timestamp_us>.<ext>` names.
cc_library(
    name = "file_io",
    srcs = ["file_io.cc"],
    hdrs = ["file_io.h"],
    deps = ["//core/base:result"],
)

cc_test(
    name = "file_io_test",
    size = "small",
    srcs = ["file_io_test.cc"],
    deps = [
        "//tests/support:test_dir",":file_io", "//third_party:doctest_main"],
)
