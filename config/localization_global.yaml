# Overrides of config/localization.yaml for global localization in buildings of look-alike rooms (issue 5's
# experiment settings, README "Measured, second pass": tuned on ambiguous_corridor seed 1 and ambiguous_loop seed 2,
# 100 % success on the three untuned worlds against 50-90 % without them). Loaded after localization.yaml by
# `roslaunch semantic_places localization.launch overrides:=$(rospack find semantic_places)/config/localization_global.yaml`.
# The defaults (amcl-like, untempered laser) suit pose tracking; from a global cloud they let the first scans collapse
# the cloud onto one of the identical corridors, and nothing brings the filter back.

# Semantic sensor resetting (augmented MCL, injected poses drawn from cells of the observed place class).
recovery: semantic
recovery_alpha_slow: 0.05
recovery_alpha_fast: 0.5
recovery_max_fraction: 0.1
# A softer likelihood field, every 20th beam, tempered (laser_alpha): the cloud stays multi-modal long enough for the
# place observations to pick the right room.
laser_sigma_hit: 0.5
laser_likelihood_max_dist: 1.0
laser_decimation: 20
laser_alpha: 0.2
semantic_alpha: 0.5
pose_estimate: cluster
