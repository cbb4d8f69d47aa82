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
        "//sensors/model:sensor_model",
        "//sensors/model:sensors_yaml",
        "//sensors/sequence/internal:list_stamps",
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
        "//sensors/model:sensors_yaml",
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
        "//sensors/model:sensors_yaml",
        "//sensors/sequence/internal:match_poses",
    ],
)

cc_test(
    name = "write_sequence_test",
    size = "small",
    srcs = ["write_sequence_test.cc"],
    deps = [
        ":boreas_folder",
        ":write_sequence",
        "//sensors/boreas:pose_csv",
        "//tests/support:dead_process",
        "//tests/support:shared_data",
        "//tests/support:test_dir",
        "//third_party:doctest_main",
    ],
)

# An Oxford Radar RobotCar folder (radar PNG, planar velodyne .bin) as a Sequence.
cc_library(
    name = "oxford_folder",
    srcs = ["oxford_folder.cc"],
    hdrs = ["oxford_folder.h"],
    deps = [
        ":sequence",
        "//core/base:result",
        "//sensors/boreas:calib_file",
        "//sensors/boreas:radar_png",
        "//sensors/boreas/internal:file_io",
        "//sensors/formats:float_cloud_bin",
        "//sensors/model:sensor_model",
        "//sensors/model:sensors_yaml",
        "//sensors/sequence/internal:list_stamps",
    ],
)

cc_test(
    name = "oxford_folder_test",
    size = "small",
    srcs = ["oxford_folder_test.cc"],
    deps = [
        ":open_sequence",
        ":oxford_folder",
        "//sensors/boreas:calib_file",
        "//sensors/boreas:radar_png",
        "//tests/support:test_dir",
        "//third_party:doctest_main",
    ],
)

# A MulRan folder (bare polar radar PNG, KITTI-style Ouster .bin, global_pose.csv) as a Sequence.
cc_library(
    name = "mulran_folder",
    srcs = ["mulran_folder.cc"],
    hdrs = ["mulran_folder.h"],
    deps = [
        ":sequence",
        "//core/base:result",
        "//core/geometry",
        "//sensors/boreas:calib_file",
        "//sensors/formats:float_cloud_bin",
        "//sensors/model:sensor_model",
        "//sensors/model:sensors_yaml",
        "//sensors/mulran",
        "//sensors/sequence/internal:list_stamps",
    ],
)

cc_test(
    name = "mulran_folder_test",
    size = "small",
    srcs = ["mulran_folder_test.cc"],
    deps = [
        ":mulran_folder",
        ":open_sequence",
        "//sensors/boreas:calib_file",
        "//sensors/mulran",
        "//tests/support:test_dir",
        "//third_party:doctest_main",
    ],
)

# OpenSequence: detects a folder's dataset (Boreas, RADIATE, Oxford, MulRan) and opens it.
cc_library(
    name = "open_sequence",
    srcs = ["open_sequence.cc"],
    hdrs = ["open_sequence.h"],
    deps = [
        ":boreas_folder",
        ":mulran_folder",
        ":oxford_folder",
        ":sequence",
        "//core/base:result",
        "//sensors/radiate:radiate_folder",
    ],
)

cc_test(
    name = "open_sequence_test",
    size = "small",
    srcs = ["open_sequence_test.cc"],
    deps = [
        ":open_sequence",
        "//tests/support:shared_data",
        "//tests/support:test_dir",
        "//third_party:doctest_main",
    ],
)
