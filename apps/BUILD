load("@rules_cc//cc:defs.bzl", "cc_binary", "cc_library")

package(default_visibility = ["//visibility:public"])

exports_files(["demo.sh", "bench.sh"])

# The command table; each subcommand lives in its own <name>_command.cc.
cc_library(
    name = "command",
    hdrs = ["command.h"],
)

cc_binary(
    name = "whiteout",
    srcs = [
        "commands.cc",
        "main.cc",
    ],
    deps = [
        ":command",
        "@fmt",
    ],
)
