# Smallest valid description: the base every broken/ fixture was made from (one fault each).
name: minimal
id: minimal0
rates:
  control_hz: 1000
  status_hz: 100
  policy_hz: 10
  mocap_hz: 100
  task_phase_steps: 100
buses:
  - name: main
    interface: can0
    protocol: can_fd
    arbitration_bitrate_bps: 1000000
    data_bitrate_bps: 5000000
action_groups: [arm, grip]
watchdogs:
  action_hold_ms: 200
  action_safe_idle_ms: 2000
  reply_missing_cycles: 5
  overrun_consecutive_max: 20
  overrun_single_max_periods: 5
  mocap_stale_ms: 50
  motor_timeout_ms: 25
workspace:
  min_m: [-0.5, -0.5, 0.0]
  max_m: [0.5, 0.5, 0.5]
models:
  robot_mjcf: models/minimal/robot.xml
  kinematics_mjcf: models/minimal/robot.xml
ee_site: tip
joints:
  - name: shoulder
    kind: arm
    action_group: arm
    bus: main
    node_id: 1
    home_rad: 0.0
    limits:
      position_min_rad: -1.5
      position_max_rad: 1.5
      soft_margin_rad: 0.05
      velocity_rad_s: 2.0
      acceleration_rad_s2: 8.0
      jerk_rad_s3: 80.0
      torque_Nm: 5.0
      torque_rate_Nm_s: 50.0
      temperature_max_C: 70.0
    gains:
      kp_Nm_per_rad: 20.0
      kd_Nm_s_per_rad: 0.5
  - name: finger
    kind: hand
    action_group: grip
    bus: main
    node_id: 2
    home_rad: 0.2
    limits:
      position_min_rad: 0.0
      position_max_rad: 1.0
      soft_margin_rad: 0.05
      velocity_rad_s: 4.0
      acceleration_rad_s2: 40.0
      jerk_rad_s3: 400.0
      torque_Nm: 1.5
      torque_rate_Nm_s: 30.0
      temperature_max_C: 70.0
    gains:
      kp_Nm_per_rad: 3.0
      kd_Nm_s_per_rad: 0.05
