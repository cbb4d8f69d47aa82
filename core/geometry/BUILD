load("@rules_cc//cc:defs.bzl", "cc_library", "cc_test")

package(default_visibility = ["//visibility:public"])

cc_library(
    name = "geometry",
    srcs = [
        "so3.cc",
        "se3.cc",
        "se2.cc",
        "boreas_convention.cc",
    ],
    hdrs = [
        "so3.h",
        "se3.h",
        "se2.h",
        "boreas_convention.h",
    ],
    deps = ["@eigen"],
)

cc_test(
    name = "so3_test",
    srcs = ["so3_test.cc"],
    deps = [":geometry", "//third_party:doctest_main"],
)

cc_test(
    name = "se3_test",
    srcs = ["se3_test.cc"],
    deps = [":geometry", "//third_party:doctest_main"],
)

cc_test(
    name = "se2_test",
    srcs = ["se2_test.cc"],
    deps = [":geometry", "//third_party:doctest_main"],
)

cc_test(
    name = "boreas_convention_test",
    srcs = ["boreas_convention_test.cc"],
    deps = [
        ":geometry",
        "//tests/support:shared_data",
        "//third_party:doctest_main",
    ],
)
