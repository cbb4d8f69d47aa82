load("@rules_cc//cc:defs.bzl", "cc_library", "cc_test")

package(default_visibility = ["//visibility:public"])

cc_library(
    name = "sequence",
    hdrs = ["sequence.h"],
    deps = [
        "//core/base:result",
        "//sensors/boreas:types",
    ],
)

# A Boreas folder on disk as a Sequence.
cc_library(
    name = "boreas_folder",
    srcs = ["boreas_folder.cc"],
    hdrs = ["boreas_folder.h"],
    deps = [
        ":sequence",
        "//core/base:result",
        "//sensors/boreas:calib_file",
        "//sensors/boreas:lidar_bin",
        "//sensors/boreas:pose_csv",
        "//sensors/boreas:radar_png",
        "//sensors/boreas/internal:file_io",
        "//sensors/sequence/internal:match_poses",
    ],
)

cc_test(
    name = "boreas_folder_test",
    size = "small",
    srcs = ["boreas_folder_test.cc"],
    deps = [
        "//tests/support:test_dir",
        ":boreas_folder",
        "//sensors/boreas:calib_file",
        "//sensors/boreas:lidar_bin",
        "//sensors/boreas:pose_csv",
        "//sensors/boreas:radar_png",
        "//tests/support:shared_data",
        "//third_party:doctest_main",
    ],
)

# Any Sequence written out as a Boreas folder.
cc_library(
    name = "write_sequence",
    srcs = ["write_sequence.cc"],
    hdrs = ["write_sequence.h"],
    deps = [
        ":sequence",
        "//core/base:atomic_file",
        "//core/base:result",
        "//core/base:stale_work_folders",
        "//sensors/boreas:calib_file",
        "//sensors/boreas:lidar_bin",
        "//sensors/boreas:pose_csv",
        "//sensors/boreas:radar_png",
        "//sensors/sequence/internal:match_poses",
    ],
)

cc_test(
    name = "write_sequence_test",
    size = "small",
    srcs = ["write_sequence_test.cc"],
    deps = [
        "//tests/support:test_dir",
        ":boreas_folder",
        ":write_sequence",
        "//sensors/boreas:pose_csv",
        "//tests/support:shared_data",
        "//third_party:doctest_main",
    ],
)
