# Parameters of the semantic_places/SemanticFusion nodelet (private, read once at start-up; a bad value is a fatal
# error naming the parameter). ~masses (the ds_masses.yaml of learn_masses, required) is set by
# launch/semantic_fusion.launch from its `masses` arg.

# Combination rule of each class frame: dempster (Siemiatkowska et al. Eq. 5-9, Eq. 9 read as the conflict K) or
# yager (the conflict goes to the whole frame; not associative). Default: dempster
rule: dempster
# Room decision: belief (argmax Bel = m_h, ties by BetP then by training places; the paper's), pignistic (argmax
# BetP per class frame, ties by training places) or full_frame (argmax BetP of the Dempster combination of all
# class frames refined to the full frame). pignistic labels 74.7 % of the visited rooms right against 63.2 % for
# belief, with the place classifier and min_object_mass 0.1 (README). Default: belief (the code); set here: pignistic
decision: pignistic
# Below this Bel (decision belief) a room stays "unknown". Unit: none, [0, 1]. Default: 0.0
min_belief: 0.0

# Object types whose largest m_h or m_nh over the classes is below this give no evidence (a person, seen in every
# kind of room, has masses of at most 0.07 that only add noise). 0 keeps every type, as the paper.
# Unit: none, [0, 1]. Default: 0.0 (the code and the paper); set here: 0.1
min_object_mass: 0.1
# Object detections with a lower detector score are ignored. Unit: none, [0, 1]. Default: 0.5
min_score: 0.5
# Same-type detections closer than this (map frame) are one object instance, fused once. Unit: m. Default: 0.6
association_radius: 0.6
# Sightings of an instance before it is fused (single false alarms are not). Unit: count, >= 1. Default: 2
min_sightings: 2
# The object's room is looked up this far back from the object towards the camera, so that an object on a wall
# is not put in the room behind the wall; an object seen through an open door still lands behind the door.
# Unit: m, >= 0. Default: 0.3
wall_margin: 0.3
# An object whose wall_margin point is a wall or furniture (whose cells are no room's) takes the first room cell
# along the line of sight from the object back to the camera within this distance, before its own cell and the
# snap below (both may be the neighbour's behind a thin wall). Unit: m, [0, 10], 0 = off. Default: 2.0 (1.5 before
# the look-around runs: README "Measured (fusion)")
sight_line_search: 2.0
# An object outside every room goes to the nearest room cell within this distance. Unit: m, [0, 10]. Default: 0.5
snap_radius: 0.5

# Fuse the place classifier (`place`): per room the mean probabilities p of the scans taken there give
# (w p, w (1 - p), 1 - w) to the fusion class of the same name, w = place_weight * n / (n + place_n0).
# Unit: bool. Default: true
use_place: true
# Unit: none, [0, 1). Default: 0.5
place_weight: 0.5
# Unit: scans, >= 0. Default: 20.0
place_n0: 20.0
# Scans whose most probable class is one of these are not used (a doorway belongs to two rooms). Default: [doorway]
place_ignore: [doorway]
# Fusion class -> place classifier class, when the classifier is coarser than the fusion (the shipped models know
# corridor, doorway and room): comma form "office=room,..." or a YAML mapping. A fusion class is covered by its
# target when the classifier has that class, else by the classifier class of its own name, else by none (no place
# evidence). A classifier class covering one fusion class gives it (w p, w (1 - p), 1 - w); covering several
# (room: office, kitchen, ...) it gives each of them only (0, w (1 - p), 1 - w (1 - p)): "a room" cannot single out
# an office, but "not a room" speaks against it. Use the map the model was trained with (its `class_map`; the shipped
# models: stairs=corridor). Default: "" (names must match); set here: the shipped models' map.
place_class_map: "kitchen=room,lab=room,meeting=room,office=room,printer=room,stairs=corridor,toilet=room"
# Decision belief or pignistic: give a room its best class only when the belief in it exceeds the belief against it
# (m_h > m_nh), else leave it "unknown". Off (the paper's argmax), a room with no support for any class gets the
# most frequent class nothing speaks against. Unit: bool. Default: false
require_support: false
# Our addition (0: off, the paper's variant): weight w of the room-area evidence, the masses of the room's floor-area
# bin in the ~masses file's room_area section (learn_masses --area-edges; the shipped file: one edge at 32 m^2),
# discounted by w, for observed rooms not flagged as corridors. Labels 82.1 % of the visited rooms right against
# 75.8 % without it (README). A mass file without room_area and a weight > 0 is a fatal error.
# Unit: none, [0, 1]. Default: 0.0 (the code); set here: 0.5
area_weight: 0.5
# Use the filtered (HMM) probabilities of `place` instead of the single-scan ones. Unit: bool. Default: true
use_filtered_place: true

# Fuse the corridor rules of the segmentation (eccentricity, compactness, longest side): a corridor gets
# (c, 0, 1 - c) for corridor and (0, c, 1 - c) for the other classes, a room (0, c, 1 - c) for corridor; only for
# rooms with at least one observation (a room never observed keeps m_uh = 1). Unit: bool. Default: true
use_corridor_rules: true
# c above. Unit: none, [0, 1). Default: 0.6 in the code; 0.8 here (chosen on evaluate_fusion seeds 11-20 with the
# settings of this file: 0.6 / 0.8 / 0.9 / 0.95 gave 82 / 83 / 83 / 83 of 93 rooms; README "Measured (fusion)")
corridor_mass: 0.8

# Room segmentation of `map` (core/room_segmentation.h): doors (door detections on `doors` and a geometric doorway
# finder), morphological or distance (Bormann et al.). Default: doors
segmentation_method: doors
# Unit: m^2. Defaults: 1.0, 47.0
room_area_min: 1.0
room_area_max: 47.0
# Passages narrower than this are doorways for the geometric finder. Unit: m. Default: 1.0
door_width: 1.0
# Obstacles up to this area that only one room surrounds (free-standing furniture) belong to that room: its layers
# and labels cover them. 0: obstacle cells are never in a room (the papers). Unit: m^2, >= 0. Default: 1.0
furniture_area: 1.0
# Door detections below this confidence are ignored; detections closer than door_merge_distance to a known door
# are the same door. A new door triggers a new segmentation after at most resegment_period.
# Units: none, m, s. Defaults: 0.5, 0.5, 5.0
min_door_confidence: 0.5
door_merge_distance: 0.5
resegment_period: 5.0
# Map cells with an occupancy value in [0, free_threshold] are free. Unit: percent, [0, 100]. Default: 25
free_threshold: 25

# Frames (REP 105): the map frame of the layers and of the fusion, and the robot base (position of `place`).
# Defaults: map, base_link
map_frame: map
base_frame: base_link
# How long to wait for a transform of an input's stamp. Unit: s, [0, 5]. Default: 0.1
tf_timeout: 0.1

# Latched full layers are republished at most this often when they changed (partial updates go out at once on
# <topic>_updates). Unit: s, > 0. Default: 5.0
full_period: 5.0

# Semantic map file of ~save_map / ~load_map with an empty path; loaded at start-up when it exists (the map survives
# a restart). Empty: none. Default: ""
map_file: ""
