#!/usr/bin/env bash
# `make demo`: the main job on data the package owns. Generates three training buildings and one unseen test
# building, trains the laser place classifier on scans simulated in the training buildings (as Rottmann et al.
# trained on simulated scans) and evaluates it on the unseen building; with ../shared/data present, also on the
# real Intel Research Lab scans.
set -euo pipefail
out=${1:?usage: demo.sh OUT_DIR}
mkdir -p "$out"
rooms="office=room,kitchen=room,toilet=room,lab=room,meeting=room,printer=room,stairs=corridor"
scanner=(--fov 180 --beams 180 --max-range 20)

echo "== 1. generate buildings =="
for s in 1 2 3 101; do
  rosrun semantic_places generate_world --seed "$s" --out "$out/world_$s"
done

echo
echo "== 2. train (corridor / doorway / room) on buildings 1-3 =="
rosrun semantic_places train --maps "$out"/world_{1,2,3}/map.yaml --class-map "$rooms" "${scanner[@]}" \
  --samples 12000 --seed 1 --out "$out/model.yaml"

echo
echo "== 3. evaluate on the unseen building 101 (simulated scans) =="
rosrun semantic_places evaluate --model "$out/model.yaml" --maps "$out/world_101/map.yaml" --class-map "$rooms" \
  --samples 3000 --seed 2

intel="${SEMANTIC_PLACES_DATA:-../shared/data}/scans/intel.scans.jsonl"
if [ -f "$intel" ]; then
  echo
  echo "== 4. evaluate on the real Intel Research Lab scans ($intel) =="
  rosrun semantic_places evaluate --model "$out/model.yaml" --scans "$intel" --class-map "$rooms"
else
  echo
  echo "(real Intel scans not found at $intel: skipping the real-data evaluation)"
fi
echo
echo "demo output: $out (model.yaml, world_*/preview.png)"
