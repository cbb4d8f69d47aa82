#!/usr/bin/env bash
# ./whiteout bench: runs every benchmark binary and prints its figures.
set -uo pipefail
cd "$(dirname "$0")/.."
targets=$(bazel query 'attr(tags, "whiteout_bench", kind(cc_binary, //...))' 2>/dev/null)
if [[ -z "$targets" ]]; then
  echo "whiteout bench: no benchmarks are built yet." >&2
  exit 2
fi
bazel build -c opt $targets || exit 1
status=0
for t in $targets; do
  bin="bazel-bin/$(echo "${t#//}" | tr ':' '/')"
  echo "== $t"
  "$bin" "$@" || status=1
done
exit $status
