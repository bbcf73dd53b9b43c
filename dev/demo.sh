#!/usr/bin/env bash
# `make demo`: the main job on data the package owns (no downloads, no third-party data needed):
#  0. play the shipped bag test/data/sim_run.bag through the nodelets (launch/demo.launch; rviz when a display is
#     present) and print raw and HMM-filtered accuracy against the bag's ground truth;
#  1. generate an office building the shipped models have never seen, and drive a simulated robot through it;
#  2. classify that run (and the committed test run) with the shipped 360-degree model;
#  3. train a fresh model on three other generated buildings and evaluate it on the unseen one;
#  4. with ../shared/data present, evaluate the shipped 180-degree model on the real Intel Research Lab scans.
set -euo pipefail
out=${1:?usage: demo.sh OUT_DIR}
pkg=$(rospack find semantic_places)
mkdir -p "$out"
rooms="office=room,kitchen=room,toilet=room,lab=room,meeting=room,printer=room,stairs=corridor"

# A private master for the launch, so the demo never talks to a roscore the user has running.
port=${DEMO_ROS_PORT:-11811}
rviz=false
if [ -n "${DISPLAY:-}" ] && command -v rviz >/dev/null; then rviz=true; fi
echo "== 0. the shipped bag test/data/sim_run.bag through the nodelets (launch/demo.launch, 4x, rviz: $rviz) =="
ROS_MASTER_URI=http://127.0.0.1:$port ROS_HOME="$out/ros_home" ROS_LOG_DIR="$out/ros_home/log" \
  roslaunch -p "$port" semantic_places demo.launch rate:=4 use_rviz:=$rviz report_file:="$out/demo_place_accuracy.json" \
  2>&1 | grep -v -e 'Loading nodelet' -e 'waitForService' -e 'Unloading nodelet' -e '^\[.*\] killing on exit' \
             -e 'remappings:' -e '/scan -> /scan' -e '/ground_truth -> '
echo "(the same figures offline: evaluate --model models/laser_360.yaml --bag test/data/sim_run.bag --hmm)"
echo

echo "== 1. a new building (seed 101) and a 2-minute simulated run through it =="
rosrun semantic_places generate_world --seed 101 --out "$out/world_101"
rosrun semantic_places simulate_run --world "$out/world_101" --out "$out/run_101.bag" --duration 120 --seed 3 --camera

echo
echo "== 2. shipped model models/laser_360.yaml on that run (ground truth from /ground_truth/place) =="
rosrun semantic_places evaluate --model "$pkg/models/laser_360.yaml" --bag "$out/run_101.bag" --class-map "$rooms"
echo
echo "   ... and on the committed test run test/data/sim_run.bag"
rosrun semantic_places evaluate --model "$pkg/models/laser_360.yaml" --bag "$pkg/test/data/sim_run.bag" \
  --class-map "$rooms"

echo
echo "== 3. train on buildings 1-3 (360-degree scanner), evaluate on the unseen building 101 =="
for s in 1 2 3; do
  rosrun semantic_places generate_world --seed "$s" --out "$out/world_$s" >/dev/null
done
rosrun semantic_places train --maps "$out"/world_{1,2,3}/map.yaml --class-map "$rooms" --samples 12000 --seed 1 \
  --out "$out/model.yaml" | grep -v ' round '
rosrun semantic_places evaluate --model "$out/model.yaml" --maps "$out/world_101/map.yaml" --class-map "$rooms" \
  --samples 3000 --seed 2

intel="${SEMANTIC_PLACES_DATA:-../shared/data}/scans/intel.scans.jsonl"
echo
if [ -f "$intel" ]; then
  echo "== 4. shipped model models/laser_180.yaml on the real Intel Research Lab scans ($intel) =="
  rosrun semantic_places evaluate --model "$pkg/models/laser_180.yaml" --scans "$intel" --class-map "$rooms" --hmm
else
  echo "(real Intel scans not found at $intel: skipping the real-data evaluation)"
fi
echo
echo "demo output in $out: world_*/preview.png (the buildings), run_101.bag (+ .scans.jsonl), model.yaml"
