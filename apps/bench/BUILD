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

# Lidar and radar odometry, preprocessing included, on simulated frames of a real route.
cc_binary(
    name = "odometry_bench",
    srcs = ["odometry_bench.cc"],
    tags = ["whiteout_bench"],
    deps = [
        "//core/base:data_root",
        "//apps/runner:odometry_runner",
        "//apps/runner:simulated_odometry",
        "//sim/route",
        "//sim/sequence",
        "@fmt",
    ],
)
