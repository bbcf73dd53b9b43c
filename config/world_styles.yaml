# Styles of procedural office buildings for `generate_world --config world_styles.yaml --style NAME --seed N`.
#
# `defaults:` applies to every style; each entry of `styles:` is merged over it (mappings key by key, so a style
# names only what it changes; to drop a room type or an object set its weight / probability to 0). Keys that are
# not given keep the built-in defaults of WorldConfig (src/core/world_config.cpp), which are the values below: a
# unit test checks that this section and the built-in defaults agree. Unknown keys are errors.
#
# Units: m, m^2, rad; probabilities in [0, 1]; ranges are [min, max] and drawn uniformly.
default_style: loop

defaults:
  layout: loop                  # straight (alias office_corridor) | l_shape | t_junction | loop | ring (square, 90 deg symmetric; config/ambiguous_worlds.yaml)
  width: 60.0                   # m, building extent along x, facade to facade
  height: 40.0                  # m, building extent along y
  margin: 1.0                   # m, unknown border around the building in the map
  resolution: 0.05              # m per cell
  outside_unknown: true         # outside cells are unknown (205) in map.png; false: occupied (0)
  corridor_width: [1.6, 3.0]    # m, wall centre to wall centre (real maps: 1.4-2.8 m; generator_gap.md)
  wing_depth: [13.0, 16.0]      # m, facade to facade depth of a wing (l_shape, t_junction)
  room_width: [3.0, 5.5]        # m, room extent along its corridor
  room_depth: [4.0, 6.5]        # m, room extent away from the corridor; deeper blocks get a second row of rooms
  large_room_probability: 0.15  # chance that a room along a corridor is drawn from large_room_width
  large_room_width: [6.0, 10.0] # m
  end_room_probability: 0.5     # chance of a block of rooms across each corridor end (straight, l_shape, t_junction)
  wall_thickness: 0.15          # m, interior walls (rounded to whole cells)
  outer_wall_thickness: 0.3     # m, facade (>= wall_thickness)
  door_width: [0.7, 1.2]        # m, clear opening
  door_clearance: 0.2           # m, minimum distance from an opening to a room corner
  door_open_probability: 0.5    # the three door-state probabilities must sum to 1
  door_half_open_probability: 0.3
  door_closed_probability: 0.2  # a closed door is a one-cell leaf across the opening, occupied in the map
  half_open_angle: [0.6981, 1.3090]  # rad, leaf angle from closed for half-open doors (40..75 deg)
  doorway_label_depth: 0.3      # m, the doorway label extends this far beyond both wall faces
  second_door_probability: 0.3  # chance of a second corridor door for a room with a long corridor wall
  neighbour_door_probability: 0.1  # chance of an extra door between two adjacent rooms
  clutter_density: 0.35         # fraction of a room's wall length lined with furniture
  chair_probability: 0.8        # chance of a chair at each desk / bench / table place
  chair_radius: [0.06, 0.12]    # m, a chair at laser height: its column / base, not the seat
  # Realism of walls and corridors (dev/experiments/generator_gap.md: measured against real Intel scans and scans
  # simulated in real maps). Piers, door niches and see-through desks are available but off: they did not help.
  wall_roughness: 0.3           # fraction of free wall faces covered by small bumps (skirting, radiators, frames)
  wall_bump_length: [0.05, 0.3] # m, bump extent along the wall
  wall_bump_depth: [0.05, 0.1]  # m, bump extent away from the wall
  corridor_pier_density: 0.0    # wall piers / columns per metre of corridor wall face
  corridor_pier_width: [0.3, 1.0]  # m, along the wall
  corridor_pier_depth: [0.1, 0.5]  # m, into the corridor
  door_recess_probability: 0.0  # chance that a corridor door sits in a niche between two piers
  door_recess_depth: [0.2, 0.5] # m
  door_recess_width: [0.2, 0.6] # m, each flanking pier along the wall
  desk_legs_probability: 0.0    # chance that a desk / bench is drawn as legs (+ pedestal), see-through at laser height
  pedestal_probability: 0.5     # chance of a drawer pedestal under such a desk

  # Room types: class name (office, kitchen, toilet, lab, meeting, printer, stairs, room) -> settings.
  #   weight: relative frequency among the types whose area range fits a room
  #   min_count / max_count: bounds on the number of rooms of the type (min_count only if fitting rooms exist)
  #   area: [min, max] m^2 of interior floor the type accepts
  #   furniture: kind -> weight of the pieces along the walls; kinds: desk (with a chair), bench (chairs),
  #              counter, cabinet, shelf (empty: no furniture)
  #   centre_table_probability: chance of a table (four legs in the map) with chairs in the middle
  #   objects: type -> {placement, probability, max_count, z, width, depth, on}
  #     placement: surface (on furniture: z above its top; `on` lists the allowed kinds: desk, bench, counter,
  #                cabinet, shelf, table), wall (against a wall, not in the map), floor_wall (floor-standing against a
  #                wall: its width x depth footprint is occupied in the map), floor (anywhere on free floor, not in
  #                the map: people), ceiling (near the room centre)
  #     probability: chance of each of max_count trials; z: m, height of the object's centre above the floor
  #     width, depth: m, footprint along / away from the wall
  room_types:
    office:
      weight: 6.0
      min_count: 0
      max_count: 1000
      area: [8.0, 32.0]
      furniture: {desk: 3.0, cabinet: 1.5, shelf: 1.0}
      centre_table_probability: 0.1
      objects:
        monitor: {placement: surface, probability: 0.8, max_count: 3, z: 0.25, width: 0.55, depth: 0.2, on: [desk]}
        laptop: {placement: surface, probability: 0.3, max_count: 2, z: 0.02, width: 0.35, depth: 0.25, on: [desk, table]}
        plant: {placement: floor_wall, probability: 0.25, max_count: 1, z: 0.5, width: 0.4, depth: 0.4}
    kitchen:
      weight: 1.0
      min_count: 1
      max_count: 3
      area: [8.0, 35.0]
      furniture: {counter: 4.0, cabinet: 1.0}
      centre_table_probability: 0.6
      objects:
        coffee_machine: {placement: surface, probability: 0.9, max_count: 1, z: 0.2, width: 0.3, depth: 0.35, on: [counter]}
        sink: {placement: surface, probability: 1.0, max_count: 1, z: 0.0, width: 0.6, depth: 0.45, on: [counter]}
        microwave: {placement: surface, probability: 0.6, max_count: 1, z: 0.15, width: 0.5, depth: 0.35, on: [counter]}
        fridge: {placement: floor_wall, probability: 0.9, max_count: 1, z: 0.9, width: 0.6, depth: 0.65}
    toilet:
      weight: 1.0
      min_count: 1
      max_count: 4
      area: [2.5, 16.0]
      furniture: {}
      centre_table_probability: 0.0
      objects:
        toilet: {placement: floor_wall, probability: 1.0, max_count: 3, z: 0.4, width: 0.4, depth: 0.7}
        washbasin: {placement: wall, probability: 1.0, max_count: 2, z: 0.85, width: 0.5, depth: 0.4}
    lab:
      weight: 1.5
      min_count: 0
      max_count: 1000
      area: [14.0, 80.0]
      furniture: {bench: 3.0, shelf: 1.0, cabinet: 1.0}
      centre_table_probability: 0.2
      objects:
        monitor: {placement: surface, probability: 0.7, max_count: 4, z: 0.25, width: 0.55, depth: 0.2, on: [bench, desk]}
        oscilloscope: {placement: surface, probability: 0.4, max_count: 2, z: 0.15, width: 0.4, depth: 0.3, on: [bench]}
        fire_extinguisher: {placement: wall, probability: 0.3, max_count: 1, z: 0.5, width: 0.2, depth: 0.2}
    meeting:
      weight: 1.0
      min_count: 1
      max_count: 3
      area: [14.0, 60.0]
      furniture: {cabinet: 1.0}
      centre_table_probability: 1.0
      objects:
        whiteboard: {placement: wall, probability: 0.9, max_count: 1, z: 1.4, width: 1.8, depth: 0.05}
        screen: {placement: wall, probability: 0.4, max_count: 1, z: 1.8, width: 2.0, depth: 0.05}
        projector: {placement: ceiling, probability: 0.7, max_count: 1, z: 2.6, width: 0.35, depth: 0.3}
        laptop: {placement: surface, probability: 0.5, max_count: 3, z: 0.02, width: 0.35, depth: 0.25, on: [table]}
    printer:
      weight: 0.6
      min_count: 0
      max_count: 2
      area: [4.0, 15.0]
      furniture: {cabinet: 1.0, shelf: 1.0}
      centre_table_probability: 0.0
      objects:
        printer: {placement: floor_wall, probability: 1.0, max_count: 2, z: 0.5, width: 0.9, depth: 0.7}
    stairs:
      weight: 0.3
      min_count: 0
      max_count: 2
      area: [8.0, 30.0]
      furniture: {}
      centre_table_probability: 0.0
      objects: {}
  # Objects tried in every room and in the corridor.
  common_objects:
    person: {placement: floor, probability: 0.25, max_count: 2, z: 0.9, width: 0.5, depth: 0.3}
  # Objects tried in the corridor only (no `surface` placement there).
  corridor_objects:
    fire_extinguisher: {placement: wall, probability: 0.8, max_count: 3, z: 0.5, width: 0.2, depth: 0.2}
    plant: {placement: floor_wall, probability: 0.5, max_count: 3, z: 0.5, width: 0.4, depth: 0.4}
    cabinet: {placement: floor_wall, probability: 0.8, max_count: 30, z: 0.6, width: 1.0, depth: 0.45}
    shelf: {placement: floor_wall, probability: 0.6, max_count: 20, z: 0.9, width: 1.2, depth: 0.35}

styles:
  office_corridor:
    description: "a double-loaded straight corridor along a 60 x 15 m slab, often with rooms across its ends"
    layout: straight
    width: 60.0
    height: 15.0
    room_depth: [4.5, 6.5]
    end_room_probability: 0.7
  l_shape:
    description: "two wings at right angles, each with a central corridor, meeting in an L"
    layout: l_shape
    width: 50.0
    height: 40.0
  t_junction:
    description: "a long top wing and a centred stem; the corridors meet in a T junction"
    layout: t_junction
    width: 60.0
    height: 40.0
  loop:
    description: "the default: a ring corridor around a core of rooms (with a cross corridor when the core is deep)"
  cluttered_loop:
    description: "the loop with denser furniture, more closed doors and thicker walls"
    clutter_density: 0.6
    wall_thickness: 0.25
    door_open_probability: 0.3
    door_half_open_probability: 0.3
    door_closed_probability: 0.4
    common_objects:
      person: {probability: 0.4}
