# semantic_places place model: a decision list of binary AdaBoost classifiers (Rottmann et al. 2005).
# Stage k: F(x) = sum alpha h(x) over its stumps; positive when F > 0, else the next stage; the last class
# in order is the default. threshold: h = +1 if polarity*f < polarity*theta else -1 (Eq. 1);
# interval: h = polarity if theta_lo < f < theta_hi else -polarity (Eq. 2).
# P_k = 1/(1+exp(-2(a F + b))); P(c_k|x) = P_k prod_{j<k} (1 - P_j), the last class gets the rest.
format: semantic_places/place_model
format_version: 1
created_by: semantic_places vision_experiment
classes: [corridor, doorway, office, kitchen, lab, meeting]
features:
  set_id: mozos_bp+siemiatkowska/v1/00b6f645
  version: 1
  count: 223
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
    - vision_count_monitor
    - vision_count_coffee_machine
    - vision_count_sink
    - vision_count_microwave
    - vision_count_whiteboard
    - vision_count_projector
    - vision_count_oscilloscope
    - vision_count_person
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
  beams: 360
  angle_min: -3.1415926535897931
  max_range: 20
  range_noise_sigma: 0
  no_return: inf
  unknown_is_occupied: true
  robot_radius: 0.29999999999999999
training:
  worlds: /tmp/vision/worlds/w11,/tmp/vision/worlds/w12
  runs: ""
  vision: counts
  vision_mode: images
  vision_images: 8
  vision_window: ""
  seed: 1
decision_list:
  order: [lab, kitchen, corridor, doorway, meeting, office]
  stages:
    - positive: lab
      negatives: [kitchen, corridor, doorway, meeting, office]
      calibration: {a: 0.9370076484843478, b: -0.7536081887041675}
      rounds: 29
      training_error: 0.038640906062624915
      validation_error: 0.04008016032064128
      stumps:
        - {feature: 215, name: vision_count_monitor, kind: threshold, polarity: -1, theta: 1.5, alpha: 1.0879871001948977}
        - {feature: 215, name: vision_count_monitor, kind: threshold, polarity: -1, theta: 3.5, alpha: 0.6394717503171967}
        - {feature: 157, name: B11_mean_ratio, kind: threshold, polarity: -1, theta: 0.9743126928806305, alpha: 0.48949440959316626}
        - {feature: 221, name: vision_count_oscilloscope, kind: threshold, polarity: -1, theta: 0.5, alpha: 0.45960823718090116}
        - {feature: 222, name: vision_count_person, kind: threshold, polarity: 1, theta: 0.5, alpha: 0.3680819691968348}
        - {feature: 194, name: P7_ellipse_minor_semi_axis, kind: threshold, polarity: 1, theta: 1.3629597425460815, alpha: 0.3129267176840469}
        - {feature: 164, name: P1_area, kind: threshold, polarity: 1, theta: 24.968358993530273, alpha: 0.3672617942874888}
        - {feature: 215, name: vision_count_monitor, kind: interval, polarity: 1, theta_lo: 0.5, theta_hi: 1.5, alpha: 0.3015956845857665}
        - {feature: 174, name: P5_fourier_n+4, kind: threshold, polarity: -1, theta: 0.05014754645526409, alpha: 0.30773383852350267}
        - {feature: 215, name: vision_count_monitor, kind: threshold, polarity: -1, theta: 2.5, alpha: 0.28950287286898196}
        - {feature: 55, name: B4_std_diff_cut_0.6, kind: threshold, polarity: 1, theta: 0.0030137047870084643, alpha: 0.30016269279639624}
        - {feature: 221, name: vision_count_oscilloscope, kind: interval, polarity: 1, theta_lo: 1.5, theta_hi: 3.5, alpha: 0.22447755163756805}
        - {feature: 156, name: B10_minima_angle, kind: threshold, polarity: 1, theta: 2.609267234802246, alpha: 0.2599957559357919}
        - {feature: 210, name: S_eccentricity, kind: threshold, polarity: -1, theta: 0.8684490323066711, alpha: 0.23909300224007266}
        - {feature: 34, name: B3_mean_diff_cut_4.95, kind: threshold, polarity: 1, theta: 0.06442831084132195, alpha: 0.22093182193349675}
        - {feature: 70, name: B4_std_diff_cut_2.85, kind: threshold, polarity: -1, theta: 0.13813070207834244, alpha: 0.20965681307767342}
        - {feature: 213, name: S_max_side_length, kind: threshold, polarity: 1, theta: 2.7035893201828003, alpha: 0.18950651572460867}
        - {feature: 170, name: P5_fourier_n+2, kind: threshold, polarity: -1, theta: 0.121132992208004, alpha: 0.19554348517529993}
        - {feature: 215, name: vision_count_monitor, kind: threshold, polarity: -1, theta: 2.5, alpha: 0.15200402903924679}
        - {feature: 188, name: P5_fourier_n+11, kind: threshold, polarity: 1, theta: 0.012706596869975328, alpha: 0.16404509617863414}
        - {feature: 183, name: P5_fourier_n-8, kind: threshold, polarity: -1, theta: 0.02697114646434784, alpha: 0.17766869370072721}
        - {feature: 80, name: B4_std_diff_cut_4.35, kind: threshold, polarity: 1, theta: 0.23045756667852402, alpha: 0.1656360325656969}
        - {feature: 169, name: P5_fourier_n-1, kind: threshold, polarity: -1, theta: 0.817838191986084, alpha: 0.1676045031423134}
        - {feature: 166, name: P2b_area_over_perimeter, kind: threshold, polarity: 1, theta: 0.6932574510574341, alpha: 0.20406519895743302}
        - {feature: 203, name: P10_norm_eccentricity, kind: threshold, polarity: 1, theta: 0.2865798771381378, alpha: 0.1884156675509853}
        - {feature: 197, name: P8_hu3, kind: threshold, polarity: -1, theta: 0.002973036258481443, alpha: 0.19600274407721352}
        - {feature: 168, name: P4_std_centroid_dist, kind: threshold, polarity: 1, theta: 0.9434704184532166, alpha: 0.1941985984732925}
        - {feature: 215, name: vision_count_monitor, kind: threshold, polarity: -1, theta: 4.5, alpha: 0.17064812434981788}
        - {feature: 105, name: B7_gaps_per_beam_thr_0.3, kind: threshold, polarity: -1, theta: 0.02916666679084301, alpha: 0.18675632412549742}
    - positive: kitchen
      negatives: [corridor, doorway, meeting, office]
      calibration: {a: 0.8420110928891684, b: -0.34562786014546815}
      rounds: 27
      training_error: 0.019984012789768184
      validation_error: 0.028846153846153848
      stumps:
        - {feature: 216, name: vision_count_coffee_machine, kind: threshold, polarity: -1, theta: 0.5, alpha: 1.0303681346791}
        - {feature: 164, name: P1_area, kind: threshold, polarity: 1, theta: 21.177148818969727, alpha: 0.7985723736017644}
        - {feature: 217, name: vision_count_sink, kind: threshold, polarity: -1, theta: 0.5, alpha: 0.7090777044963028}
        - {feature: 102, name: B5_mean_length, kind: threshold, polarity: 1, theta: 1.8601082563400269, alpha: 0.4548190105233175}
        - {feature: 7, name: B3_mean_diff_cut_0.9, kind: threshold, polarity: 1, theta: 0.0032789562828838825, alpha: 0.3987353943767237}
        - {feature: 218, name: vision_count_microwave, kind: threshold, polarity: -1, theta: 0.5, alpha: 0.34964048305279133}
        - {feature: 194, name: P7_ellipse_minor_semi_axis, kind: threshold, polarity: 1, theta: 1.802220642566681, alpha: 0.42612194246781665}
        - {feature: 41, name: B3_mean_diff_cut_6, kind: threshold, polarity: 1, theta: 0.03510403074324131, alpha: 0.39369765810813206}
        - {feature: 184, name: P5_fourier_n+9, kind: threshold, polarity: -1, theta: 0.0257102707400918, alpha: 0.30978736467624274}
        - {feature: 172, name: P5_fourier_n+3, kind: threshold, polarity: 1, theta: 0.12316078320145607, alpha: 0.3427513610538708}
        - {feature: 215, name: vision_count_monitor, kind: interval, polarity: -1, theta_lo: 0.5, theta_hi: 3.5, alpha: 0.26312164281653755}
        - {feature: 205, name: P12_circularity, kind: threshold, polarity: 1, theta: 25.67100238800049, alpha: 0.2888455243905004}
        - {feature: 219, name: vision_count_whiteboard, kind: threshold, polarity: 1, theta: 0.5, alpha: 0.2715128942026855}
        - {feature: 218, name: vision_count_microwave, kind: threshold, polarity: -1, theta: 0.5, alpha: 0.2532124198949}
        - {feature: 121, name: B7_gaps_per_beam_thr_2.7, kind: threshold, polarity: 1, theta: 0.004166666767559946, alpha: 0.2904022520897247}
        - {feature: 170, name: P5_fourier_n+2, kind: threshold, polarity: -1, theta: 0.20447400212287903, alpha: 0.25807386566009455}
        - {feature: 199, name: P8_hu5, kind: threshold, polarity: -1, theta: 5.914476464141671e-09, alpha: 0.2286582718554679}
        - {feature: 186, name: P5_fourier_n+10, kind: threshold, polarity: 1, theta: 0.009975722525268793, alpha: 0.2620779584955537}
        - {feature: 164, name: P1_area, kind: threshold, polarity: -1, theta: 10.059688091278076, alpha: 0.19615874394362776}
        - {feature: 194, name: P7_ellipse_minor_semi_axis, kind: threshold, polarity: 1, theta: 1.0907858610153198, alpha: 0.2515267500281267}
        - {feature: 207, name: P14_mean_norm_centroid_dist, kind: threshold, polarity: -1, theta: 0.41883961856365204, alpha: 0.23184149713977362}
        - {feature: 216, name: vision_count_coffee_machine, kind: threshold, polarity: -1, theta: 0.5, alpha: 0.25166357448555654}
        - {feature: 156, name: B10_minima_angle, kind: threshold, polarity: -1, theta: 1.4224433302879333, alpha: 0.22266340194010895}
        - {feature: 174, name: P5_fourier_n+4, kind: threshold, polarity: 1, theta: 0.0573258139193058, alpha: 0.19861012634473782}
        - {feature: 166, name: P2b_area_over_perimeter, kind: threshold, polarity: 1, theta: 0.46100762486457825, alpha: 0.20039059436170936}
        - {feature: 34, name: B3_mean_diff_cut_4.95, kind: threshold, polarity: 1, theta: 0.05313100852072239, alpha: 0.2777361365803659}
        - {feature: 218, name: vision_count_microwave, kind: threshold, polarity: -1, theta: 0.5, alpha: 0.25190434809318746}
    - positive: corridor
      negatives: [doorway, meeting, office]
      calibration: {a: 0.6985579183964644, b: -0.4116056570223109}
      rounds: 23
      training_error: 0.039460539460539464
      validation_error: 0.04804804804804805
      stumps:
        - {feature: 103, name: B6_std_length, kind: threshold, polarity: -1, theta: 2.4449102878570557, alpha: 1.2938665048234428}
        - {feature: 202, name: P9_norm_compactness, kind: threshold, polarity: 1, theta: 0.12340982258319855, alpha: 0.6374793831376655}
        - {feature: 8, name: B3_mean_diff_cut_1.05, kind: threshold, polarity: 1, theta: 0.0054056355729699135, alpha: 0.5494196688208243}
        - {feature: 194, name: P7_ellipse_minor_semi_axis, kind: threshold, polarity: 1, theta: 0.9624781906604767, alpha: 0.3988633541876645}
        - {feature: 195, name: P8_hu1, kind: threshold, polarity: -1, theta: 0.5658406913280487, alpha: 0.38260043757886675}
        - {feature: 7, name: B3_mean_diff_cut_0.9, kind: threshold, polarity: 1, theta: 0.003183164866641164, alpha: 0.44056269555489547}
        - {feature: 214, name: S_span_ratio, kind: threshold, polarity: -1, theta: 1.7541365027427673, alpha: 0.267936818950448}
        - {feature: 166, name: P2b_area_over_perimeter, kind: threshold, polarity: 1, theta: 0.42532505095005035, alpha: 0.2977962207290926}
        - {feature: 192, name: P6_ellipse_major_semi_axis, kind: threshold, polarity: -1, theta: 5.654115915298462, alpha: 0.3302691306734261}
        - {feature: 8, name: B3_mean_diff_cut_1.05, kind: threshold, polarity: 1, theta: 0.0041847017128020525, alpha: 0.2812465335032411}
        - {feature: 158, name: B12_std_ratio, kind: threshold, polarity: -1, theta: 0.07778885588049889, alpha: 0.24039863890399732}
        - {feature: 195, name: P8_hu1, kind: threshold, polarity: -1, theta: 1.4882941246032715, alpha: 0.28241249168173416}
        - {feature: 57, name: B4_std_diff_cut_0.9, kind: threshold, polarity: 1, theta: 0.016122257336974144, alpha: 0.24927209939809922}
        - {feature: 178, name: P5_fourier_n+6, kind: threshold, polarity: -1, theta: 0.04652903787791729, alpha: 0.2593043848369644}
        - {feature: 10, name: B3_mean_diff_cut_1.35, kind: threshold, polarity: -1, theta: 0.006464205449447036, alpha: 0.25958658857369815}
        - {feature: 197, name: P8_hu3, kind: threshold, polarity: -1, theta: 0.8855609893798828, alpha: 0.24480511304034047}
        - {feature: 102, name: B5_mean_length, kind: threshold, polarity: 1, theta: 2.5260910987854004, alpha: 0.2997692630339943}
        - {feature: 207, name: P14_mean_norm_centroid_dist, kind: threshold, polarity: 1, theta: 0.30043816566467285, alpha: 0.21746608252682345}
        - {feature: 176, name: P5_fourier_n+5, kind: threshold, polarity: 1, theta: 0.04295390099287033, alpha: 0.21662406268006423}
        - {feature: 210, name: S_eccentricity, kind: threshold, polarity: -1, theta: 0.7349860072135925, alpha: 0.2176897368634747}
        - {feature: 213, name: S_max_side_length, kind: threshold, polarity: 1, theta: 4.472489595413208, alpha: 0.24002737922300374}
        - {feature: 208, name: P15_std_norm_centroid_dist, kind: threshold, polarity: -1, theta: 0.15282461047172546, alpha: 0.19869524931461222}
        - {feature: 198, name: P8_hu4, kind: threshold, polarity: -1, theta: 0.2700352519750595, alpha: 0.2091115991995615}
    - positive: doorway
      negatives: [meeting, office]
      calibration: {a: 0.6356826993451733, b: -0.16619128785440265}
      rounds: 24
      training_error: 0.03397734843437708
      validation_error: 0.050100200400801605
      stumps:
        - {feature: 212, name: S_compactness, kind: threshold, polarity: -1, theta: 27.019092559814453, alpha: 0.9991371358015543}
        - {feature: 168, name: P4_std_centroid_dist, kind: threshold, polarity: -1, theta: 1.0991201400756836, alpha: 0.7029326780133971}
        - {feature: 7, name: B3_mean_diff_cut_0.9, kind: threshold, polarity: -1, theta: 0.0033388531301170588, alpha: 0.5725172797354855}
        - {feature: 168, name: P4_std_centroid_dist, kind: threshold, polarity: -1, theta: 1.6542970538139343, alpha: 0.6532361061233382}
        - {feature: 5, name: B3_mean_diff_cut_0.6, kind: threshold, polarity: -1, theta: 0.0012882431619800627, alpha: 0.4291976412821479}
        - {feature: 12, name: B3_mean_diff_cut_1.65, kind: threshold, polarity: 1, theta: 0.01565825380384922, alpha: 0.34358228613272607}
        - {feature: 156, name: B10_minima_angle, kind: threshold, polarity: -1, theta: 2.2078415155410767, alpha: 0.44015270585342026}
        - {feature: 155, name: B9_minima_distance, kind: threshold, polarity: 1, theta: 0.46448802947998047, alpha: 0.28274567898870545}
        - {feature: 7, name: B3_mean_diff_cut_0.9, kind: threshold, polarity: 1, theta: 0.004838218213990331, alpha: 0.28212525685198264}
        - {feature: 194, name: P7_ellipse_minor_semi_axis, kind: threshold, polarity: -1, theta: 2.0035438537597656, alpha: 0.24459104225056166}
        - {feature: 7, name: B3_mean_diff_cut_0.9, kind: threshold, polarity: -1, theta: 0.0032150481129065156, alpha: 0.35978776162338766}
        - {feature: 151, name: B7_gaps_per_beam_thr_7.2, kind: threshold, polarity: -1, theta: 0.0013888889225199819, alpha: 0.3035058144815911}
        - {feature: 219, name: vision_count_whiteboard, kind: threshold, polarity: 1, theta: 0.5, alpha: 0.24983404834224954}
        - {feature: 160, name: B14_std_norm_length, kind: threshold, polarity: -1, theta: 0.24911509454250336, alpha: 0.29599502094553415}
        - {feature: 156, name: B10_minima_angle, kind: threshold, polarity: -1, theta: 2.0507619380950928, alpha: 0.23723503689891662}
        - {feature: 18, name: B3_mean_diff_cut_2.55, kind: threshold, polarity: 1, theta: 0.042429327964782715, alpha: 0.2750983802917982}
        - {feature: 4, name: B3_mean_diff_cut_0.45, kind: threshold, polarity: -1, theta: 0.0007299649878405035, alpha: 0.3251085565976328}
        - {feature: 183, name: P5_fourier_n-8, kind: threshold, polarity: 1, theta: 0.014384123031049967, alpha: 0.22764012539770628}
        - {feature: 207, name: P14_mean_norm_centroid_dist, kind: threshold, polarity: 1, theta: 0.48579587042331696, alpha: 0.2804790004481522}
        - {feature: 214, name: S_span_ratio, kind: threshold, polarity: 1, theta: 1.5753514766693115, alpha: 0.2316147497986014}
        - {feature: 8, name: B3_mean_diff_cut_1.05, kind: threshold, polarity: -1, theta: 0.0043465676717460155, alpha: 0.22580403331483587}
        - {feature: 174, name: P5_fourier_n+4, kind: threshold, polarity: 1, theta: 0.03512808121740818, alpha: 0.28708794127097814}
        - {feature: 173, name: P5_fourier_n-3, kind: threshold, polarity: -1, theta: 0.14577799290418625, alpha: 0.23728186656667463}
        - {feature: 54, name: B4_std_diff_cut_0.45, kind: threshold, polarity: 1, theta: 0.0031086349627003074, alpha: 0.246678595973868}
    - positive: meeting
      negatives: [office]
      calibration: {a: 0.8538837360805526, b: 0.057710366090151545}
      rounds: 24
      training_error: 0.043
      validation_error: 0.045180722891566265
      stumps:
        - {feature: 215, name: vision_count_monitor, kind: threshold, polarity: 1, theta: 0.5, alpha: 1.0203277583223411}
        - {feature: 219, name: vision_count_whiteboard, kind: threshold, polarity: -1, theta: 0.5, alpha: 0.6623960806810705}
        - {feature: 166, name: P2b_area_over_perimeter, kind: threshold, polarity: 1, theta: 0.6069039404392242, alpha: 0.598210483027089}
        - {feature: 199, name: P8_hu5, kind: threshold, polarity: -1, theta: 1.282714902117732e-05, alpha: 0.3661984034134173}
        - {feature: 165, name: P2_perimeter, kind: threshold, polarity: 1, theta: 37.49293899536133, alpha: 0.30444567672536593}
        - {feature: 176, name: P5_fourier_n+5, kind: threshold, polarity: -1, theta: 0.05802550166845322, alpha: 0.27548409308244964}
        - {feature: 170, name: P5_fourier_n+2, kind: threshold, polarity: 1, theta: 0.09031877294182777, alpha: 0.28691034651598046}
        - {feature: 215, name: vision_count_monitor, kind: threshold, polarity: 1, theta: 0.5, alpha: 0.27199475899681225}
        - {feature: 167, name: P3_mean_centroid_dist, kind: threshold, polarity: 1, theta: 1.8445795774459839, alpha: 0.34240876574054346}
        - {feature: 171, name: P5_fourier_n-2, kind: threshold, polarity: -1, theta: 0.06400800123810768, alpha: 0.32704300451080226}
        - {feature: 200, name: P8_hu6, kind: threshold, polarity: 1, theta: 5.6220217814484386e-08, alpha: 0.24775707632568056}
        - {feature: 215, name: vision_count_monitor, kind: threshold, polarity: 1, theta: 1.5, alpha: 0.28007923184112044}
        - {feature: 219, name: vision_count_whiteboard, kind: threshold, polarity: -1, theta: 0.5, alpha: 0.2887413247949194}
        - {feature: 202, name: P9_norm_compactness, kind: threshold, polarity: 1, theta: 0.6344161331653595, alpha: 0.2773477057847146}
        - {feature: 102, name: B5_mean_length, kind: threshold, polarity: 1, theta: 1.6537155508995056, alpha: 0.2335783438194139}
        - {feature: 107, name: B7_gaps_per_beam_thr_0.6, kind: threshold, polarity: 1, theta: 0.03750000149011612, alpha: 0.2914321888398791}
        - {feature: 90, name: B4_std_diff_cut_5.85, kind: threshold, polarity: -1, theta: 0.26157814264297485, alpha: 0.23973555080779213}
        - {feature: 1, name: B2_std_diff, kind: threshold, polarity: 1, theta: 0.27970293164253235, alpha: 0.2007657173571477}
        - {feature: 171, name: P5_fourier_n-2, kind: threshold, polarity: -1, theta: 0.25986649096012115, alpha: 0.21207717014264293}
        - {feature: 215, name: vision_count_monitor, kind: threshold, polarity: 1, theta: 1.5, alpha: 0.25600147114967564}
        - {feature: 105, name: B7_gaps_per_beam_thr_0.3, kind: threshold, polarity: 1, theta: 0.02361111156642437, alpha: 0.24003882784246022}
        - {feature: 174, name: P5_fourier_n+4, kind: threshold, polarity: -1, theta: 0.033524949103593826, alpha: 0.23664386146202745}
        - {feature: 156, name: B10_minima_angle, kind: threshold, polarity: -1, theta: 2.0333086252212524, alpha: 0.19526575506741128}
        - {feature: 13, name: B3_mean_diff_cut_1.8, kind: threshold, polarity: -1, theta: 0.009214384015649557, alpha: 0.19598480757153675}
vision:
  types: [monitor, coffee_machine, sink, microwave, whiteboard, projector, oscilloscope, person]
