load("@rules_cc//cc:defs.bzl", "cc_binary")

# Benchmarks that compare against Open3D live here, outside core, so core never sees
# Open3D headers.
cc_binary(
    name = "icp_open3d_bench",
    testonly = True,
    srcs = ["icp_open3d_bench.cc"],
    tags = ["whiteout_bench"],
    deps = [
        "//core/cloud:voxel_hash_map",
        "//core/estimation:icp",
        "//core/estimation:synthetic_scene",
        "@open3d",
    ],
)
