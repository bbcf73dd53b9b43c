#!/usr/bin/env bash
# `make models`: rebuilds the default models shipped in models/ from buildings the package generates itself, so
# every shipped file is reproducible with one command (seeds fixed). Takes about a minute.
#   models/laser_360.yaml  360-degree scanner, 360 beams (Rottmann et al.'s set-up), corridor / doorway / room
#   models/laser_180.yaml  180-degree scanner, 180 beams (SICK LMS / Intel log), corridor / doorway / room
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
rooms="office=room,kitchen=room,toilet=room,lab=room,meeting=room,printer=room,stairs=corridor"
# Styles as in dev/experiments/generator_gap.md (the realism settings live in config/world_styles.yaml defaults).
styles=(loop office_corridor l_shape t_junction cluttered_loop loop office_corridor l_shape)
maps=()
for i in "${!styles[@]}"; do
  seed=$((1000 + i))
  rosrun semantic_places generate_world --seed "$seed" --style "${styles[$i]}" --out "$work/world_$seed" >/dev/null
  maps+=("$work/world_$seed/map.yaml")
done
mkdir -p "$root/models"
note="make models: generate_world seeds 1000-$((999 + ${#styles[@]})), styles ${styles[*]}"
common=(--maps "${maps[@]}" --class-map "$rooms" --samples 38500 --seed 1 --max-range 20 --note "$note")
rosrun semantic_places train "${common[@]}" --fov 360 --beams 360 --out "$root/models/laser_360.yaml"
rosrun semantic_places train "${common[@]}" --fov 180 --beams 180 --out "$root/models/laser_180.yaml"
echo "models written: $root/models/laser_360.yaml $root/models/laser_180.yaml"
