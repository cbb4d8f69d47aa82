load("@rules_cc//cc:defs.bzl", "cc_binary", "cc_library", "cc_test")

package(default_visibility = ["//visibility:public"])

# Lidar preprocessing: crop, voxel downsampling, PCA planarity score and normals.
cc_library(
    name = "lidar",
    srcs = ["lidar_preprocess.cc"],
    hdrs = [
        "lidar_preprocess.h",
        "lidar_preprocess_config.h",
    ],
    deps = [
        "//core/base:result",
        "//core/cloud:point_cloud",
        "//sensors/boreas:types",
        "//sensors/lidar/internal:plane_pca",
        "//sensors/lidar/internal:voxel_hash_index",
        "@eigen",
        "@tbb",
    ],
)

# Voxel downsampling and PCA normals of a bare cloud file (`whiteout register`).
cc_library(
    name = "cloud_features",
    srcs = ["cloud_features.cc"],
    hdrs = ["cloud_features.h"],
    deps = [
        ":lidar",
        "//core/base:result",
        "//core/cloud:point_cloud",
        "@eigen",
    ],
)

cc_test(
    name = "cloud_features_test",
    size = "small",
    srcs = ["cloud_features_test.cc"],
    deps = [
        ":cloud_features",
        "//third_party:doctest_main",
    ],
)

cc_test(
    name = "lidar_preprocess_test",
    srcs = ["lidar_preprocess_test.cc"],
    deps = [
        ":lidar",
        "//sensors/lidar/internal:plane_pca",
        "//sensors/lidar/internal:synthetic_sweep",
        "//third_party:doctest_main",
    ],
)

cc_binary(
    name = "preprocess_bench",
    srcs = ["preprocess_bench.cc"],
    tags = ["whiteout_bench"],
    deps = [
        ":lidar",
        "//core/base:run_timer",
        "//sensors/lidar/internal:synthetic_sweep",
    ],
)
