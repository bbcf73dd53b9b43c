#!/usr/bin/env bash
# `make test-data`: regenerates the small simulated run committed under test/data/ for the rostests (the package's
# own data: a generated building and a 60 s run with laser, odometry, tf, ground truth and camera detections).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
rosrun semantic_places generate_world --seed 1 --out "$work/world"
# The world of the bag, for the localization rostests (labelled map only).
mkdir -p "$root/test/data/sim_world"
cp "$work/world/"{map.yaml,map.png,labels.png} "$root/test/data/sim_world/"
mkdir -p "$root/test/data"
rosrun semantic_places simulate_run --world "$work/world" --out "$root/test/data/sim_run.bag" --duration 60 --seed 20 \
  --camera --compression lz4
ls -la "$root/test/data"
