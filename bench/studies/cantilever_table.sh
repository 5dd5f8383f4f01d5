#!/usr/bin/env bash
# Tip deflection of examples/cantilever.json (Timoshenko: 1.2797e-3 m) for 5, 10, 20, 40 frames (root frame
# included) × frame type × sample mode, through `framesim run` with the scene's other defaults (smoothed
# gradients, moment cubature, linear law). Prints a markdown table.
# Usage: bench/studies/cantilever_table.sh [build-dir]
set -euo pipefail
cd "$(dirname "$0")/../.."
build=${1:-build}
out=$(mktemp -d)
echo "| frames | frame type | samples | sample count | integration points | tip (m) | error vs Timoshenko | run (s) |"
echo "| --- | --- | --- | --- | --- | --- | --- | --- |"
for frames in 5 10 20 40; do
  for type in affine quadratic; do
    for mode in voxel region elaston; do
      extra=""
      [ "$mode" = elaston ] && extra="--set samples.target_per_frame=24"
      start=$(date +%s.%N)
      "$build/framesim" -q run examples/cantilever.json -o "$out" --set frames.count=$((frames - 1)) \
        --set model.frame_type=$type --set samples.mode=$mode $extra
      end=$(date +%s.%N)
      /usr/bin/python3 - "$out/stats.json" "$frames" "$type" "$mode" "$start" "$end" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
tip = s["final_probe_displacements"]["tip"][2]
print(f"| {sys.argv[2]} | {sys.argv[3]} | {sys.argv[4]} | {s['samples']} | {s['integration_points']} | {tip:.4e} | "
      f"{tip / -1.2797e-3 - 1:+.1%} | {float(sys.argv[6]) - float(sys.argv[5]):.2f} |")
PY
    done
  done
done
rm -rf "$out"
