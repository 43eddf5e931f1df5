# lineloc simulate (protocol A, bench/README.md): 2D line observations and a VIO prior simulated on a
# real line map and ground truth. Occlusion is NOT modelled (no surfaces): every map line
# whose clipped projection is long enough can be observed, even behind a wall.
format: lineloc-simulation-1
occluded_lines_modelled: false
inputs:
  groundtruth: "assets/sample/trajectory.tum"
  map: "assets/sample/room_lines.txt"
  camera: "assets/sample/camera.yaml"
  bias: "identity"
  map_from_gt_world: {t: [0, 0, 0], q_xyzw: [0, 0, 0, 1]}  # body in map = map_from_gt_world * ground truth

# Noise models and seed.
simulation:
  camera_rate_hz: 20.0  # keyframe rate, Hz (ground-truth stride)
  keyframe_every: 1  # keep every k-th camera-rate keyframe
  start_s: 0.0  # skip this much of the ground truth, seconds
  duration_s: 0.0  # simulate this long, seconds; 0 = to the end
  near_plane_m: 0.1  # near clipping plane, metres
  min_length_px: 20.0  # clipped projected length to be visible, pixels
  observation_probability: 0.7  # a visible line is observed
  fragment_probability: 0.3  # an observed line splits into pieces
  max_fragments: 3  # pieces of a split line: 2..max_fragments
  fragment_gap_min_px: 3.0  # gap between pieces, pixels, min
  fragment_gap_max_px: 12.0  # gap between pieces, pixels, max
  min_fragment_length_px: 10.0  # shorter pieces are dropped
  noise_across_px: 1.0  # endpoint noise sigma across the line, pixels
  noise_along_px: 3.0  # endpoint noise sigma along the line, pixels
  clutter_ratio: 0.3  # extra segments per true segment
  clutter_parallel_fraction: 0.5  # share of near-parallel copies
  parallel_offset_min_px: 5.0  # parallel copy offset, pixels, min
  parallel_offset_max_px: 15.0  # parallel copy offset, pixels, max
  parallel_angle_max_deg: 2.0  # parallel copy tilt, degrees, max
  random_length_min_px: 20.0  # random clutter length, pixels, min
  random_length_max_px: 150.0  # random clutter length, pixels, max
  gyro_bias_initial_rad_s: 0.0002  # sigma of the initial yaw gyro bias, rad/s
  gyro_bias_walk_rad_s_sqrt_s: 5e-05  # yaw gyro bias random walk, rad/s/sqrt(s)
  scale_error: 0.01  # prior travels (1 + scale_error) times the true distance
  translation_walk_m_sqrt_s: 0.02  # position random walk, m/sqrt(s)
  pnp_pairs: 8  # synthetic 2D-3D point pairs on the first keyframe
  pnp_pixel_noise_px: 1.5  # pixel noise sigma of those pairs
  seed: 1  # random seed: the same seed gives the same sequence
statistics:
  frames: 200
  mean_visible_lines: 24.38
  mean_observed_lines: 17.00
  mean_segments: 29.10
  clutter_fraction: 0.3011
  frames_below_8_segments: 0
  prior_ate_rmse_m: 0.0513  # unaligned
  prior_final_error_m: 0.0875
  prior_final_yaw_error_deg: 0.035
  path_length_m: 12.50
