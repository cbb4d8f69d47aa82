load("@rules_cc//cc:defs.bzl", "cc_library", "cc_test")

package(default_visibility = ["//visibility:public"])

# The page's own script and styles and Debian's Chart.js, compiled in as string_views so
# that `whiteout report` writes one self-contained file wherever it runs.
[genrule(
    name = "embed_" + symbol,
    srcs = [src],
    outs = [symbol + ".cc"],
    cmd = "$(location //eval/report/internal:embed_file) $< $@ whiteout::eval::report " + symbol,
    tools = ["//eval/report/internal:embed_file"],
) for src, symbol in [
    ("report.js", "kReportJs"),
    ("report.css", "kReportCss"),
    ("@chartjs//:chart.min.js", "kChartJs"),
]]

# Results folder -> data block -> one HTML page (eval/report/report_page.h).
cc_library(
    name = "report",
    srcs = [
        "kChartJs.cc",
        "kReportCss.cc",
        "kReportJs.cc",
        "localization_section.cc",
        "map_section.cc",
        "odometry_section.cc",
        "paper_figures.cc",
        "report_page.cc",
        "results_folder.cc",
        "run_config.cc",
        "run_log.cc",
        "scan_deskew.cc",
    ],
    hdrs = [
        "localization_section.h",
        "map_section.h",
        "odometry_section.h",
        "paper_figures.h",
        "report_page.h",
        "results_folder.h",
        "run_config.h",
        "run_log.h",
        "scan_deskew.h",
    ],
    deps = [
        ":teach_vertex_poses",
        "//core/base:atomic_file",
        "//core/estimation:ct_icp",
        "//core/estimation:doppler",
        "//core/base:result",
        "//core/map",
        "//eval:localization_file",
        "//eval:localization_metric",
        "//eval:odometry_benchmark",
        "//eval:odometry_file",
        "//eval:odometry_ground_truth",
        "//eval/report/internal:json_writer",
        "//sensors/boreas:calib_file",
        "//sensors/boreas:pose_csv",
        "//sensors/radar",
        "//sensors/sequence:boreas_folder",
    ],
)

cc_library(
    name = "teach_vertex_poses",
    srcs = ["teach_vertex_poses.cc"],
    hdrs = ["teach_vertex_poses.h"],
    deps = [
        "//core/base:result",
        "//core/geometry",
        "//core/map",
    ],
)

cc_library(
    name = "headless_chromium",
    srcs = ["headless_chromium.cc"],
    hdrs = ["headless_chromium.h"],
    deps = ["//core/base:result"],
)

cc_test(
    name = "run_log_test",
    size = "small",
    srcs = ["run_log_test.cc"],
    deps = [":report", "//third_party:doctest_main"],
)

cc_test(
    name = "scan_deskew_test",
    srcs = ["scan_deskew_test.cc"],
    deps = [
        ":report",
        "//core/estimation:doppler",
        "//third_party:doctest_main",
    ],
)
