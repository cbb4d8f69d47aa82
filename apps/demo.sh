#!/usr/bin/env bash
# ./whiteout demo: simulate a drive along the real route, teach, repeat, evaluate.
echo "whiteout demo: not built yet; it needs the simulator, CT-ICP odometry and the" >&2
echo "teach/repeat pipeline. \`./whiteout help\` lists what is built." >&2
exit 2
