load("@rules_cc//cc:defs.bzl", "cc_library", "cc_test")

package(default_visibility = ["//sensors/sequence:__subpackages__"])

# Picks the ground-truth row of each frame stamp.
cc_library(
    name = "match_poses",
    srcs = ["match_poses.cc"],
    hdrs = ["match_poses.h"],
    deps = [
        "//core/base:result",
        "//sensors/boreas:types",
    ],
)

cc_test(
    name = "match_poses_test",
    size = "small",
    srcs = ["match_poses_test.cc"],
    deps = [":match_poses", "//third_party:doctest_main"],
)

# `<t_us><ext>` scan files of a folder, listed by stamp.
cc_library(
    name = "list_stamps",
    srcs = ["list_stamps.cc"],
    hdrs = ["list_stamps.h"],
    deps = [
        "//core/base:result",
        "//sensors/boreas/internal:file_io",
    ],
)
