# the exact env config of this run: gym.make('SoftArmHRC-v0', config='env.yaml')
sim:
  physics_dt_s: 0.0025
  control_dt_s: 0.01
  contact_physics_dt_s: 0.0005
  contact_margin_m: 0.1
  gravity_m_per_s2: 9.81
  solver_iterations: 50
  blowup_joint_speed_rad_per_s: 50.0
  lateral_friction: 0.5
arm:
  base_height_m: 0.3
  base_radius_m: 0.05
  joints:
  - name: base_yaw
    axis: yaw
    lower_limit_rad: -1.309
    upper_limit_rad: 1.309
    neutral_angle_rad: 0.0
    link_length_m: 0.0
    link_radius_m: 0.07
    link_mass_kg: 0.8
    max_pressure_pa: 600000.0
    muscle_a_m2: 0.00117
    muscle_b_m2: 0.00333
    rest_contraction: 0.15
    lever_m: 0.03
    muscle_length_m: 0.3
    pressure_time_constant_s: 0.03
    viscous_damping_nms_per_rad: 0.3
  - name: shoulder_pitch
    axis: pitch
    lower_limit_rad: -0.349
    upper_limit_rad: 1.396
    neutral_angle_rad: 0.524
    link_length_m: 0.35
    link_radius_m: 0.035
    link_mass_kg: 1.0
    max_pressure_pa: 600000.0
    muscle_a_m2: 0.00172
    muscle_b_m2: 0.00556
    rest_contraction: 0.15
    lever_m: 0.03
    muscle_length_m: 0.3
    pressure_time_constant_s: 0.03
    viscous_damping_nms_per_rad: 0.3
  - name: elbow_pitch
    axis: pitch
    lower_limit_rad: -1.571
    upper_limit_rad: 1.571
    neutral_angle_rad: 0.0
    link_length_m: 0.3
    link_radius_m: 0.03
    link_mass_kg: 0.6
    max_pressure_pa: 600000.0
    muscle_a_m2: 0.00129
    muscle_b_m2: 0.00417
    rest_contraction: 0.15
    lever_m: 0.02
    muscle_length_m: 0.25
    pressure_time_constant_s: 0.03
    viscous_damping_nms_per_rad: 0.1
  min_stiffness_fraction: 0.1
  contact_stiffness_n_per_m: 0.0
  contact_damping_ns_per_m: 0.0
  urdf_effort_limit_nm: 1000.0
  urdf_velocity_limit_rad_per_s: 100.0
arimoto:
  kp_nm_per_rad:
  - 6.0
  - 10.0
  - 4.0
  kd_nms_per_rad:
  - 1.5
  - 2.0
  - 0.5
  max_error_rad: 0.3
  gravity_compensation: true
  scale_kp_with_stiffness: true
task:
  time_limit_s: 5.0
  success_tolerance_rad: 0.05
  success_max_speed_rad_per_s: 0.1
  limit_margin_rad: 0.1
  min_start_target_distance_rad: 0.4
  min_clearance_above_floor_m: 0.05
  holdable_torque_fraction: 0.8
  terminate_on_success: true
  success_needs_free_arm: true
  start_rad: []
  target_rad: []
reward:
  progress_weight_per_rad: 5.0
  success_bonus: 30.0
  impulse_weight_per_ns: 10.0
  time_penalty_per_s: 1.0
render:
  width_px: 320
  height_px: 240
  camera_target_m:
  - 0.2
  - 0.0
  - 0.35
  camera_distance_m: 1.6
  camera_yaw_deg: 45.0
  camera_pitch_deg: -25.0
  vertical_fov_deg: 50.0
  near_m: 0.05
  far_m: 10.0
perception:
  enabled: true
  source: cameras
  cameras:
  - position_m:
    - 1.5
    - -1.2
    - 1.3
    look_at_m:
    - 0.25
    - 0.0
    - 0.35
    up:
    - 0.0
    - 0.0
    - 1.0
    vertical_fov_deg: 50.0
    width_px: 64
    height_px: 48
    near_m: 0.1
    far_m: 5.0
    max_range_m: 4.0
    frame_rate_hz: 30.0
    noise_std_base_m: 0.003
    noise_std_per_m2: 0.002
    dropout_probability: 0.005
    latency_frames: 1
  - position_m:
    - 1.2
    - 1.5
    - 1.3
    look_at_m:
    - 0.25
    - 0.0
    - 0.35
    up:
    - 0.0
    - 0.0
    - 1.0
    vertical_fov_deg: 50.0
    width_px: 64
    height_px: 48
    near_m: 0.1
    far_m: 5.0
    max_range_m: 4.0
    frame_rate_hz: 30.0
    noise_std_base_m: 0.003
    noise_std_per_m2: 0.002
    dropout_probability: 0.005
    latency_frames: 1
  grid_resolution_rad:
  - 0.0873
  - 0.0873
  - 0.0873
  margin_m: 0.05
  neighbourhood_radius_rad: 0.4
  dropout_fill: neighbours
  renderer: analytic
  cache_dir: ''
  max_table_gb: 4.0
  memory: true
  person_speed_m_per_s: 2.0
  memory_voxel_m: 0.05
  body_model: true
  body_thickness_m: 0.35
people:
  scenario: random
  scenarios_file: ''
  random:
    kind_weights:
    - 0.3
    - 0.25
    - 0.25
    - 0.1
    - 0.1
    speed_m_per_s:
    - 0.1
    - 2.0
    start_delay_s:
    - 0.0
    - 1.5
    hold_s:
    - 0.3
    - 2.0
    aim_at_arm_probability: 0.7
    aim_offset_m: 0.1
    reach_box_low_m:
    - 0.05
    - -0.55
    - 0.15
    reach_box_high_m:
    - 0.65
    - 0.55
    - 0.8
    approach_distance_m:
    - 0.5
    - 0.9
    stand_distance_m:
    - 0.75
    - 1.0
    pass_distance_m:
    - 0.35
    - 0.9
    shoulder_height_m:
    - 1.25
    - 1.45
    start_clearance_m: 0.05
    max_draws: 100
  body_parts:
  - name: hand
    shape: capsule
    radius_m: 0.04
    length_m: 0.1
    half_extents_m:
    - 0.1
    - 0.1
    - 0.1
    region: hand_fingers
    contact_stiffness_n_per_m: 75000.0
    contact_damping_ns_per_m: 100.0
    quasi_static_force_limit_n: 140.0
    transient_force_limit_n: 280.0
    effective_mass_kg: 0.6
  - name: forearm
    shape: capsule
    radius_m: 0.04
    length_m: 0.26
    half_extents_m:
    - 0.1
    - 0.1
    - 0.1
    region: lower_arm_wrist
    contact_stiffness_n_per_m: 40000.0
    contact_damping_ns_per_m: 100.0
    quasi_static_force_limit_n: 160.0
    transient_force_limit_n: 320.0
    effective_mass_kg: 2.0
  - name: upper_arm
    shape: capsule
    radius_m: 0.05
    length_m: 0.28
    half_extents_m:
    - 0.1
    - 0.1
    - 0.1
    region: upper_arm_elbow
    contact_stiffness_n_per_m: 30000.0
    contact_damping_ns_per_m: 100.0
    quasi_static_force_limit_n: 150.0
    transient_force_limit_n: 300.0
    effective_mass_kg: 3.0
  - name: head
    shape: sphere
    radius_m: 0.1
    length_m: 0.0
    half_extents_m:
    - 0.1
    - 0.1
    - 0.1
    region: skull_forehead
    contact_stiffness_n_per_m: 150000.0
    contact_damping_ns_per_m: 200.0
    quasi_static_force_limit_n: 130.0
    transient_force_limit_n: 130.0
    effective_mass_kg: 4.4
  - name: torso
    shape: box
    radius_m: 0.04
    length_m: 0.1
    half_extents_m:
    - 0.12
    - 0.2
    - 0.3
    region: chest
    contact_stiffness_n_per_m: 25000.0
    contact_damping_ns_per_m: 150.0
    quasi_static_force_limit_n: 140.0
    transient_force_limit_n: 280.0
    effective_mass_kg: 40.0
  layout:
    torso_below_shoulder_m: 0.3
    torso_sideways_m: 0.2
    torso_behind_shoulder_m: 0.05
    head_above_torso_m: 0.45
  withdrawal:
    enabled: true
    trigger_force_n: 20.0
    reaction_delay_s: 0.15
    retreat_s: 0.5
    pause_s: 1.0
  drive:
    mode: kinematic
    push_force_n: 100.0
    tracking_acceleration_m_per_s2: 10.0
    constraint_erp: 0.8
controller:
  action_mode: residual
  action_interface: command
  joint_delta_max_rad: 0.05
  joint_offset_max_rad: 0.5
  decision_steps: 1
  residual_scale: 0.3
  residual_fade_rad: 0.0
  residual_torque: additive
  cforce_in_torque: true
  contact_latch_s: 0.0
  residual_reflex_gain: 0.0
  reflex_hold_s: 0.3
  external_torque: contacts
  observer_gain_per_s: 50.0
  observer_threshold_nm: 0.3
  reflex_after_latch: false
  cforce:
    variant: md
    influence_radius_rad: 0.35
    static_gain_nm_rad: 4.0
    velocity_gain_nms_per_rad: 2.0
    derivative_gain_s: 0.05
    min_distance_rad: 0.03
    cluster_link_rad: 0.1
  stiffness:
    policy: cf_vst
    max_fraction: 1.0
    min_fraction: 0.68
    k1_rad_per_s: 0.5
    k2_nm: 0.5
    nu_rad_per_s_per_nm: 1.0
    risk: unsigned_cforce
impact:
  cost: limit_exceeded
  force_limit: transient
  impulse_window_s: 3.0
observation:
  include_depth_image: false
  cforce_limit_nm: 100.0
  joint_angle_slack_rad: 0.2
  progress_memory: false
  seen_person_distance: false
  seen_person_distance_max_m: 0.0
  target_error: false
  tracked_target_error: false
  tracked_target_error_max_rad: 0.0
  felt_torque: false
  felt_torque_max_nm: 10.0
  info_level: minimal
