# Robot description: 16-joint, 4-finger D'Hand-like hand on a 7-joint Sawyer arm.
# Schema (every key, unit and rule): docs/robot_description.md. Loaded and validated once by
# mtrf::robot::load_description() (robot_description/); all units SI, the unit is in each key name.
#
# Sources:
#  - Sawyer arm ranges, velocities and efforts: Rethink Robotics' published Sawyer URDF
#    (sawyer_description) and Intera SDK docs, as gathered in docs/design.md §10. Accelerations, jerks,
#    torque rates, temperatures and gains are our choices (not published): acceleration ~2x the
#    velocity limit per second, jerk 10x the acceleration, torque rate 10x the effort per second.
#  - Arm home: the Intera SDK "neutral" pose (intera_interface Limb.move_to_neutral).
#  - Hand: D'Hand / ROBEL practice (docs/design.md §10): smart servos in the 1-2 N·m class, a few rad/s;
#    the 5° soft margin (0.087 rad) follows ROBEL's safety score (joints within 5° of a limit).
#    The D'Hand model was not released: ranges are plausible human-hand-like values.

name: dhand_sawyer
id: dhand0  # LCM channel prefix: dhand0/STATE, dhand0/ACTION, ...

# docs/design.md §4.
rates:
  control_hz: 1000
  status_hz: 100
  policy_hz: 10
  mocap_hz: 100
  task_phase_steps: 100

# docs/design.md §7: three CAN FD buses (1 Mbit/s arbitration, 5 Mbit/s data), one command and one
# reply frame per group per cycle; the controller refuses a layout above max_load.
buses:
  - name: arm
    interface: can0
    protocol: can_fd
    arbitration_bitrate_bps: 1000000
    data_bitrate_bps: 5000000
    max_load: 0.70
  - name: fingers12
    interface: can1
    protocol: can_fd
    arbitration_bitrate_bps: 1000000
    data_bitrate_bps: 5000000
    max_load: 0.70
  - name: fingers34
    interface: can2
    protocol: can_fd
    arbitration_bitrate_bps: 1000000
    data_bitrate_bps: 5000000
    max_load: 0.70

# Bits of action_t's per-group enable mask, in this order (bit 0 = arm).
action_groups: [arm, finger_ff, finger_mf, finger_rf, finger_th]

# docs/design.md §6. Sawyer's own command timeout is 0.2 s (docs/design.md §10), hence action_hold_ms.
watchdogs:
  action_hold_ms: 200
  action_safe_idle_ms: 2000
  reply_missing_cycles: 5
  overrun_consecutive_max: 20
  overrun_single_max_periods: 5
  mocap_stale_ms: 50  # 5 frames at 100 Hz
  motor_timeout_ms: 25

# End-effector box (m) in the world frame: origin at the arm's base on the table top, x forward,
# z up. The box keeps the palm above the table (z >= 0.08) and within the arm's comfortable reach.
workspace:
  min_m: [0.40, -0.40, 0.08]
  max_m: [0.95, 0.40, 0.70]

# Relative to the repository root (this file lives in <root>/config/robots/). Made by the models
# issue; the loader does not require them to exist.
models:
  robot_mjcf: models/dhand_sawyer/robot.xml
  kinematics_mjcf: models/dhand_sawyer/robot.xml
ee_site: palm_site

# Node ids: arm 1-7; hand <finger><joint>: ff 11-14, mf 21-24 (bus fingers12), rf 31-34,
# th 41-44 (bus fingers34); unique across all buses so a log line names one motor.
# Hand joint j0 is abduction (thumb: opposition), j1-j3 flexion from proximal to distal.
joints:
  # Sawyer right_j0
  - name: arm_j0
    kind: arm
    action_group: arm
    bus: arm
    node_id: 1
    home_rad: 0.0
    holding_brake_Nm: 80.0
    limits:
      position_min_rad: -3.05
      position_max_rad: 3.05
      soft_margin_rad: 0.05
      velocity_rad_s: 1.74
      acceleration_rad_s2: 3.5
      jerk_rad_s3: 35.0
      torque_Nm: 80.0
      torque_rate_Nm_s: 800.0
      temperature_max_C: 70.0
    gains:
      kp_Nm_per_rad: 200.0
      kd_Nm_s_per_rad: 20.0
  # Sawyer right_j1
  - name: arm_j1
    kind: arm
    action_group: arm
    bus: arm
    node_id: 2
    home_rad: -1.18
    holding_brake_Nm: 80.0
    limits:
      position_min_rad: -3.81
      position_max_rad: 2.27
      soft_margin_rad: 0.05
      velocity_rad_s: 1.33
      acceleration_rad_s2: 2.5
      jerk_rad_s3: 25.0
      torque_Nm: 80.0
      torque_rate_Nm_s: 800.0
      temperature_max_C: 70.0
    gains:
      kp_Nm_per_rad: 200.0
      kd_Nm_s_per_rad: 20.0
  # Sawyer right_j2
  - name: arm_j2
    kind: arm
    action_group: arm
    bus: arm
    node_id: 3
    home_rad: 0.0
    holding_brake_Nm: 40.0
    limits:
      position_min_rad: -3.04
      position_max_rad: 3.04
      soft_margin_rad: 0.05
      velocity_rad_s: 1.96
      acceleration_rad_s2: 5.0
      jerk_rad_s3: 50.0
      torque_Nm: 40.0
      torque_rate_Nm_s: 400.0
      temperature_max_C: 70.0
    gains:
      kp_Nm_per_rad: 100.0
      kd_Nm_s_per_rad: 10.0
  # Sawyer right_j3
  - name: arm_j3
    kind: arm
    action_group: arm
    bus: arm
    node_id: 4
    home_rad: 2.18
    holding_brake_Nm: 40.0
    limits:
      position_min_rad: -3.04
      position_max_rad: 3.04
      soft_margin_rad: 0.05
      velocity_rad_s: 1.96
      acceleration_rad_s2: 5.0
      jerk_rad_s3: 50.0
      torque_Nm: 40.0
      torque_rate_Nm_s: 400.0
      temperature_max_C: 70.0
    gains:
      kp_Nm_per_rad: 100.0
      kd_Nm_s_per_rad: 10.0
  # Sawyer right_j4
  - name: arm_j4
    kind: arm
    action_group: arm
    bus: arm
    node_id: 5
    home_rad: 0.0
    holding_brake_Nm: 9.0
    limits:
      position_min_rad: -2.98
      position_max_rad: 2.98
      soft_margin_rad: 0.05
      velocity_rad_s: 3.49
      acceleration_rad_s2: 8.0
      jerk_rad_s3: 80.0
      torque_Nm: 9.0
      torque_rate_Nm_s: 100.0
      temperature_max_C: 70.0
    gains:
      kp_Nm_per_rad: 30.0
      kd_Nm_s_per_rad: 2.0
  # Sawyer right_j5
  - name: arm_j5
    kind: arm
    action_group: arm
    bus: arm
    node_id: 6
    home_rad: 0.57
    holding_brake_Nm: 9.0
    limits:
      position_min_rad: -2.98
      position_max_rad: 2.98
      soft_margin_rad: 0.05
      velocity_rad_s: 3.49
      acceleration_rad_s2: 8.0
      jerk_rad_s3: 80.0
      torque_Nm: 9.0
      torque_rate_Nm_s: 100.0
      temperature_max_C: 70.0
    gains:
      kp_Nm_per_rad: 30.0
      kd_Nm_s_per_rad: 2.0
  # Sawyer right_j6
  - name: arm_j6
    kind: arm
    action_group: arm
    bus: arm
    node_id: 7
    home_rad: 3.3161
    holding_brake_Nm: 9.0
    limits:
      position_min_rad: -4.71
      position_max_rad: 4.71
      soft_margin_rad: 0.05
      velocity_rad_s: 4.55
      acceleration_rad_s2: 8.0
      jerk_rad_s3: 80.0
      torque_Nm: 9.0
      torque_rate_Nm_s: 100.0
      temperature_max_C: 70.0
    gains:
      kp_Nm_per_rad: 20.0
      kd_Nm_s_per_rad: 1.0
  # first finger abduction
  - name: ff_j0
    kind: hand
    action_group: finger_ff
    bus: fingers12
    node_id: 11
    home_rad: 0.0
    limits:
      position_min_rad: -0.44
      position_max_rad: 0.44
      soft_margin_rad: 0.087
      velocity_rad_s: 3.0
      acceleration_rad_s2: 40.0
      jerk_rad_s3: 400.0
      torque_Nm: 1.0
      torque_rate_Nm_s: 30.0
      temperature_max_C: 70.0
    gains:
      kp_Nm_per_rad: 2.0
      kd_Nm_s_per_rad: 0.04
  # first finger proximal flexion
  - name: ff_j1
    kind: hand
    action_group: finger_ff
    bus: fingers12
    node_id: 12
    home_rad: 0.2
    limits:
      position_min_rad: -0.35
      position_max_rad: 1.57
      soft_margin_rad: 0.087
      velocity_rad_s: 4.0
      acceleration_rad_s2: 40.0
      jerk_rad_s3: 400.0
      torque_Nm: 1.5
      torque_rate_Nm_s: 30.0
      temperature_max_C: 70.0
    gains:
      kp_Nm_per_rad: 3.0
      kd_Nm_s_per_rad: 0.05
  # first finger middle flexion
  - name: ff_j2
    kind: hand
    action_group: finger_ff
    bus: fingers12
    node_id: 13
    home_rad: 0.3
    limits:
      position_min_rad: -0.17
      position_max_rad: 1.75
      soft_margin_rad: 0.087
      velocity_rad_s: 4.0
      acceleration_rad_s2: 40.0
      jerk_rad_s3: 400.0
      torque_Nm: 1.5
      torque_rate_Nm_s: 30.0
      temperature_max_C: 70.0
    gains:
      kp_Nm_per_rad: 3.0
      kd_Nm_s_per_rad: 0.05
  # first finger distal flexion
  - name: ff_j3
    kind: hand
    action_group: finger_ff
    bus: fingers12
    node_id: 14
    home_rad: 0.2
    limits:
      position_min_rad: -0.17
      position_max_rad: 1.57
      soft_margin_rad: 0.087
      velocity_rad_s: 4.0
      acceleration_rad_s2: 40.0
      jerk_rad_s3: 400.0
      torque_Nm: 1.5
      torque_rate_Nm_s: 30.0
      temperature_max_C: 70.0
    gains:
      kp_Nm_per_rad: 3.0
      kd_Nm_s_per_rad: 0.05
  # middle finger abduction
  - name: mf_j0
    kind: hand
    action_group: finger_mf
    bus: fingers12
    node_id: 21
    home_rad: 0.0
    limits:
      position_min_rad: -0.44
      position_max_rad: 0.44
      soft_margin_rad: 0.087
      velocity_rad_s: 3.0
      acceleration_rad_s2: 40.0
      jerk_rad_s3: 400.0
      torque_Nm: 1.0
      torque_rate_Nm_s: 30.0
      temperature_max_C: 70.0
    gains:
      kp_Nm_per_rad: 2.0
      kd_Nm_s_per_rad: 0.04
  # middle finger proximal flexion
  - name: mf_j1
    kind: hand
    action_group: finger_mf
    bus: fingers12
    node_id: 22
    home_rad: 0.2
    limits:
      position_min_rad: -0.35
      position_max_rad: 1.57
      soft_margin_rad: 0.087
      velocity_rad_s: 4.0
      acceleration_rad_s2: 40.0
      jerk_rad_s3: 400.0
      torque_Nm: 1.5
      torque_rate_Nm_s: 30.0
      temperature_max_C: 70.0
    gains:
      kp_Nm_per_rad: 3.0
      kd_Nm_s_per_rad: 0.05
  # middle finger middle flexion
  - name: mf_j2
    kind: hand
    action_group: finger_mf
    bus: fingers12
    node_id: 23
    home_rad: 0.3
    limits:
      position_min_rad: -0.17
      position_max_rad: 1.75
      soft_margin_rad: 0.087
      velocity_rad_s: 4.0
      acceleration_rad_s2: 40.0
      jerk_rad_s3: 400.0
      torque_Nm: 1.5
      torque_rate_Nm_s: 30.0
      temperature_max_C: 70.0
    gains:
      kp_Nm_per_rad: 3.0
      kd_Nm_s_per_rad: 0.05
  # middle finger distal flexion
  - name: mf_j3
    kind: hand
    action_group: finger_mf
    bus: fingers12
    node_id: 24
    home_rad: 0.2
    limits:
      position_min_rad: -0.17
      position_max_rad: 1.57
      soft_margin_rad: 0.087
      velocity_rad_s: 4.0
      acceleration_rad_s2: 40.0
      jerk_rad_s3: 400.0
      torque_Nm: 1.5
      torque_rate_Nm_s: 30.0
      temperature_max_C: 70.0
    gains:
      kp_Nm_per_rad: 3.0
      kd_Nm_s_per_rad: 0.05
  # ring finger abduction
  - name: rf_j0
    kind: hand
    action_group: finger_rf
    bus: fingers34
    node_id: 31
    home_rad: 0.0
    limits:
      position_min_rad: -0.44
      position_max_rad: 0.44
      soft_margin_rad: 0.087
      velocity_rad_s: 3.0
      acceleration_rad_s2: 40.0
      jerk_rad_s3: 400.0
      torque_Nm: 1.0
      torque_rate_Nm_s: 30.0
      temperature_max_C: 70.0
    gains:
      kp_Nm_per_rad: 2.0
      kd_Nm_s_per_rad: 0.04
  # ring finger proximal flexion
  - name: rf_j1
    kind: hand
    action_group: finger_rf
    bus: fingers34
    node_id: 32
    home_rad: 0.2
    limits:
      position_min_rad: -0.35
      position_max_rad: 1.57
      soft_margin_rad: 0.087
      velocity_rad_s: 4.0
      acceleration_rad_s2: 40.0
      jerk_rad_s3: 400.0
      torque_Nm: 1.5
      torque_rate_Nm_s: 30.0
      temperature_max_C: 70.0
    gains:
      kp_Nm_per_rad: 3.0
      kd_Nm_s_per_rad: 0.05
  # ring finger middle flexion
  - name: rf_j2
    kind: hand
    action_group: finger_rf
    bus: fingers34
    node_id: 33
    home_rad: 0.3
    limits:
      position_min_rad: -0.17
      position_max_rad: 1.75
      soft_margin_rad: 0.087
      velocity_rad_s: 4.0
      acceleration_rad_s2: 40.0
      jerk_rad_s3: 400.0
      torque_Nm: 1.5
      torque_rate_Nm_s: 30.0
      temperature_max_C: 70.0
    gains:
      kp_Nm_per_rad: 3.0
      kd_Nm_s_per_rad: 0.05
  # ring finger distal flexion
  - name: rf_j3
    kind: hand
    action_group: finger_rf
    bus: fingers34
    node_id: 34
    home_rad: 0.2
    limits:
      position_min_rad: -0.17
      position_max_rad: 1.57
      soft_margin_rad: 0.087
      velocity_rad_s: 4.0
      acceleration_rad_s2: 40.0
      jerk_rad_s3: 400.0
      torque_Nm: 1.5
      torque_rate_Nm_s: 30.0
      temperature_max_C: 70.0
    gains:
      kp_Nm_per_rad: 3.0
      kd_Nm_s_per_rad: 0.05
  # thumb abduction
  - name: th_j0
    kind: hand
    action_group: finger_th
    bus: fingers34
    node_id: 41
    home_rad: 0.3
    limits:
      position_min_rad: -0.26
      position_max_rad: 1.05
      soft_margin_rad: 0.087
      velocity_rad_s: 3.0
      acceleration_rad_s2: 40.0
      jerk_rad_s3: 400.0
      torque_Nm: 1.0
      torque_rate_Nm_s: 30.0
      temperature_max_C: 70.0
    gains:
      kp_Nm_per_rad: 2.0
      kd_Nm_s_per_rad: 0.04
  # thumb proximal flexion
  - name: th_j1
    kind: hand
    action_group: finger_th
    bus: fingers34
    node_id: 42
    home_rad: 0.2
    limits:
      position_min_rad: -0.35
      position_max_rad: 1.57
      soft_margin_rad: 0.087
      velocity_rad_s: 4.0
      acceleration_rad_s2: 40.0
      jerk_rad_s3: 400.0
      torque_Nm: 1.5
      torque_rate_Nm_s: 30.0
      temperature_max_C: 70.0
    gains:
      kp_Nm_per_rad: 3.0
      kd_Nm_s_per_rad: 0.05
  # thumb middle flexion
  - name: th_j2
    kind: hand
    action_group: finger_th
    bus: fingers34
    node_id: 43
    home_rad: 0.3
    limits:
      position_min_rad: -0.17
      position_max_rad: 1.75
      soft_margin_rad: 0.087
      velocity_rad_s: 4.0
      acceleration_rad_s2: 40.0
      jerk_rad_s3: 400.0
      torque_Nm: 1.5
      torque_rate_Nm_s: 30.0
      temperature_max_C: 70.0
    gains:
      kp_Nm_per_rad: 3.0
      kd_Nm_s_per_rad: 0.05
  # thumb distal flexion
  - name: th_j3
    kind: hand
    action_group: finger_th
    bus: fingers34
    node_id: 44
    home_rad: 0.2
    limits:
      position_min_rad: -0.17
      position_max_rad: 1.57
      soft_margin_rad: 0.087
      velocity_rad_s: 4.0
      acceleration_rad_s2: 40.0
      jerk_rad_s3: 400.0
      torque_Nm: 1.5
      torque_rate_Nm_s: 30.0
      temperature_max_C: 70.0
    gains:
      kp_Nm_per_rad: 3.0
      kd_Nm_s_per_rad: 0.05
