#!/usr/bin/env bash
# `make bench`: runs the package's benchmarks and collects their JSON in one folder. Benchmarks print figures; they
# are not timed tests. Each compares against a baseline run in the same process where one exists.
set -euo pipefail
out=${1:?usage: bench.sh OUT_DIR}
mkdir -p "$out"
echo "== feature extraction (per scan) =="
rosrun semantic_places bench_features --json "$out/features.json"
echo
echo "== boosting: our trainer vs OpenCV cv::ml::Boost on identical data (synthetic, F = 150) =="
rosrun semantic_places bench_boosting --json "$out/boosting.json" ${BENCH_BOOSTING_ARGS:-}
echo
data=${SEMANTIC_PLACES_DATA:-../shared/data}
if [ -d "$data/maps" ]; then
  echo "== boosting on real features: 51,334 scans simulated in the shared labelled maps (38,501 train), corridor vs rest =="
  rooms="office=room,kitchen=room,toilet=room,lab=room,meeting=room,printer=room,stairs=corridor"
  rosrun semantic_places train --maps "$data"/maps/*/map.yaml --class-map "$rooms" --fov 180 --beams 180 \
    --samples 51334 --rounds 1 --dump-features "$out/real_features.csv" --out "$out/unused_model.yaml" >/dev/null
  rosrun semantic_places bench_boosting --csv "$out/real_features.csv" --positive corridor \
    --json "$out/boosting_real.json" ${BENCH_BOOSTING_ARGS:-}
  rm -f "$out/real_features.csv" "$out/unused_model.yaml"
else
  echo "(no $data/maps: skipping the boosting benchmark on real-map features)"
fi
echo
echo "== whole pipeline per scan with the shipped 180-degree model =="
rosrun semantic_places bench_pipeline --model "$(rospack find semantic_places)/models/laser_180.yaml" --json "$out/pipeline.json"
echo
echo "== scan simulator (ray casting) =="
rosrun semantic_places bench_simulator --json "$out/simulator.json"
echo
echo "== semantic localization: one particle-filter update, 10,000 particles, laser vs semantic + laser vs semantic =="
rosrun semantic_places bench_localization --json "$out/localization.json"
echo
echo "== door detector: ms per 640x480 organized cloud, one thread =="
rosrun semantic_places bench_doors --json "$out/doors.json"
echo
echo "== object detectors: ms per 640x480 image, one core =="
rosrun semantic_places bench_vision --json "$out/vision.json"
echo
echo "== Dempster-Shafer fusion: one update on a 2000 x 2000 map =="
rosrun semantic_places bench_fusion --json "$out/fusion.json"
echo
if [ -d "$data/segmentation" ]; then
  echo "== room segmentation on the ground-truth maps (recall / precision, Bormann et al.) =="
  rosrun semantic_places bench_segmentation "$data/segmentation"
else
  echo "(no $data/segmentation: skipping the segmentation benchmark)"
fi
echo
echo "results: $out/*.json"
