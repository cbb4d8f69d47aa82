load("@rules_cc//cc:defs.bzl", "cc_library", "cc_test")

package(default_visibility = ["//visibility:public"])

# The topometric map of Teach and Repeat: pose graph, submaps, localization prior, files.
cc_library(
    name = "map",
    srcs = [
        "localization_prior.cc",
        "map_io.cc",
        "map_storage.cc",
        "pose_graph.cc",
        "submap.cc",
        "uncertain_transform.cc",
        "vertex_policy.cc",
    ],
    hdrs = [
        "localization_prior.h",
        "map_io.h",
        "map_storage.h",
        "pose_graph.h",
        "submap.h",
        "uncertain_transform.h",
        "vertex_policy.h",
    ],
    deps = [
        "//core/base:atomic_file",
        "//core/base:result",
        "//core/base:stale_work_folders",
        "//core/cloud:point_cloud",
        "//core/geometry",
        "//core/map/internal",
        "@eigen",
    ],
)

[cc_test(
    name = name,
    size = "small",
    srcs = [name + ".cc"],
    deps = [
        ":map",
        "//core/map/internal",
        "//core/map/internal:test_chain",
        "//tests/support:dead_process",
        "//tests/support:test_dir",
        "//third_party:doctest_main",
    ],
) for name in [
    "localization_prior_test",
    "map_io_test",
    "map_storage_test",
    "pose_graph_test",
    "submap_test",
    "uncertain_transform_test",
    "vertex_policy_test",
]]
