#!/usr/bin/env bash
# Clamp by a prescribed region frame vs a penalty on the clamped material points, on the cantilever example
# (tip deflection against Timoshenko, 1.280e-3 m) and on the pulled 1D bar (tip against F/A ∫dx/E).
# Usage: bench/studies/boundary_conditions.sh [build-dir]   (prints a markdown table)
set -euo pipefail
cd "$(dirname "$0")/../.."
build=${1:-build}
out=$(mktemp -d)
tip() { /usr/bin/python3 -c "import json,sys; s=json.load(open('$out/stats.json')); print(s['final_probe_displacements']['tip'][$1])"; }
echo "| scene | clamp | penalty (1/s²) | tip | error vs theory | max drift of held points (m) |"
echo "| --- | --- | --- | --- | --- | --- |"
for scene in cantilever bar_pulled; do
  if [ "$scene" = cantilever ]; then component=2; exact=-1.2797e-3; else component=0; exact=$(/usr/bin/python3 -c "print(0.01/4e-4*(0.19/1e5+0.2/1e7+0.19/1e6))"); fi
  "$build/framesim" -q run "examples/$scene.json" -o "$out" --set boundary_conditions.0.method=frame
  t=$(tip $component)
  echo "| $scene | frame | – | $t | $(/usr/bin/python3 -c "print(f'{($t)/($exact)-1:+.2%}')") | 0 |"
  for k in auto 1e8 1e9 1e10 1e11 1e12; do
    extra=""
    [ "$k" != auto ] && extra="--set boundary_conditions.0.penalty=$k"
    "$build/framesim" -q run "examples/$scene.json" -o "$out" --set boundary_conditions.0.method=penalty $extra
    t=$(tip $component)
    drift=$(/usr/bin/python3 -c "import json; print(f\"{json.load(open('$out/stats.json'))['totals']['max_penalty_violation']:.2e}\")")
    echo "| $scene | penalty | $k | $t | $(/usr/bin/python3 -c "print(f'{($t)/($exact)-1:+.2%}')") | $drift |"
  done
done
rm -rf "$out"
