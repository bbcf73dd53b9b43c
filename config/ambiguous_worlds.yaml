# Geometrically ambiguous buildings for the semantic localization experiment (issue 5):
#   generate_world --config config/ambiguous_worlds.yaml --style ambiguous_corridor --seed N --out DIR
# Every room has the same size, no furniture and no object that shows in the map, every door is open and of one
# width, the walls are smooth: the rooms along a corridor differ only in their type (office, kitchen, lab,
# meeting), so a laser sees the same thing in each of them and only the place class tells them apart.
# Format and merge rules: config/world_styles.yaml (mappings merge key by key; a weight / probability of 0 drops a
# room type / object). Units: m, m^2, rad.
default_style: ambiguous_corridor

defaults:
  layout: straight
  width: 40.0
  height: 15.0
  corridor_width: [2.0, 2.0]
  room_width: [4.0, 4.0]
  room_depth: [5.5, 5.5]
  large_room_probability: 0.0
  end_room_probability: 0.0
  door_width: [0.9, 0.9]
  door_open_probability: 1.0
  door_half_open_probability: 0.0
  door_closed_probability: 0.0
  second_door_probability: 0.0
  neighbour_door_probability: 0.0
  clutter_density: 0.0
  chair_probability: 0.0
  wall_roughness: 0.0
  corridor_pier_density: 0.0
  door_recess_probability: 0.0
  desk_legs_probability: 0.0
  room_types:
    office: {weight: 1.0, min_count: 1, centre_table_probability: 0.0,
             objects: {plant: {probability: 0.0}}}
    kitchen: {weight: 1.0, min_count: 1, max_count: 1000, centre_table_probability: 0.0,
              objects: {fridge: {probability: 0.0}}}
    lab: {weight: 1.0, min_count: 1, centre_table_probability: 0.0}
    meeting: {weight: 1.0, min_count: 1, max_count: 1000, centre_table_probability: 0.0}
    toilet: {weight: 0.0, min_count: 0, objects: {toilet: {probability: 0.0}}}
    printer: {weight: 0.0, min_count: 0, objects: {printer: {probability: 0.0}}}
    stairs: {weight: 0.0, min_count: 0}
  common_objects:
    person: {probability: 0.0}
  corridor_objects:
    plant: {probability: 0.0}
    cabinet: {probability: 0.0}
    shelf: {probability: 0.0}

styles:
  ambiguous_corridor:
    description: "a 40 x 15 m slab: one straight corridor with identical 4 x 5.5 m rooms on both sides"
  ambiguous_loop:
    description: "a 40 x 30 m ring corridor around a core of identical rooms (plus identical rooms outside)"
    layout: loop
    height: 30.0
  ambiguous_ring:
    description: "a square ring corridor around a solid core, 5 identical rooms outside each side: the walls and doors are the same after a 90 deg turn, only the room types differ"
    layout: ring
    width: 35.0
    height: 35.0
    wall_thickness: 0.1
