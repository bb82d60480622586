# config/robots/pincer.yaml with a workspace box whose front edge (y = -0.10 m) lies behind the
# home pose's grasp point (y = -0.18 m): rt_controller --check-config must refuse it.
# Robot description: the planar pincer robot of the MTRF paper's appendix B (the 2D pincer +
# drawer domain): a gantry that moves a parallel-jaw gripper in the table's x-y plane, with no
# rotation (models/pincer/robot.xml). Three motors, all revolute: x_drive and y_drive turn pulleys
# of 0.05 m/rad that move the x and y carriages; `pincer` opens the jaws, each finger 0.05 m/rad
# outward (0 closed, 0.8 rad = 2 x 40 mm open). The robot model ties the slides to the motors by
# joint equalities, so the end-effector site follows the motor angles.
# Joint kinds: every joint is kind hand, commanded directly by action_t.hand_q_target in file
# order (x_drive, y_drive, pincer; n_hand = 3); the controller runs no IK. Schema:
# docs/robot_description.md. The paper gives no hardware figures: ranges, limits and gains are
# plausible choices for a small belt-driven stage. They are set so that a policy step's largest
# move (host_learner/config/families/pincer.yaml: 15 mm = 0.3 rad of a drive) finishes within its
# 100 ms: the limiter's jerk-limited profile takes about 75 ms, and the PD (near critical damping
# on the drive's 0.002 kg m^2) follows within a few milliseconds.

name: pincer
id: pincer0

rates:
  control_hz: 1000
  status_hz: 100
  policy_hz: 10
  mocap_hz: 100
  task_phase_steps: 100

# One CAN FD bus, as for the arm pincer (docs/design.md §7).
buses:
  - name: pincer
    interface: can0
    protocol: can_fd
    arbitration_bitrate_bps: 1000000
    data_bitrate_bps: 5000000

action_groups: [gantry, jaws]

watchdogs:
  action_hold_ms: 200
  action_safe_idle_ms: 2000
  reply_missing_cycles: 5
  overrun_consecutive_max: 20
  overrun_single_max_periods: 5
  mocap_stale_ms: 50
  motor_timeout_ms: 25

# The site moves in a plane 0.035 m above the table; the box holds every place it can reach
# (x -0.21 .. 0.26 m, |y| <= 0.21 m at the drives' hard limits).
workspace:
  min_m: [-0.25, -0.10, 0.00]
  max_m: [0.30, 0.25, 0.10]

models:
  robot_mjcf: ../../../models/pincer/robot.xml
  kinematics_mjcf: ../../../models/pincer/robot.xml
ee_site: pincer_site

joints:
  - name: x_drive
    kind: hand
    action_group: gantry
    bus: pincer
    node_id: 1
    home_rad: 0.0
    limits:
      # -4.2 .. 5.2 rad = -0.21 .. 0.26 m of the x carriage; the soft range (-4.1 .. 5.1 rad) is
      # -0.205 .. 0.255 m: the arena's right wall is at 0.2, the drawer's handle beyond it at 0.245.
      position_min_rad: -4.2
      position_max_rad: 5.2
      soft_margin_rad: 0.1
      # 0.4 m/s; also the fastest a finger pushed by an object the gantry drives it into can
      # backdrive the jaws' motor (8 rad/s; see the jaws' velocity).
      velocity_rad_s: 8.0
      acceleration_rad_s2: 400.0
      jerk_rad_s3: 20000.0
      torque_Nm: 3.0
      torque_rate_Nm_s: 300.0
      temperature_max_C: 70.0
    gains:
      # Critically damped on the x axis' 0.0022 kg m^2 (pulley + 0.38 kg of carriages
      # reflected through 0.05 m/rad): a drive freed from a held contact with its target
      # 0.3 rad away peaks near 7 rad/s, inside velocity_limit's 1.5 x 8 rad/s.
      kp_Nm_per_rad: 10.0
      kd_Nm_s_per_rad: 0.3
  - name: y_drive
    kind: hand
    action_group: gantry
    bus: pincer
    node_id: 2
    home_rad: -3.6  # the grasp point at y = -0.18 m: the fingertips at the front wall's face
    limits:
      position_min_rad: -4.2
      position_max_rad: 4.2
      soft_margin_rad: 0.1
      velocity_rad_s: 8.0
      acceleration_rad_s2: 400.0
      jerk_rad_s3: 20000.0
      torque_Nm: 3.0
      torque_rate_Nm_s: 300.0
      temperature_max_C: 70.0
    gains:
      kp_Nm_per_rad: 10.0
      kd_Nm_s_per_rad: 0.28
  - name: pincer
    kind: hand  # the jaws' opening
    action_group: jaws
    bus: pincer
    node_id: 3
    home_rad: 0.6
    limits:
      position_min_rad: 0.0   # closed
      position_max_rad: 0.8   # fully open: inner faces 2 x 45 mm apart
      # The model's stop for the motor engages this far inside too (models/pincer/robot.xml):
      # jaws slammed open at 1.5 x their velocity limit stay 0.028 rad inside the hard range.
      soft_margin_rad: 0.04
      # The jaws move at up to 7 rad/s by themselves (gains below), and the gantry can backdrive
      # them at up to its own 8 rad/s on top: a puck pinned against a finger's outside pushes it
      # in, the handle post wedged between the fingers pushes them apart. velocity_limit's
      # 1.5 x 14 rad/s leaves room for both and the transients; at 1.5 x 6, 8 and 10 rad/s each
      # such backdrive faulted the controller (12.5 and 15.0 rad/s measured).
      velocity_rad_s: 14.0
      acceleration_rad_s2: 200.0
      jerk_rad_s3: 10000.0
      torque_Nm: 1.0
      torque_rate_Nm_s: 50.0
      temperature_max_C: 70.0
    gains:
      # A little over critical damping on the jaws' 0.00065 kg m^2 (zeta 1.1): the jaws freed
      # from an object they squeeze, with their target the family's largest step (0.3 rad)
      # away, peak near 7 rad/s (at kd 0.08 with 0.4 rad steps: 9 rad/s). Squeezing the puck
      # with the target 0.3 rad closed: 0.9 N m, 9 N per finger.
      kp_Nm_per_rad: 3.0
      kd_Nm_s_per_rad: 0.1
