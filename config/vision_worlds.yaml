# Buildings for the vision experiment (dev/experiments/vision_features.md; Rottmann et al. 2005, Table 3 and text):
# `generate_world --config config/vision_worlds.yaml --style vision_office --seed N --out DIR`.
#
# Offices, kitchens, labs and seminar (meeting) rooms that look alike to a laser: the same sizes, the same furniture
# mix along the walls and the same chance of a centre table, so only what stands on the furniture and hangs on the
# walls (not in the map) tells them apart. Objects: offices have 1-2 monitors, labs many monitors and oscilloscopes,
# seminar rooms a whiteboard and a projector, kitchens a coffee machine, a sink and a microwave. Toilets, printer
# rooms and stairs are switched off (weight 0). Format and units as config/world_styles.yaml.
default_style: vision_office

defaults:
  layout: loop
  width: 50.0
  height: 34.0
  room_types:
    office:
      weight: 3.0
      min_count: 4
      max_count: 1000
      area: [12.0, 36.0]
      furniture: {desk: 2.0, bench: 1.0, cabinet: 1.0, shelf: 1.0}
      centre_table_probability: 0.3
      objects:
        monitor: {placement: surface, probability: 0.6, max_count: 2, z: 0.25, width: 0.55, depth: 0.2, on: [desk, bench, table]}
        laptop: {placement: surface, probability: 0.3, max_count: 1, z: 0.02, width: 0.35, depth: 0.25, on: [desk, table]}
        plant: {placement: floor_wall, probability: 0.0, max_count: 1, z: 0.5, width: 0.4, depth: 0.4}
    kitchen:
      weight: 1.0
      min_count: 2
      max_count: 1000
      area: [12.0, 36.0]
      furniture: {desk: 2.0, bench: 1.0, cabinet: 1.0, shelf: 1.0}
      centre_table_probability: 0.3
      objects:
        coffee_machine: {placement: surface, probability: 0.9, max_count: 1, z: 0.2, width: 0.3, depth: 0.35, on: [desk, bench, table]}
        sink: {placement: wall, probability: 0.9, max_count: 1, z: 0.9, width: 0.6, depth: 0.45, on: []}
        microwave: {placement: surface, probability: 0.6, max_count: 1, z: 0.15, width: 0.5, depth: 0.35, on: [desk, bench, table]}
        fridge: {placement: floor_wall, probability: 0.0, max_count: 1, z: 0.9, width: 0.6, depth: 0.65}
    lab:
      weight: 1.5
      min_count: 2
      max_count: 1000
      area: [12.0, 36.0]
      furniture: {desk: 2.0, bench: 1.0, cabinet: 1.0, shelf: 1.0}
      centre_table_probability: 0.3
      objects:
        monitor: {placement: surface, probability: 0.8, max_count: 5, z: 0.25, width: 0.55, depth: 0.2, on: [desk, bench, table]}
        oscilloscope: {placement: surface, probability: 0.5, max_count: 2, z: 0.15, width: 0.4, depth: 0.3, on: [desk, bench, table]}
        fire_extinguisher: {placement: wall, probability: 0.0, max_count: 1, z: 0.5, width: 0.2, depth: 0.2}
    meeting:
      weight: 1.5
      min_count: 2
      max_count: 1000
      area: [12.0, 36.0]
      furniture: {desk: 2.0, bench: 1.0, cabinet: 1.0, shelf: 1.0}
      centre_table_probability: 0.3
      objects:
        whiteboard: {placement: wall, probability: 0.9, max_count: 1, z: 1.4, width: 1.8, depth: 0.05}
        screen: {placement: wall, probability: 0.0, max_count: 1, z: 1.8, width: 2.0, depth: 0.05}
        projector: {placement: ceiling, probability: 0.7, max_count: 1, z: 2.6, width: 0.35, depth: 0.3}
        laptop: {placement: surface, probability: 0.5, max_count: 2, z: 0.02, width: 0.35, depth: 0.25, on: [desk, table]}
    toilet: {weight: 0.0, min_count: 0}
    printer: {weight: 0.0, min_count: 0}
    stairs: {weight: 0.0, min_count: 0}

styles:
  vision_office:
    description: "a loop office floor whose offices, kitchens, labs and seminar rooms differ only by their objects"
