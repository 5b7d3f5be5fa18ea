#!/usr/bin/env sh
# Regenerates the README pictures in docs/images/ with hopper itself (no other tool):
#   vertical-hop.png                    the paper's vertical hop, time series (seed formulation)
#   back-flip-solver-vs-simulator.png   back flip: solver vs simulator replay (the paper's Fig. 3)
#   back-flip-physical.gif              back flip with --foot-clearance --unilateral (PROBLEM.md §6)
# Usage: sh docs/pictures.sh   (from anywhere; builds hopper in release mode if needed)
set -eu
cd "$(dirname "$0")/.."
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
hopper() { cargo run --release --quiet -- "$@"; }
hopper solve vertical-hop --out "$tmp/seed" --quiet --plot
hopper solve back-flip --out "$tmp/seed" --quiet --plot
hopper solve back-flip --out "$tmp/physical" --quiet --foot-clearance --unilateral
hopper animate "$tmp/physical/back-flip/solution.json" --gif-width 400
mkdir -p docs/images
cp "$tmp/seed/vertical-hop/trajectory.png" docs/images/vertical-hop.png
cp "$tmp/seed/back-flip/solver_vs_simulator.png" docs/images/back-flip-solver-vs-simulator.png
cp "$tmp/physical/back-flip/animation.gif" docs/images/back-flip-physical.gif
ls -l docs/images
