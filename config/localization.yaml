# Parameters of the semantic_places/SemanticLocalization nodelet (private, read once at start-up; a bad value is a
# fatal error naming the parameter and the nodelet then does nothing). Names and defaults follow amcl where amcl
# has the parameter. ~map_file, ~model, ~mode and the initial pose are set by launch/localization.launch.

# Which terms weight the particles: semantic (place classifications, no laser model: Rottmann et al. 2005's
# experiment), laser (MRPT likelihood field only: the amcl-like baseline), semantic_laser (both) or odometry (only
# the occupancy prior). semantic and semantic_laser need ~map_file (labels) and ~model (confusion matrix).
# Unit: none. Default: semantic_laser
mode: semantic_laser

# Class names of the labelled map -> classes of the place model, as `train --class-map` (comma form). The shipped
# models know corridor, doorway and room; generated buildings label offices, kitchens, ... separately. Map classes
# the model does not know after this renaming count as unlabelled (they do not discriminate).
# Unit: none. Default: "" (identity)
class_map: "office=room,kitchen=room,toilet=room,lab=room,meeting=room,printer=room"

# What of each semantic_places/PlaceClassification on `place` is fused: label (the single-scan hard label through
# the model's confusion matrix, Rottmann Eq. 5: the paper's form), probabilities (the expected likelihood over the
# classifier's probabilities) or filtered (the same over the HMM-filtered probabilities).
# Unit: none. Default: label
place_input: label
# A filter step fuses the newest place classification only when its stamp is at most this far from the scan's.
# Unit: s. Finite and > 0. Default: 0.5
place_max_age: 0.5
# Where the class of each map cell comes from: map (the labelled map's labels section) or fusion (the rooms fused by
# semantic_places/SemanticFusion, subscribed on `semantic_grid`; rooms never observed are uniform). Default: map
semantic_source: map

# Time going backwards (a bag loop, a clock reset): a scan stamp older than the newest by more than
# time_jump_tolerance is a jump back; the map is kept and the particles are redrawn per time_jump_reset
# (initial_pose | last_estimate | global). A scan or place more than max_future ahead of ROS time is skipped.
# Unit: s, s. Finite and > 0. Defaults: 1.0, 10.0, initial_pose
time_jump_tolerance: 1.0
max_future: 10.0
time_jump_reset: initial_pose

# The pose reported on amcl_pose and used for map -> odom: cluster (amcl: the weighted mean of the heaviest cluster
# of particles, bins of cluster_xy x cluster_xy x cluster_a that touch form a cluster; stays on one mode of a
# multimodal cloud) or mean (of all particles). Default: cluster
pose_estimate: cluster
# Unit: m, rad. Finite and > 0 (cluster_a <= 2 pi). Defaults (amcl's): 0.5, 0.1745 (10 deg)
cluster_xy: 0.5
cluster_a: 0.1745

# Semantic term of Eq. 5, per filter step: log-likelihood semantic_alpha * log(eps + (1 - eps) P(z | place(x))).
# alpha < 1 tempers autocorrelated classifications; eps is the floor that keeps a particle alive through one
# misclassification. Unit: none. alpha in (0, 1], eps in [0, 1). Defaults: 1.0, 0.1
semantic_alpha: 1.0
semantic_epsilon: 0.1
# p(x | m) of Eq. 5: weight inversely proportional to the occupancy at x, once per step (not in laser mode),
# floored at occupancy_prior_floor (> 0). Defaults: true, 0.001
occupancy_prior: true
occupancy_prior_floor: 0.001

# Particles. Without kld_adaptive the filter keeps max_particles and resamples when the effective sample size
# falls below resample_ess * N; with it (amcl always adapts) a reset draws max_particles and MRPT's KLD sampling
# (exact chi2 quantile) keeps between min_particles and max_particles. Unit: particles. 1 <= min <= max.
# Defaults: 100, 5000
min_particles: 100
max_particles: 5000
# Unit: none (bool). Default: false
kld_adaptive: false
# KLD bound: error kld_err between the true and the sampled distribution with probability kld_z (amcl's names;
# MRPT's KLD_epsilon and 1 - KLD_delta). Units: none. Defaults: 0.01, 0.99
kld_err: 0.01
kld_z: 0.99
# KLD histogram bins (amcl hard-codes 0.5 m and 10 deg). Units: m, rad. Defaults: 0.2, 0.0873 (5 deg)
kld_bin_xy: 0.2
kld_bin_a: 0.0873
# Unit: fraction of N. (0, 1]. Default: 0.5
resample_ess: 0.5

# Recovery from a wrong mode (augmented MCL, Probabilistic Robotics Table 8.3; amcl's recovery_alpha_slow/_fast):
# w_slow and w_fast follow the mean observation likelihood with these rates, and when w_fast < w_slow each particle
# is replaced with probability 1 - w_fast / w_slow (at most recovery_max_fraction) by a pose uniform over free
# space (recovery: uniform) or from cells of the observed place class, weighted by P(z | class) (recovery: semantic,
# "semantic sensor resetting"; uniform when no place label is given). none | uniform | semantic. Default: none
# (as amcl). With the experiment's settings (config/localization_global.yaml) it took global localization in
# look-alike buildings from 50-90 % to 100 % of the runs (README); whether it helps with this file's untempered laser
# settings is not measured, so it stays off here.
recovery: none
# Units: 1 / update. 0 <= slow < fast <= 1 when on (Thrun: slow << fast). Defaults: 0.0, 0.0 (amcl's: 0.001, 0.1,
# which never injected in our runs; the experiments use 0.05, 0.5)
recovery_alpha_slow: 0.0
recovery_alpha_fast: 0.0
# Unit: fraction of N. [0, 1]. Default: 0.25
recovery_max_fraction: 0.25
# Modes semantic and odometry without KLD: the lean filter step (the same odometry model and Eq. 5 term as MRPT's
# step, 2.8x faster: 1.9 ms for 10,000 particles from a global cloud) instead of MRPT's CMonteCarloLocalization2D.
# Unit: bool. Default: false (the code); set here: true
semantic_fast_path: true

# Filter steps: after this much odometry translation or rotation since the previous step (amcl's names), and on
# the first scan after start, initialpose or global_localization, and after request_nomotion_update.
# Units: m, rad. Defaults: 0.2, 0.5236 (pi / 6)
update_min_d: 0.2
update_min_a: 0.5236

# Motion model: MRPT's Gaussian odometry model with amcl's roles of the alphas, standard deviations per filter
# step: std_xy = odom_std_xy + odom_alpha3 * translation + odom_alpha4 * |rotation|,
# std_yaw = odom_std_a + odom_alpha2 * translation + odom_alpha1 * |rotation| (MRPT 2.5.8's Thrun sample model
# gives every particle the same increment, so it is not used).
# Units: rad/rad, rad/m, m/m, m/rad; m, rad. Defaults: 0.1, 0.05, 0.1, 0.02; 0.02, 0.01
odom_alpha1: 0.1
odom_alpha2: 0.05
odom_alpha3: 0.1
odom_alpha4: 0.02
odom_std_xy: 0.02
odom_std_a: 0.01

# Likelihood-field laser model (MRPT lmLikelihoodField_Thrun; amcl's names): hit std, mixture weights, longest
# beam used, distance beyond which a beam end counts as unexplained, and every n-th beam used.
# Units: m, none, none, m, m, beams. Defaults: 0.2, 0.95, 0.05, 30.0, 0.3, 10
laser_sigma_hit: 0.2
laser_z_hit: 0.95
laser_z_rand: 0.05
laser_max_range: 30.0
laser_likelihood_max_dist: 0.3
laser_decimation: 10
# Tempering exponent of the laser log-likelihood (ours; 1 = MRPT's likelihood field unchanged). Below 1 the laser
# collapses a global particle cloud less early, leaving the place observations time to act. Unit: none. (0, 1].
# Default: 1.0
laser_alpha: 1.0

# global_localization draws particles uniformly over the cells with P(free) >= free_threshold.
# Unit: probability. Default: 0.7
free_threshold: 0.7
# Diagnostics report "converged" when the position std (larger eigenvalue) and the heading std are below these.
# Units: m, rad. Defaults: 0.5, 0.2618 (15 deg)
converged_std_xy: 0.5
converged_std_a: 0.2618
# Seed of the filter's random generator: the same inputs give the same particles. Unit: none. >= 0. Default: 1
seed: 1

# Frames (REP 105): the nodelet publishes global_frame_id -> odom_frame_id, computed from its pose estimate of
# base_frame_id and the odom_frame_id -> base_frame_id transform of tf. Three different frames.
# Defaults: odom, base_link, map
odom_frame_id: odom
base_frame_id: base_link
global_frame_id: map
# map -> odom is stamped with the scan time plus this (valid that far into the future, as amcl's), and re-sent
# on every scan. Unit: s. Finite and >= 0. Default: 0.1
transform_tolerance: 0.1
# Publish map -> odom at all (false: amcl_pose and particlecloud only). Unit: none (bool). Default: true
tf_broadcast: true

# Initial pose in global_frame_id (Gaussian; launch/localization.launch sets these from its args).
# Units: m, m, rad; m^2, m^2, rad^2. Defaults: 0, 0, 0; 0.25, 0.25, 0.0685 ((pi / 12)^2)
initial_pose_x: 0.0
initial_pose_y: 0.0
initial_pose_a: 0.0
initial_cov_xx: 0.25
initial_cov_yy: 0.25
initial_cov_aa: 0.0685
