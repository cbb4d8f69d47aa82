load("@rules_cc//cc:defs.bzl", "cc_binary", "cc_library", "cc_test")

package(default_visibility = ["//visibility:public"])

exports_files(["demo.sh", "bench.sh"])

# The command table; each subcommand lives in its own <name>_command.cc.
cc_library(
    name = "command",
    hdrs = ["command.h"],
)

cc_library(
    name = "cli_args",
    srcs = ["cli_args.cc"],
    hdrs = ["cli_args.h"],
    deps = ["//core/base:result"],
)

cc_test(
    name = "cli_args_test",
    srcs = ["cli_args_test.cc"],
    deps = [":cli_args", "//third_party:doctest_main"],
)

# Progress of long commands on stderr: a rewritten line on a terminal, plain lines in a log.
cc_library(
    name = "progress_printer",
    srcs = ["progress_printer.cc"],
    hdrs = ["progress_printer.h"],
    deps = ["@fmt"],
)

cc_test(
    name = "progress_printer_test",
    size = "small",
    srcs = ["progress_printer_test.cc"],
    deps = [":progress_printer", "//third_party:doctest_main"],
)

# `whiteout sim`: a simulated Boreas sequence along a real or synthetic route.
cc_library(
    name = "sim_command",
    srcs = ["sim_command.cc"],
    deps = [
        ":cli_args",
        ":progress_printer",
        "//sensors/sequence:write_sequence",
        "//sim/route",
        "//sim/sequence",
        "//sim/sequence:read_ahead_sequence",
        "//sim/weather",
        "@fmt",
    ],
    alwayslink = True,
)

cc_test(
    name = "sim_command_test",
    srcs = ["sim_command_test.cc"],
    deps = [
        ":sim_command",
        "//sensors/sequence:boreas_folder",
        "//tests/support:shared_data",
        "//third_party:doctest_main",
    ],
)

# `whiteout export`: map, scan or trajectory as PLY through Open3D's writers.
cc_library(
    name = "export_command",
    srcs = ["export_command.cc"],
    deps = [
        ":cli_args",
        "//core/map",
        "//eval:odometry_file",
        "//eval/report:teach_vertex_poses",
        "//sensors/radar",
        "//sensors/sequence:boreas_folder",
        "@fmt",
        "@open3d",
    ],
    alwayslink = True,
)

cc_test(
    name = "export_command_test",
    srcs = ["export_command_test.cc"],
    deps = [
        ":export_command",
        "//core/map",
        "//eval:odometry_file",
        "//tests/support:test_dir",
        "//third_party:doctest_main",
        "@open3d",
    ],
)

cc_binary(
    name = "whiteout",
    srcs = [
        "ablate_command.cc",
        "calibrate_command.cc",
        "commands.cc",
        "eval_command.cc",
        "main.cc",
        "odometry_command.cc",
        "register_command.cc",
        "repeat_command.cc",
        "report_command.cc",
        "teach_command.cc",
    ],
    deps = [
        ":cli_args",
        ":command",
        ":progress_printer",
        "//apps/runner:odometry_runner",
        "//apps/runner:radar_lidar_calibration",
        "//sensors/boreas:calib_file",
        "//core/pipeline",
        "//apps/runner:repeat_runner",
        "//apps/runner:simulated_odometry",
        "//apps/runner:teach_runner",
        "//core/map",
        "//core/base:atomic_file",
        "//core/cloud:voxel_hash_map",
        "//core/estimation:icp",
        "//eval:localization_report",
        "//eval:odometry_benchmark",
        "//eval:odometry_file",
        "//eval:odometry_report",
        "//eval/report",
        "//eval/report:headless_chromium",
        "//eval/report:teach_vertex_poses",
        "//sensors/boreas:lidar_bin",
        "//sensors/radar",
        "//sensors/sequence:boreas_folder",
        "//sensors/sequence:open_sequence",
        "//sim/route",
        "//sim/sequence",
        "//sim/weather",
        ":sim_command",
        ":export_command",
        "@fmt",
        "@open3d",
    ],
)
