# semantic_places place model: a decision list of binary AdaBoost classifiers (Rottmann et al. 2005).
# Stage k: F(x) = sum alpha h(x) over its stumps; positive when F > 0, else the next stage; the last class
# in order is the default. threshold: h = +1 if polarity*f < polarity*theta else -1 (Eq. 1);
# interval: h = polarity if theta_lo < f < theta_hi else -polarity (Eq. 2).
# P_k = 1/(1+exp(-2(a F + b))); P(c_k|x) = P_k prod_{j<k} (1 - P_j), the last class gets the rest.
format: semantic_places/place_model
format_version: 1
created_by: semantic_places train
classes: [corridor, office]
features:
  set_id: mozos_bp+siemiatkowska/v1/00b6f645
  version: 1
  count: 215
  names:
    - B1_mean_diff
    - B2_std_diff
    - B3_mean_diff_cut_0.15
    - B3_mean_diff_cut_0.3
    - B3_mean_diff_cut_0.45
    - B3_mean_diff_cut_0.6
    - B3_mean_diff_cut_0.75
    - B3_mean_diff_cut_0.9
    - B3_mean_diff_cut_1.05
    - B3_mean_diff_cut_1.2
    - B3_mean_diff_cut_1.35
    - B3_mean_diff_cut_1.5
    - B3_mean_diff_cut_1.65
    - B3_mean_diff_cut_1.8
    - B3_mean_diff_cut_1.95
    - B3_mean_diff_cut_2.1
    - B3_mean_diff_cut_2.25
    - B3_mean_diff_cut_2.4
    - B3_mean_diff_cut_2.55
    - B3_mean_diff_cut_2.7
    - B3_mean_diff_cut_2.85
    - B3_mean_diff_cut_3
    - B3_mean_diff_cut_3.15
    - B3_mean_diff_cut_3.3
    - B3_mean_diff_cut_3.45
    - B3_mean_diff_cut_3.6
    - B3_mean_diff_cut_3.75
    - B3_mean_diff_cut_3.9
    - B3_mean_diff_cut_4.05
    - B3_mean_diff_cut_4.2
    - B3_mean_diff_cut_4.35
    - B3_mean_diff_cut_4.5
    - B3_mean_diff_cut_4.65
    - B3_mean_diff_cut_4.8
    - B3_mean_diff_cut_4.95
    - B3_mean_diff_cut_5.1
    - B3_mean_diff_cut_5.25
    - B3_mean_diff_cut_5.4
    - B3_mean_diff_cut_5.55
    - B3_mean_diff_cut_5.7
    - B3_mean_diff_cut_5.85
    - B3_mean_diff_cut_6
    - B3_mean_diff_cut_6.15
    - B3_mean_diff_cut_6.3
    - B3_mean_diff_cut_6.45
    - B3_mean_diff_cut_6.6
    - B3_mean_diff_cut_6.75
    - B3_mean_diff_cut_6.9
    - B3_mean_diff_cut_7.05
    - B3_mean_diff_cut_7.2
    - B3_mean_diff_cut_7.35
    - B3_mean_diff_cut_7.5
    - B4_std_diff_cut_0.15
    - B4_std_diff_cut_0.3
    - B4_std_diff_cut_0.45
    - B4_std_diff_cut_0.6
    - B4_std_diff_cut_0.75
    - B4_std_diff_cut_0.9
    - B4_std_diff_cut_1.05
    - B4_std_diff_cut_1.2
    - B4_std_diff_cut_1.35
    - B4_std_diff_cut_1.5
    - B4_std_diff_cut_1.65
    - B4_std_diff_cut_1.8
    - B4_std_diff_cut_1.95
    - B4_std_diff_cut_2.1
    - B4_std_diff_cut_2.25
    - B4_std_diff_cut_2.4
    - B4_std_diff_cut_2.55
    - B4_std_diff_cut_2.7
    - B4_std_diff_cut_2.85
    - B4_std_diff_cut_3
    - B4_std_diff_cut_3.15
    - B4_std_diff_cut_3.3
    - B4_std_diff_cut_3.45
    - B4_std_diff_cut_3.6
    - B4_std_diff_cut_3.75
    - B4_std_diff_cut_3.9
    - B4_std_diff_cut_4.05
    - B4_std_diff_cut_4.2
    - B4_std_diff_cut_4.35
    - B4_std_diff_cut_4.5
    - B4_std_diff_cut_4.65
    - B4_std_diff_cut_4.8
    - B4_std_diff_cut_4.95
    - B4_std_diff_cut_5.1
    - B4_std_diff_cut_5.25
    - B4_std_diff_cut_5.4
    - B4_std_diff_cut_5.55
    - B4_std_diff_cut_5.7
    - B4_std_diff_cut_5.85
    - B4_std_diff_cut_6
    - B4_std_diff_cut_6.15
    - B4_std_diff_cut_6.3
    - B4_std_diff_cut_6.45
    - B4_std_diff_cut_6.6
    - B4_std_diff_cut_6.75
    - B4_std_diff_cut_6.9
    - B4_std_diff_cut_7.05
    - B4_std_diff_cut_7.2
    - B4_std_diff_cut_7.35
    - B4_std_diff_cut_7.5
    - B5_mean_length
    - B6_std_length
    - B7_gaps_per_beam_thr_0.15
    - B7_gaps_per_beam_thr_0.3
    - B7_gaps_per_beam_thr_0.45
    - B7_gaps_per_beam_thr_0.6
    - B7_gaps_per_beam_thr_0.75
    - B7_gaps_per_beam_thr_0.9
    - B7_gaps_per_beam_thr_1.05
    - B7_gaps_per_beam_thr_1.2
    - B7_gaps_per_beam_thr_1.35
    - B7_gaps_per_beam_thr_1.5
    - B7_gaps_per_beam_thr_1.65
    - B7_gaps_per_beam_thr_1.8
    - B7_gaps_per_beam_thr_1.95
    - B7_gaps_per_beam_thr_2.1
    - B7_gaps_per_beam_thr_2.25
    - B7_gaps_per_beam_thr_2.4
    - B7_gaps_per_beam_thr_2.55
    - B7_gaps_per_beam_thr_2.7
    - B7_gaps_per_beam_thr_2.85
    - B7_gaps_per_beam_thr_3
    - B7_gaps_per_beam_thr_3.15
    - B7_gaps_per_beam_thr_3.3
    - B7_gaps_per_beam_thr_3.45
    - B7_gaps_per_beam_thr_3.6
    - B7_gaps_per_beam_thr_3.75
    - B7_gaps_per_beam_thr_3.9
    - B7_gaps_per_beam_thr_4.05
    - B7_gaps_per_beam_thr_4.2
    - B7_gaps_per_beam_thr_4.35
    - B7_gaps_per_beam_thr_4.5
    - B7_gaps_per_beam_thr_4.65
    - B7_gaps_per_beam_thr_4.8
    - B7_gaps_per_beam_thr_4.95
    - B7_gaps_per_beam_thr_5.1
    - B7_gaps_per_beam_thr_5.25
    - B7_gaps_per_beam_thr_5.4
    - B7_gaps_per_beam_thr_5.55
    - B7_gaps_per_beam_thr_5.7
    - B7_gaps_per_beam_thr_5.85
    - B7_gaps_per_beam_thr_6
    - B7_gaps_per_beam_thr_6.15
    - B7_gaps_per_beam_thr_6.3
    - B7_gaps_per_beam_thr_6.45
    - B7_gaps_per_beam_thr_6.6
    - B7_gaps_per_beam_thr_6.75
    - B7_gaps_per_beam_thr_6.9
    - B7_gaps_per_beam_thr_7.05
    - B7_gaps_per_beam_thr_7.2
    - B7_gaps_per_beam_thr_7.35
    - B7_gaps_per_beam_thr_7.5
    - B8_fraction_beams_on_lines
    - B9_minima_distance
    - B10_minima_angle
    - B11_mean_ratio
    - B12_std_ratio
    - B13_mean_norm_length
    - B14_std_norm_length
    - B15_rel_gaps_per_beam_thr_0.5
    - B16_kurtosis
    - X1_max_range_fraction
    - P1_area
    - P2_perimeter
    - P2b_area_over_perimeter
    - P3_mean_centroid_dist
    - P4_std_centroid_dist
    - P5_fourier_n-1
    - P5_fourier_n+2
    - P5_fourier_n-2
    - P5_fourier_n+3
    - P5_fourier_n-3
    - P5_fourier_n+4
    - P5_fourier_n-4
    - P5_fourier_n+5
    - P5_fourier_n-5
    - P5_fourier_n+6
    - P5_fourier_n-6
    - P5_fourier_n+7
    - P5_fourier_n-7
    - P5_fourier_n+8
    - P5_fourier_n-8
    - P5_fourier_n+9
    - P5_fourier_n-9
    - P5_fourier_n+10
    - P5_fourier_n-10
    - P5_fourier_n+11
    - P5_fourier_n-11
    - P5_fourier_n+12
    - P5_fourier_n-12
    - P6_ellipse_major_semi_axis
    - P6b_ellipse_axis_ratio
    - P7_ellipse_minor_semi_axis
    - P8_hu1
    - P8_hu2
    - P8_hu3
    - P8_hu4
    - P8_hu5
    - P8_hu6
    - P8_hu7
    - P9_norm_compactness
    - P10_norm_eccentricity
    - P11_form_factor_area_over_circumcircle
    - P12_circularity
    - P13_norm_circularity
    - P14_mean_norm_centroid_dist
    - P15_std_norm_centroid_dist
    - S_hough_ok
    - S_eccentricity
    - S_eccentricity_conic
    - S_compactness
    - S_max_side_length
    - S_span_ratio
  config:
    cut_min: 0.15
    cut_step: 0.15
    cut_count: 50
    gap_min: 0.15
    gap_step: 0.15
    gap_count: 50
    rel_gap_min: 0.5
    rel_gap_step: 0.1
    rel_gap_count: 1
    normalise_counts: 1
    include_max_range_fraction: 1
    minima_smoothing: 0.08726646259971647
    minima_min_separation: 0.17453292519943295
    fourier_count: 23
    fourier_samples: 128
    hough_rho_step: 0.05
    hough_theta_step: 0.017453292519943295
    hough_min_votes: 10
    hough_inlier_distance: 0.05
    hough_min_points: 10
    hough_split_gap: 0.5
    hough_max_beam_gap: 0.05
    hough_vote_spread: 0.08726646259971647
    hough_normal_half_window: 0.03490658503988659
    hough_parallel_angle: 0.17453292519943295
    hough_corner_max_extension: 1
    hough_max_lines: 32
scanner:
  fov: 6.2831853071795862
  beams: 16
  angle_min: -3.1415926535897931
  max_range: 5
  range_noise_sigma: 0
  no_return: inf
  unknown_is_occupied: true
  robot_radius: 0.050000000000000003
training:
  note: ""
  maps: fuzz/seed_maps/map.yaml
  scans: ""
  class_map: ""
  seed: 1
  examples: 40
  training_examples: 31
  validation_examples: 9
  order_selection: heuristic
  weak_classifiers: interval
  histogram_bins: 0
  max_rounds: 3
  clutter_density: 0
  clutter_size: 0.1,0.6
  clutter_classes: room
  clutter_realisations: 1
  dropout: 0
  exclude_features: ""
  validation_accuracy: 0.444444
decision_list:
  order: [corridor, office]
  stages:
    - positive: corridor
      negatives: [office]
      calibration: {a: 1, b: 0}
      rounds: 1
      training_error: 0.1935483870967742
      validation_error: 0.5555555555555556
      stumps:
        - {feature: 183, name: P5_fourier_n-8, kind: interval, polarity: -1, theta_lo: 0.003821603488177061, theta_hi: 0.008697088342159986, alpha: 0.7196083812871166}
hmm:
  classes: [corridor, office]
  move_threshold_m: 0.05
  move_threshold_rad: 0.05
  move_step_m: 0.35
  observation:
    - [0.5051400927232412, 0.4948599072767587]
    - [0.5022803886575451, 0.4977196113424549]
  transition_move:
    - [0.28888888888888886, 0.7111111111111111]
    - [0.6166666666666667, 0.38333333333333336]
  transition_stay:
    - [0.99, 0.01]
    - [0.01, 0.99]
  notes:
    observation: confusion of the decision list on 10000 fresh scans simulated on the training maps (seed 11400714819323198486), rows truth, + pseudocount per cell, row-normalised
    observation_counts: 2505 2454; 2532 2509
    transition_move: steps of 0.2,0.5 m along 100 shortest paths per map between uniform free labelled cells with clearance >= robot radius, + pseudocount per cell, row-normalised
    transition_move_counts: 12 31; 36 22
    transition_stay: identity with leak 0.01 spread evenly
    pseudocount: 1
