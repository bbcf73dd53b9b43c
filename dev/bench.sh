#!/usr/bin/env bash
# `make bench`: runs the package's benchmarks and collects their JSON in one folder. Benchmarks print figures; they
# are not timed tests. Each compares against a baseline run in the same process where one exists.
set -euo pipefail
out=${1:?usage: bench.sh OUT_DIR}
mkdir -p "$out"
echo "== feature extraction (per scan) =="
rosrun semantic_places bench_features --json "$out/features.json"
echo
echo "== boosting: our trainer vs OpenCV cv::ml::Boost on identical data =="
rosrun semantic_places bench_boosting --json "$out/boosting.json" ${BENCH_BOOSTING_ARGS:-}
echo
echo "== whole pipeline per scan with the shipped 180-degree model =="
rosrun semantic_places bench_pipeline --model "$(rospack find semantic_places)/models/laser_180.yaml" --json "$out/pipeline.json"
echo
echo "== scan simulator (ray casting) =="
rosrun semantic_places bench_simulator --json "$out/simulator.json"
echo
echo "results: $out/*.json"
