#!/usr/bin/env bash
# What each realism effect of the simulator adds: for every effect set (all on, then all on
# but one), simulate a window of the 2021-08-05 drive (teach, seed 1) and of the 2021-09-02
# drive along it (repeat, `--follow`, seed 2), both clear and summer, run the paper's method
# with its defaults on them (lidar and radar odometry on both drives, lidar and radar maps
# taught on the first, lidar-to-lidar, radar-to-radar and radar-to-lidar repeats of the
# second) and score them with the Boreas metrics (odometry: lidar SE(3), radar SE(2) drift;
# localization RMSE).
# Writes OUT/realism_table.md.
#
#   apps/bench/realism_table.sh OUT [START_M:LENGTH_M]   (default 1000:1000)
#
# WHITEOUT_REALISM_ROWS="all no-traffic ..." picks rows (default: all, then each no-EFFECT).
# WHITEOUT_REALISM_SEEDS="TEACH REPEAT" draws the two drives' noise, traffic and ground-truth
# error from other seeds (default "1 2"): one row's spread over draws.
# A row takes ~30 min a km on 2 cores; a row's sequences already under OUT are reused, and
# their sensor frames are deleted once scored (WHITEOUT_KEEP_FRAMES=1 keeps them).
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/route_drives.sh"
[[ $# -ge 1 ]] || { echo "usage: $0 OUT [START_M:LENGTH_M]" >&2; exit 2; }
OUT="$1"
WINDOW="${2:-1000:1000}"
START="${WINDOW%%:*}"; LENGTH="${WINDOW##*:}"
mkdir -p "$OUT"
LOG="$OUT/realism_table.log"

# Each effect and the sim options that turn it on (`--realism` is all of them).
EFFECTS=(gt-error calib-error time-offset far-scene mixed-pixels traffic cross-streets
         beam-divergence lidar-dropouts foliage-echoes)
effect_args() {
  case "$1" in
    time-offset) echo "--time-offset-ms 1" ;;
    *) echo "--$1" ;;
  esac
}
ROWS=(${WHITEOUT_REALISM_ROWS:-all $(printf 'no-%s ' "${EFFECTS[@]}")})

# The sim options of a row: every effect but the one it leaves out.
row_args() {
  local row="$1" e args=()
  for e in "${EFFECTS[@]}"; do
    [[ "$row" == "no-$e" ]] && continue
    args+=($(effect_args "$e"))
  done
  echo "${args[@]}"
}

# Scores: the "mean" row of `eval odometry` (translation %, rotation deg/100 m) and of `eval
# localization` (lateral, longitudinal, ...); "failed" where there is none (a window shorter
# than the 100 m segments, a run that failed).
odometry_of() {
  awk '/^mean/ { printf "%s %% / %s", $2, $3; found = 1; exit } END { if (!found) printf "failed" }' "$1"
}
rmse_of() {
  awk '$1 == "mean" { printf "%s / %s", $2, $3; found = 1; exit } END { if (!found) printf "failed" }' "$1"
}

TABLE="$OUT/realism_table.md"
{
  echo "| effects ($START+$LENGTH m) | lidar odometry %, deg/100 m (teach / repeat drive) | radar odometry | lidar-to-lidar lateral / longitudinal m | radar-to-radar | radar-to-lidar |"
  echo "|---|---|---|---|---|---|"
} >"$TABLE.partial"

tname="$(basename "$TEACH")"; rname="$(basename "$REPEAT")"
read -r TEACH_SEED REPEAT_SEED <<<"${WHITEOUT_REALISM_SEEDS:-1 2}"
[[ -n "$TEACH_SEED" && -n "$REPEAT_SEED" ]] || { echo "WHITEOUT_REALISM_SEEDS wants two seeds" >&2; exit 2; }
for row in "${ROWS[@]}"; do
  args=($(row_args "$row"))
  dir="$OUT/$row"
  sim "$dir/sim" "$TEACH" --start-m "$START" --length-m "$LENGTH" --weather clear --season summer \
    --seed "$TEACH_SEED" "${args[@]}"
  sim "$dir/sim" "$REPEAT" --follow "$TEACH" --start-m "$START" --length-m "$LENGTH" \
    --weather clear --season summer --seed "$REPEAT_SEED" "${args[@]}"
  odo=()
  for sensor in lidar radar; do
    dim=3; [[ $sensor == radar ]] && dim=2
    cells=()
    for drive in "$tname" "$rname"; do
      pred="$dir/odometry/$sensor/$drive"
      mkdir -p "$pred"
      if [[ ! -f "$pred.eval.txt" ]]; then
        log "odometry $sensor $row $drive"
        "$W" odometry --sequence "$dir/sim/$drive" --sensor "$sensor" --out "$pred/$drive.txt" \
          >>"$LOG" 2>&1 || true
        "$W" eval odometry --pred "$pred" --gt "$dir/sim" --dim "$dim" >"$pred.eval.txt" 2>&1 || true
      fi
      cells+=("$(odometry_of "$pred.eval.txt")")
    done
    odo+=("${cells[0]}; ${cells[1]}")
  done
  loc=()
  for sensor in lidar radar; do
    [[ -f "$dir/maps/$sensor/graph.txt" ]] || {
      log "teach $sensor $row"
      "$W" teach --sequence "$dir/sim/$tname" --sensor "$sensor" --out "$dir/maps/$sensor" >>"$LOG" 2>&1
    }
  done
  # The three pipelines: live sensor, map sensor.
  for pipeline in lidar:lidar radar:radar radar:lidar; do
    live="${pipeline%%:*}"; map="${pipeline##*:}"
    out="$dir/loc/$live-to-$map"
    mkdir -p "$out"
    if [[ ! -f "$out.eval.txt" ]]; then
      log "repeat $live-to-$map $row"
      "$W" repeat --sequence "$dir/sim/$rname" --map "$dir/maps/$map" --sensor "$live" \
        --out "$out/$rname.txt" >"$out.repeat.txt" 2>>"$LOG" || true
      "$W" eval localization --pred "$out" --gt "$dir/sim" --ref "$tname" --ref-sensor "$map" \
        --test-sensor "$live" >"$out.eval.txt" 2>&1 || true
    fi
    localized="$(head -1 "$out.repeat.txt" | sed -n 's/.*: \([0-9]* of [0-9]*\) frames localized.*/\1/p')"
    loc+=("$(rmse_of "$out.eval.txt") ($localized)")
  done
  line="| $row | ${odo[0]} | ${odo[1]} | ${loc[0]} | ${loc[1]} | ${loc[2]} |"
  echo "$line" >>"$TABLE.partial"
  log "$line"
  if [[ "${WHITEOUT_KEEP_FRAMES:-0}" != 1 ]]; then
    rm -rf "$dir/sim/$tname/lidar" "$dir/sim/$tname/radar" "$dir/sim/$rname/lidar" "$dir/sim/$rname/radar"
  fi
done
mv "$TABLE.partial" "$TABLE"
log "wrote $TABLE"
cat "$TABLE"
