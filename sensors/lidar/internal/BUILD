load("@rules_cc//cc:defs.bzl", "cc_library", "cc_test")

package(default_visibility = ["//sensors/lidar:__subpackages__"])

cc_library(
    name = "voxel_hash_index",
    hdrs = ["voxel_hash_index.h"],
)

cc_library(
    name = "plane_pca",
    srcs = ["plane_pca.cc"],
    hdrs = ["plane_pca.h"],
    deps = ["@eigen"],
)

cc_test(
    name = "plane_pca_test",
    srcs = ["plane_pca_test.cc"],
    deps = [":plane_pca", "//third_party:doctest_main"],
)

cc_test(
    name = "voxel_hash_index_test",
    srcs = ["voxel_hash_index_test.cc"],
    deps = [":voxel_hash_index", "//third_party:doctest_main"],
)

# Test and benchmark scene generator.
cc_library(
    name = "synthetic_sweep",
    srcs = ["synthetic_sweep.cc"],
    hdrs = ["synthetic_sweep.h"],
    deps = ["//sensors/boreas:types"],
)
