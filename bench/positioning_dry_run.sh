#!/usr/bin/env bash
# Cut positions by the fused pose against the plant's truth: the dry-run of a strip (the
# simulated robot, its ceiling camera and localization in the loop, a scripted operator) over
# SEEDS seeds of the travel encoder's slip, with its scale SCALE long, and the same with the
# wheels alone positioning the robot for the first PEER_SEEDS seeds (the peer: what the
# encoder alone would do; its error is the scale's, the seed hardly matters). Prints one JSON
# line per run and a summary: the worst cut's distance from its plan for each, and the ratio.
#   bench/positioning_dry_run.sh [SEEDS=20] [SCALE=0.01] [TIME_SCALE=20] [STRIP=1.5x60x0.1]
#                                [PEER_SEEDS=2]
# Needs a build (build/ci or build/default) and jq (scripts/bootstrap.sh installs it). Takes about 75 s a run at the defaults.
set -euo pipefail
cd "$(dirname "$0")/.."
seeds=${1:-20}
scale=${2:-0.01}
time_scale=${3:-20}
strip=${4:-1.5x60x0.1}
peer_seeds=${5:-2}
apscr=build/ci/bin/apscr
[ -x "$apscr" ] || apscr=build/default/bin/apscr
worst() { jq '[.cuts[] | select(.kerf != null) | .kerf.off_plan_m | fabs] | max'; }
fused_worst=0
encoder_worst=0
for ((seed = 1; seed <= seeds; ++seed)); do
  modes=(fused)
  ((seed <= peer_seeds)) && modes+=(encoder)
  for mode in "${modes[@]}"; do
    args=(dry-run --quiet --strip "$strip" --time-scale "$time_scale" --encoder-scale-error "$scale"
          --encoder-seed "$seed")
    [ "$mode" = fused ] && args+=(--localize)
    out=$("$apscr" "${args[@]}")
    w=$(worst <<<"$out")
    faults=$(jq '.faults | length' <<<"$out")
    rejected=$(jq '.localization.fixes_rejected // 0' <<<"$out")
    echo "{\"seed\":$seed,\"positioned_by\":\"$mode\",\"worst_off_plan_m\":$w,\"faults\":$faults,\"fixes_rejected\":$rejected}"
    if [ "$mode" = fused ]; then
      fused_worst=$(jq -n "[$fused_worst, $w] | max")
    else
      encoder_worst=$(jq -n "[$encoder_worst, $w] | max")
    fi
  done
done
jq -nc --argjson f "$fused_worst" --argjson e "$encoder_worst" --argjson n "$seeds" \
  --argjson p "$peer_seeds" \
  --arg scale "$scale" \
  '{seeds: $n, peer_seeds: $p, encoder_scale_error: ($scale | tonumber), worst_off_plan_m: {fused_pose: $f,
    travel_encoder_alone: $e}, ratio_encoder_over_fused: (if $f > 0 then $e / $f else null end),
    target_m: 0.010, met: ($f <= 0.010)}'
