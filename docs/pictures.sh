#!/usr/bin/env sh
# Regenerates the README pictures in docs/images/ with hopper itself (no other tool):
#   vertical-hop.png                    the paper's vertical hop, time series (seed formulation)
#   back-flip-solver-vs-simulator.png   back flip: solver vs simulator replay (the paper's Fig. 3)
#   back-flip-physical.gif              the physical back flip (PROBLEM.md §6, Hermite–Simpson §9)
#   back-flip-physical.png              the same, time series (τa, τk of the knee actuation)
#   back-flip-{paper,physical}-{plan,replay}.gif
#                                       the report's row of four: each plan and its continuous
#                                       replay, on one scale
#   sweep-low-friction.png              a 2-parameter sweep of examples/tasks/low-friction.toml
# Usage: sh docs/pictures.sh   (from anywhere; builds hopper in release mode if needed)
set -eu
cd "$(dirname "$0")/.."
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
hopper() { cargo run --release --quiet -- "$@"; }
hopper solve vertical-hop --out "$tmp/seed" --quiet --plot
hopper solve back-flip --out "$tmp/seed" --quiet --plot
hopper solve back-flip-physical --out "$tmp/physical" --quiet --plot
hopper animate "$tmp/physical/back-flip-physical/solution.json" --gif-width 400
# The report exits 1 while a task does not converge; its pictures are written all the same.
hopper report --out "$tmp/report" > "$tmp/report.log" || true
hopper sweep examples/tasks/low-friction.toml --set friction=0.2:0.8:7 --set distance=0.1,0.2,0.3 \
  --out "$tmp/sweep" --quiet
mkdir -p docs/images
cp "$tmp/seed/vertical-hop/trajectory.png" docs/images/vertical-hop.png
cp "$tmp/seed/back-flip/solver_vs_simulator.png" docs/images/back-flip-solver-vs-simulator.png
cp "$tmp/physical/back-flip-physical/animation.gif" docs/images/back-flip-physical.gif
cp "$tmp/physical/back-flip-physical/trajectory.png" docs/images/back-flip-physical.png
cp "$tmp/report/back-flip/animation.gif" docs/images/back-flip-paper-plan.gif
cp "$tmp/report/back-flip/replay.gif" docs/images/back-flip-paper-replay.gif
cp "$tmp/report/back-flip-physical/animation.gif" docs/images/back-flip-physical-plan.gif
cp "$tmp/report/back-flip-physical/replay.gif" docs/images/back-flip-physical-replay.gif
cp "$tmp/sweep/low-friction-sweep/sweep.png" docs/images/sweep-low-friction.png
ls -l docs/images
