load("@rules_cc//cc:defs.bzl", "cc_library")

package(default_visibility = ["//sim/world:__pkg__"])

cc_library(
    name = "internal",
    srcs = [
        "cross_streets.cc",
        "layout.cc",
        "mesh_builder.cc",
        "route_frame.cc",
    ],
    hdrs = [
        "cross_streets.h",
        "embree_ray.h",
        "layout.h",
        "mesh_builder.h",
        "route_frame.h",
    ],
    deps = [
        "//core/base:result",
        "//sim/world:random",
        "//sim/world:world_types",
        "@eigen",
        "@embree",
    ],
)
