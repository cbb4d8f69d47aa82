#!/usr/bin/env bash
# ./whiteout demo: simulate a window of the real 2021-08-05 Glen Shields drive as a
# Boreas folder on disk, run lidar and radar CT-ICP odometry on it exactly as on real
# data, and score both with the Boreas devkit's odometry metric; then teach lidar and radar
# maps on it, simulate the real 2021-09-02 drive along the same streets, localize it
# lidar-to-lidar, radar-to-radar and radar-to-lidar, and score that with the Boreas
# localization metric; last, write the report page (whiteout report) of all of it.
# Environment: WHITEOUT_DEMO_OUT (default out/demo), DEMO_START_M, DEMO_LENGTH_M.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
W="$ROOT/whiteout"
DATA="$ROOT/../shared/data"
OUT="${WHITEOUT_DEMO_OUT:-$ROOT/out/demo}"
START_M="${DEMO_START_M:-1000}"
LENGTH_M="${DEMO_LENGTH_M:-300}"
DRIVE="$DATA/boreas-gt/boreas-2021-08-05-13-34"
REPEAT_DRIVE="$DATA/boreas-gt/boreas-2021-09-02-11-42"

[[ -d "$DRIVE" ]] || { echo "whiteout demo: $DRIVE is missing (the shared real data)" >&2; exit 1; }
rm -rf "$OUT"
mkdir -p "$OUT/pred/lidar" "$OUT/pred/radar"

echo "== 1/8 simulate ${LENGTH_M} m of the real drive from ${START_M} m (clear, summer)"
"$W" sim --route "$DRIVE" --start-m "$START_M" --length-m "$LENGTH_M" --weather clear \
  --season summer --seed 1 --out "$OUT/sim"
SEQ="$(ls "$OUT/sim")"

echo "== 2/8 lidar odometry (CT-ICP, point-to-plane)"
"$W" odometry --sequence "$OUT/sim/$SEQ" --sensor lidar --out "$OUT/pred/lidar/$SEQ.txt" |
  tee "$OUT/pred/lidar/$SEQ.log"

echo "== 3/8 radar odometry (CT-ICP, point-to-point, Doppler-compensated)"
"$W" odometry --sequence "$OUT/sim/$SEQ" --sensor radar --out "$OUT/pred/radar/$SEQ.txt" |
  tee "$OUT/pred/radar/$SEQ.log"

echo "== 4/8 Boreas odometry metric"
"$W" eval odometry --pred "$OUT/pred/lidar" --gt "$OUT/sim" --dim 3 --out "$OUT/lidar_odometry.md"
"$W" eval odometry --pred "$OUT/pred/radar" --gt "$OUT/sim" --dim 2 --out "$OUT/radar_odometry.md"

echo "== 5/8 teach: lidar and radar maps of the first drive"
"$W" teach --sequence "$OUT/sim/$SEQ" --sensor lidar --out "$OUT/maps/lidar"
"$W" teach --sequence "$OUT/sim/$SEQ" --sensor radar --out "$OUT/maps/radar"

echo "== 6/8 simulate the real 2021-09-02 drive where it follows the first (same world)"
"$W" sim --route "$REPEAT_DRIVE" --follow "$DRIVE" --start-m "$START_M" --length-m "$LENGTH_M" \
  --weather clear --season summer --seed 2 --out "$OUT/sim"
REP="$(ls "$OUT/sim" | grep -v "^$SEQ$")"

echo "== 7/8 repeat: lidar-to-lidar, radar-to-radar, radar-to-lidar"
for pipeline in lidar:lidar radar:radar radar:lidar; do
  live="${pipeline%%:*}"; map="${pipeline##*:}"
  mkdir -p "$OUT/loc/$live-to-$map"
  "$W" repeat --sequence "$OUT/sim/$REP" --map "$OUT/maps/$map" --sensor "$live" \
    --out "$OUT/loc/$live-to-$map/$REP.txt" | tee "$OUT/loc/$live-to-$map/$REP.log"
done

echo "== 8/8 Boreas localization metric"
for pipeline in lidar:lidar radar:radar radar:lidar; do
  live="${pipeline%%:*}"; map="${pipeline##*:}"
  "$W" eval localization --pred "$OUT/loc/$live-to-$map" --gt "$OUT/sim" --ref "$SEQ" \
    --ref-sensor "$map" --test-sensor "$live" --out "$OUT/$live-to-${map}_localization.md"
done
echo "== report: one offline page of every result, PNG copies of its plots beside it"
"$W" report "$OUT" --out "$OUT/report.html" --png
echo "results: $OUT/lidar_odometry.md, $OUT/radar_odometry.md, $OUT/*_localization.md"
echo "report: $OUT/report.html (open it in a browser: xdg-open $OUT/report.html)"
