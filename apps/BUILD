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

cc_library(
    name = "thread_limit",
    srcs = ["thread_limit.cc"],
    hdrs = ["thread_limit.h"],
    deps = [
        "//core/base:result",
        "@tbb",
    ],
)

cc_test(
    name = "thread_limit_test",
    srcs = ["thread_limit_test.cc"],
    deps = [
        ":thread_limit",
        "//third_party:doctest_main",
        "@tbb",
    ],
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

# The same command as a small binary of its own: no Open3D to load at start-up.
cc_binary(
    name = "whiteout_sim",
    srcs = ["sim_main.cc"],
    deps = [":sim_command", "//core/base:frame_memory"],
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
        "//sensors/sequence:open_sequence",
        "@fmt",
        "@open3d",
    ],
    alwayslink = True,
)

# `whiteout export` as its own program (`./whiteout export` runs it): the one command that
# links Open3D.
cc_binary(
    name = "whiteout_export",
    srcs = ["export_main.cc"],
    deps = [":export_command"],
)

cc_test(
    name = "export_command_test",
    srcs = ["export_command_test.cc"],
    deps = [
        ":export_command",
        "//core/map",
        "//eval:odometry_file",
        "//tests/support:shared_data",
        "//tests/support:test_dir",
        "//third_party:doctest_main",
        "@open3d",
    ],
)

# `whiteout register` end to end (reader, downsampling and normals, registration); the
# register benchmark times the same function. No Open3D.
cc_library(
    name = "register_clouds",
    srcs = ["register_clouds.cc"],
    hdrs = ["register_clouds.h"],
    deps = [
        "//core/base:result",
        "//core/estimation:scan_registration",
        "//core/geometry",
        "//sensors/formats:cloud_file",
        "//sensors/lidar:cloud_features",
        "@tbb",
    ],
)

cc_library(
    name = "register_command",
    srcs = ["register_command.cc"],
    deps = [
        ":cli_args",
        ":register_clouds",
        "//core/base:result",
        "//core/geometry",
        "@fmt",
    ],
    alwayslink = True,
)

# The same command as a small binary of its own: no Open3D to load at start-up.
cc_binary(
    name = "whiteout_register",
    srcs = ["register_main.cc"],
    deps = [":register_command", "//core/base:frame_memory"],
)

cc_test(
    name = "register_clouds_test",
    srcs = ["register_clouds_test.cc"],
    deps = [
        ":register_clouds",
        ":register_command",
        "//core/estimation:synthetic_scene",
        "//sensors/formats:cloud_file",
        "//tests/support:test_dir",
        "//third_party:doctest_main",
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
        "repeat_command.cc",
        "report_command.cc",
        "teach_command.cc",
    ],
    deps = [
        ":cli_args",
        ":command",
        ":progress_printer",
        ":thread_limit",
        "//apps/runner:odometry_runner",
        "//apps/runner:radar_lidar_calibration",
        "//sensors/boreas:calib_file",
        "//core/pipeline",
        "//apps/runner:localization_status_file",
        "//apps/runner:repeat_runner",
        "//apps/runner:simulated_odometry",
        "//apps/runner:teach_runner",
        "//core/map",
        "//core/base:atomic_file",
        "//core/base:frame_memory",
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
        ":register_command",
        "@fmt",
    ],
)
