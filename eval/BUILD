load("@rules_cc//cc:defs.bzl", "cc_library", "cc_test")

package(default_visibility = ["//visibility:public"])

cc_library(
    name = "stamped_pose",
    hdrs = ["stamped_pose.h"],
    deps = ["//core/geometry"],
)

# The devkit's odometry prediction file (<sequence>.txt): reader and writer.
cc_library(
    name = "odometry_file",
    srcs = ["odometry_file.cc"],
    hdrs = ["odometry_file.h"],
    deps = [
        ":stamped_pose",
        "//core/base:atomic_file",
        "//core/base:result",
        "//eval/internal:text_fields",
        "@eigen",
        "@fmt",
    ],
)

cc_test(
    name = "odometry_file_test",
    size = "small",
    srcs = ["odometry_file_test.cc"],
    deps = [":odometry_file", "//third_party:doctest_main"],
)

# WNOA interpolation of predicted poses to ground-truth times.
cc_library(
    name = "trajectory_interpolation",
    srcs = ["trajectory_interpolation.cc"],
    hdrs = ["trajectory_interpolation.h"],
    deps = [
        ":stamped_pose",
        "//core/base:result",
        "//core/estimation:wnoa_trajectory",
        "//core/geometry",
        "//eval/internal:block_tridiagonal",
        "@eigen",
        "@fmt",
    ],
)

cc_test(
    name = "trajectory_interpolation_test",
    size = "small",
    srcs = ["trajectory_interpolation_test.cc"],
    deps = [
        ":trajectory_interpolation",
        "//core/estimation:wnoa_trajectory",
        "//third_party:doctest_main",
    ],
)

# KITTI-style drift over 100..800 m segments, SE(3) and SE(2).
cc_library(
    name = "odometry_metric",
    srcs = ["odometry_metric.cc"],
    hdrs = ["odometry_metric.h"],
    deps = [
        "//core/base:result",
        "//core/geometry",
        "@fmt",
    ],
)

cc_test(
    name = "odometry_metric_test",
    size = "small",
    srcs = ["odometry_metric_test.cc"],
    deps = [":odometry_metric", "//third_party:doctest_main"],
)

# Ground truth T_vi from a Boreas folder (lidar cropped to camera span, or radar in SE(2)).
cc_library(
    name = "odometry_ground_truth",
    srcs = ["odometry_ground_truth.cc"],
    hdrs = ["odometry_ground_truth.h"],
    deps = [
        ":odometry_metric",
        ":stamped_pose",
        "//core/base:result",
        "//core/geometry",
        "//eval/internal:text_fields",
        "//sensors/boreas:calib_file",
        "//sensors/boreas:pose_csv",
        "//sensors/boreas:types",
    ],
)

cc_test(
    name = "odometry_ground_truth_test",
    size = "small",
    srcs = ["odometry_ground_truth_test.cc"],
    deps = [
        ":odometry_ground_truth",
        "//sensors/boreas:pose_csv",
        "//tests/support:shared_data",
        "//third_party:doctest_main",
    ],
)

# Prediction folder against a root of Boreas folders; per-sequence and mean drift.
cc_library(
    name = "odometry_benchmark",
    srcs = ["odometry_benchmark.cc"],
    hdrs = ["odometry_benchmark.h"],
    deps = [
        ":odometry_file",
        ":odometry_ground_truth",
        ":odometry_metric",
        ":stamped_pose",
        ":trajectory_interpolation",
        "//core/base:result",
    ],
)

cc_test(
    name = "odometry_benchmark_test",
    size = "small",
    srcs = ["odometry_benchmark_test.cc"],
    deps = [
        ":odometry_benchmark",
        ":odometry_file",
        ":odometry_ground_truth",
        "//tests/support:shared_data",
        "//third_party:doctest_main",
    ],
)

cc_library(
    name = "odometry_report",
    srcs = ["odometry_report.cc"],
    hdrs = ["odometry_report.h"],
    deps = [
        ":odometry_benchmark",
        "@fmt",
    ],
)

cc_test(
    name = "odometry_report_test",
    size = "small",
    srcs = ["odometry_report_test.cc"],
    deps = [":odometry_report", "//third_party:doctest_main"],
)

# The devkit's localization submission (t_test t_ref, 3x4 of T_s1_s2 [, 6x6 information]).
cc_library(
    name = "localization_file",
    srcs = ["localization_file.cc"],
    hdrs = ["localization_file.h"],
    deps = [
        "//core/base:atomic_file",
        "//core/base:result",
        "//core/geometry",
        "//eval/internal:text_fields",
        "@eigen",
        "@fmt",
    ],
)

cc_test(
    name = "localization_file_test",
    size = "small",
    srcs = ["localization_file_test.cc"],
    deps = [":localization_file", "//third_party:doctest_main"],
)

# RMSE of lateral/longitudinal/vertical/roll/pitch/heading error in the applanix frame.
cc_library(
    name = "localization_metric",
    srcs = ["localization_metric.cc"],
    hdrs = ["localization_metric.h"],
    deps = [
        ":localization_file",
        "//core/base:result",
        "//core/geometry",
        "//sensors/boreas:calib_file",
        "//sensors/boreas:pose_csv",
        "//sensors/boreas:types",
        "@fmt",
    ],
)

cc_test(
    name = "localization_metric_test",
    size = "small",
    srcs = ["localization_metric_test.cc"],
    deps = [
        ":localization_file",
        ":localization_metric",
        "//sensors/boreas:calib_file",
        "//sensors/boreas:pose_csv",
        "//tests/support:shared_data",
        "//third_party:doctest_main",
    ],
)

cc_library(
    name = "localization_report",
    srcs = ["localization_report.cc"],
    hdrs = ["localization_report.h"],
    deps = [
        ":localization_metric",
        ":odometry_report",
        "@fmt",
    ],
)

cc_test(
    name = "localization_report_test",
    size = "small",
    srcs = ["localization_report_test.cc"],
    deps = [":localization_report", "//third_party:doctest_main"],
)
