load("@rules_cc//cc:defs.bzl", "cc_binary")

# A Boreas folder played in real time into core/pipeline, with each frame's latency: the
# shape of a vehicle node (a ROS 2 node's callback) without ROS.
cc_binary(
    name = "realtime_node",
    srcs = ["realtime_node.cc"],
    deps = [
        "//apps:cli_args",
        "//apps/runner:odometry_runner",
        "//core/map",
        "//core/pipeline",
        "//sensors/lidar",
        "//sensors/radar",
        "//sensors/sequence:open_sequence",
        "@fmt",
    ],
)
