#!/usr/bin/env sh
# Regenerates the README pictures in docs/images/ with hopper itself (no other tool):
#   vertical-hop.png                    the paper's vertical hop, time series (seed formulation)
#   back-flip-solver-vs-simulator.png   back flip: solver vs simulator replay (the paper's Fig. 3)
#   back-flip-physical.gif              back flip with the physical leg of PROBLEM.md §6
#   back-flip-physical.png              the same, time series (τa, τk of the knee actuation)
# Usage: sh docs/pictures.sh   (from anywhere; builds hopper in release mode if needed)
set -eu
cd "$(dirname "$0")/.."
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
hopper() { cargo run --release --quiet -- "$@"; }
hopper solve vertical-hop --out "$tmp/seed" --quiet --plot
hopper solve back-flip --out "$tmp/seed" --quiet --plot
hopper solve back-flip --out "$tmp/physical" --quiet --plot --actuation knee --unilateral \
  --friction 0.8 --foot-clearance --torque-limit 50
hopper animate "$tmp/physical/back-flip/solution.json" --gif-width 400
mkdir -p docs/images
cp "$tmp/seed/vertical-hop/trajectory.png" docs/images/vertical-hop.png
cp "$tmp/seed/back-flip/solver_vs_simulator.png" docs/images/back-flip-solver-vs-simulator.png
cp "$tmp/physical/back-flip/animation.gif" docs/images/back-flip-physical.gif
cp "$tmp/physical/back-flip/trajectory.png" docs/images/back-flip-physical.png
ls -l docs/images
