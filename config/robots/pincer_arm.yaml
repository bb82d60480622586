# Robot description: the planar pincer robot of the MTRF paper's appendix B (pincer + drawer
# domain): a 3-link planar arm (shoulder, elbow, wrist, all revolute about z) carrying a
# 2-finger pincer whose fingers are coupled to one revolute joint (opening angle of each finger).
# Joint kinds: every joint is kind hand, commanded directly by action_t.hand_q_target in file
# order (shoulder, elbow, wrist, opening; n_hand = 4), and the controller runs no IK. The pincer
# family's arm action is a step of each arm joint (host_learner/config/families/pincer_arm.yaml):
# with the arm kind arm and a site step at a held yaw, the IK drove joints onto their stops
# and locked them there, and runs spent tens of thousands of steps in such poses (docs/experiments/README.md
# "The arm pincer's tuning rounds", sixth round). The opening stays the last joint, in its own action group.
# Schema: docs/robot_description.md. Ranges, limits and gains are plausible choices for a
# tabletop planar robot with small servos (the paper gives none). The acceleration and jerk limits
# are high enough for a policy step's 1 cm site move to happen mostly within its 100 ms (a
# jerk-limited 0.03 rad move at 800 rad/s^3 takes ~0.1 s): random actions correlate 0.35 with
# their own step's site motion and 0.30 with the next's. At the first values (a quarter of the
# acceleration, a tenth of the jerk) it was 0.01 and 0.23: a move took 2-3 policy steps, and the
# policy could not tell what its action did (the observation also carries the joint velocities).

name: pincer_arm
id: pincer_arm0

rates:
  control_hz: 1000
  status_hz: 100
  policy_hz: 10
  mocap_hz: 100
  task_phase_steps: 100

# One CAN FD bus: 4 joints would not fit a classic 1 Mbit/s bus at 1 kHz (docs/design.md §7).
buses:
  - name: pincer
    interface: can0
    protocol: can_fd
    arbitration_bitrate_bps: 1000000
    data_bitrate_bps: 5000000

action_groups: [arm, pincer]

watchdogs:
  action_hold_ms: 200
  action_safe_idle_ms: 2000
  reply_missing_cycles: 5
  overrun_consecutive_max: 20
  overrun_single_max_periods: 5
  mocap_stale_ms: 50
  motor_timeout_ms: 25

# The arm moves in the world x-y plane at table height; the box is thin in z.
workspace:
  min_m: [-0.45, -0.45, 0.00]
  max_m: [0.45, 0.45, 0.10]

models:
  robot_mjcf: models/pincer_arm/robot.xml
  kinematics_mjcf: models/pincer_arm/robot.xml
ee_site: pincer_site

joints:
  - name: shoulder
    kind: hand
    action_group: arm
    bus: pincer
    node_id: 1
    home_rad: 0.0
    limits:
      # Almost two turns each way (soft range +-12.35 rad; the wire's position scale ends at
      # +-12.5, docs/can_protocol.md): a multi-turn servo, the wrist's and pincer's cables through
      # a slip ring. The policy sees the shoulder as sin, cos, and the arm need not unwind to
      # reach a block. At +-6.3 rad (one turn) runs J1, J3 and L2 wound the shoulder onto its
      # stop with the block just beyond it, a full turn back the other way (150+ policy steps
      # at the shoulder's step); at +-2.6 and +-3.2 rad, the first rounds, blocks at the back of
      # the arena were reachable only with every joint on a stop or the long way round
      # (docs/experiments/README.md "The arm pincer's tuning rounds").
      position_min_rad: -12.4
      position_max_rad: 12.4
      soft_margin_rad: 0.05
      velocity_rad_s: 2.0
      acceleration_rad_s2: 32.0
      jerk_rad_s3: 800.0
      torque_Nm: 6.0
      torque_rate_Nm_s: 60.0
      temperature_max_C: 70.0
    gains:
      kp_Nm_per_rad: 30.0
      kd_Nm_s_per_rad: 1.0
  - name: elbow
    kind: hand
    action_group: arm
    bus: pincer
    node_id: 2
    home_rad: 1.0
    limits:
      # Bends both ways (soft range +-2.85 rad). With the arm moved by IK it bent one way only
      # (0.2..2.5: one IK branch, and never the straight-arm singularity, where site deltas
      # moved nothing); with joint steps neither matters, and a block by the base collar is
      # graspable from both sides instead of one (docs/experiments/README.md "The arm pincer's tuning rounds", sixth round).
      # Folded to 2.8 rad (the family's action range) the wrist comes within 0.063 m of the
      # shoulder, so the pincer can point straight out at a block against the collar (0.18 m
      # out); at +-2.5 it could not (the wrist >= 0.093 m out), and runs left such blocks
      # alone for the rest of the run (seventh round). The links pass over each other (the
      # robot model has no self-contact).
      position_min_rad: -2.95
      position_max_rad: 2.95
      soft_margin_rad: 0.1
      velocity_rad_s: 2.5
      acceleration_rad_s2: 40.0
      jerk_rad_s3: 1000.0
      torque_Nm: 4.0
      torque_rate_Nm_s: 40.0
      temperature_max_C: 70.0
    gains:
      kp_Nm_per_rad: 20.0
      kd_Nm_s_per_rad: 0.6
  - name: wrist
    kind: hand
    action_group: arm
    bus: pincer
    node_id: 3
    home_rad: -0.5
    limits:
      position_min_rad: -2.0
      position_max_rad: 2.0
      soft_margin_rad: 0.05
      velocity_rad_s: 3.0
      acceleration_rad_s2: 48.0
      jerk_rad_s3: 1200.0
      torque_Nm: 2.0
      torque_rate_Nm_s: 20.0
      temperature_max_C: 70.0
    gains:
      kp_Nm_per_rad: 8.0
      kd_Nm_s_per_rad: 0.2
  - name: pincer
    kind: hand  # action_t.hand_q_target[3]: opening angle
    action_group: pincer
    bus: pincer
    node_id: 4
    home_rad: 0.4
    limits:
      position_min_rad: 0.0   # closed
      position_max_rad: 0.8   # fully open
      soft_margin_rad: 0.02
      velocity_rad_s: 3.0
      acceleration_rad_s2: 80.0
      jerk_rad_s3: 2000.0
      torque_Nm: 1.0
      torque_rate_Nm_s: 20.0
      temperature_max_C: 70.0
    gains:
      # Near critical damping (zeta 0.9 with the two fingers' 0.004 kg m^2 of armature). At
      # kd 0.05 (zeta 0.23) a finger freed from a contact with the target 0.2-0.8 rad away
      # overshot to 4.5+ rad/s, over velocity_limit's 1.5 x 3 rad/s: saturated random actions
      # of the absolute opening (host_learner/config/families/pincer_arm.yaml) faulted the
      # controller (PincerSafety.SaturatedRandomActionsNeverFault).
      kp_Nm_per_rad: 3.0
      kd_Nm_s_per_rad: 0.2
