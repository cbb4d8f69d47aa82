load("@rules_cc//cc:defs.bzl", "cc_library", "cc_test")

package(default_visibility = ["//apps:__subpackages__", "//tests:__subpackages__"])

# YAML overrides of the modules' config structs and the effective-config writer.
cc_library(
    name = "config_yaml",
    srcs = ["config_yaml.cc"],
    hdrs = ["config_yaml.h"],
    deps = [
        "//core/base:atomic_file",
        "//core/base:result",
        "@eigen",
        "@yaml_cpp",
    ],
)

cc_test(
    name = "config_yaml_test",
    srcs = ["config_yaml_test.cc"],
    deps = [":config_yaml", "//third_party:doctest_main"],
)

cc_library(
    name = "odometry_runner",
    srcs = [
        "odometry_config.cc",
        "odometry_runner.cc",
    ],
    hdrs = [
        "config_binders.h",
        "odometry_config.h",
        "odometry_runner.h",
    ],
    deps = [
        ":config_yaml",
        "//core/base:result",
        "//core/cloud:point_cloud",
        "//core/cloud:voxel_hash_map",
        "//core/estimation:ct_icp",
        "//core/geometry",
        "//eval:stamped_pose",
        "//sensors/lidar",
        "//sensors/radar",
        "//sensors/sequence",
    ],
)

cc_test(
    name = "odometry_config_test",
    srcs = ["odometry_config_test.cc"],
    deps = [":odometry_runner", "//third_party:doctest_main"],
)

cc_library(
    name = "simulated_odometry",
    srcs = ["simulated_odometry.cc"],
    hdrs = [
        "cached_sequence.h",
        "simulated_odometry.h",
    ],
    deps = [
        ":odometry_runner",
        "//eval:odometry_benchmark",
        "//eval:odometry_ground_truth",
        "//sensors/sequence",
    ],
)

# Teach: odometry building the topometric map (vertices every 10 m / 30 deg, submaps).
cc_library(
    name = "teach_runner",
    srcs = ["teach_runner.cc"],
    hdrs = ["teach_runner.h"],
    deps = [
        ":odometry_runner",
        "//core/map",
        "//sensors/sequence",
    ],
)

# Repeat: odometry plus localization against the closest map vertex (three pipelines).
cc_library(
    name = "repeat_runner",
    srcs = ["repeat_runner.cc"],
    hdrs = ["repeat_runner.h"],
    deps = [
        ":odometry_runner",
        ":teach_runner",
        "//core/cloud:voxel_hash_map",
        "//core/estimation:icp",
        "//core/map",
        "//eval:localization_file",
        "//sensors/sequence",
    ],
)

cc_test(
    name = "repeat_runner_test",
    srcs = ["repeat_runner_test.cc"],
    deps = [
        ":repeat_runner",
        "//third_party:doctest_main",
    ],
)
