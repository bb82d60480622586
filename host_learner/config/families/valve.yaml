# The in-hand valve family (host_learner/src/host/family/valve_family.cpp): every constant its
# rewards, success predicates, selection function, action mapping and boxes use. Positions are in
# the arena frame (x, y from arena.center_m, z above the table), in metres; angles in radians.
#
# Sources: the released MTRF code (r3l/r3l_envs/inhand_env/{reposition,pickup,flipup,rotate,
# base}.py) for weights and bonuses; docs/design.md §10 for the evaluation thresholds; our scene
# (models/scenes/valve.xml, docs/models.md) for positions. The released environment's table sits
# near z = 0.72-0.75 m in its world; its heights are converted here as "height above the resting
# valve" and added to the resting hub height of our valve (0.0145 m).

robot_file: config/robots/dhand_sawyer.yaml
scene_file: models/scenes/valve.xml
phase_steps: 100  # T, policy steps per phase (the released code, docs/design.md §10)

arena:
  center_m: [0.675, 0.0]  # arena_site centre (models/scenes/arena.xml)
  table_z_m: 0.0          # table top (docs/models.md)

# The released code's 22-D mapping (about 1 cm per step in xyz, a few hundredths of a rad in
# rotation, docs/design.md §10); the same values as the recenter task it replaces.
action:
  max_hand_delta_rad: 0.1
  max_ee_delta_m: 0.01
  max_ee_rotation_rad: 0.03

# The valve counts as lifted above this hub height: the released code's "picked up" threshold
# (object z > 0.85 with the valve resting near 0.75: 0.10 m above rest) + 0.0145 m rest height.
lifted_z_m: 0.115

tasks:
  recenter:
    enable: [arm, finger_ff, finger_mf, finger_rf, finger_th]
    goal_xy_m: [-0.025, 0.10]  # target_site (0.65, 0.10) in the arena frame
    success_radius_m: 0.10     # released evaluation: recenter xy < 0.1 m
    reach_weight: 1.0          # reposition.py: object_to_hand_xyz_distance_reward 1.0
    xy_weight: 1.0             # reposition.py: object_to_target_xy_distance_reward 1.0
    span_weight: 0.03          # base.py span_dist: -0.03 |q_hand - pose|
    # base.py span pose: act_mid + 0.5 act_rng = 75 % of each hand joint's range
    # (config/robots/dhand_sawyer.yaml ranges); order ff, mf, rf, th; j0..j3 each.
    span_pose_rad: [0.22, 1.09, 1.27, 1.135,
                    0.22, 1.09, 1.27, 1.135,
                    0.22, 1.09, 1.27, 1.135,
                    0.7225, 1.09, 1.27, 1.135]

  lift:
    # The arm is scripted (released pickup.py script_motion: down for 20 of 100 steps, then up);
    # the policy moves the fingers only.
    enable: [finger_ff, finger_mf, finger_rf, finger_th]
    scripted_arm:
      down_z_m: 0.17       # palm height that puts the fingertips at the valve (fingers down)
      up_z_m: 0.35
      down_fraction: 0.2
    goal_m: [-0.025, 0.10, 0.18]  # pickup.py: box centre + 0.2 m (0.17 m above the resting valve)
    reach_weight: 1.0             # pickup.py weights: hand 1, xy 2, z 2, table_clear 2
    xy_weight: 2.0
    z_weight: 2.0
    small_bonus_z_m: 0.035        # pickup.py: 0.77 (0.02 m above rest) + 0.0145
    small_bonus: 20.0
    small_bonus_near_m: 0.2
    small_bonus_near: 20.0
    big_bonus: 50.0               # above lifted_z_m (pickup.py big threshold 0.85)
    big_bonus_near_m: 0.15
    big_bonus_near: 50.0
    table_clear_z_m: 0.03         # pickup.py: palm below 0.75 (about the table surface + 3 cm)
    table_clear_penalty: 2.0      # weight 2 x 1

  flip_up:
    enable: [arm, finger_ff, finger_mf, finger_rf, finger_th]
    # The arm may translate and roll the wrist (rotation about world x); rotation about y and z
    # is held (the released reward penalises the yaw error; TaskState has no yaw).
    box_lo: [-1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1,
             -1, -1, -1, -1, 0, 0]
    box_hi: [1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1,
             1, 1, 1, 1, 0, 0]
    goal_m: [-0.025, 0.10, 0.25]        # flipup.py target: 0.25 m above the resting valve
    wrist_upright_rad: 3.141592653589793  # palm up (wrist_roll_rad: 0 = palm down)
    success_tolerance_rad: 0.5235987755982988  # pi/6 (docs/design.md §10)
    wrist_weight: 5.0                   # flipup.py sawyer_to_target_x_circle_distance 5.0
    xyz_weight: 2.0                     # flipup.py object_to_target_xyz_distance 2.0
    bonus_tolerance_rad: 0.2
    small_bonus: 10.0
    lifted_bonus: 1.0
    big_bonus_near_m: 0.075
    big_bonus: 50.0
    drop_penalty: 5.0

  reorient:
    enable: [arm, finger_ff, finger_mf, finger_rf, finger_th]
    # Palm up stays palm up: the ee may translate, not rotate (our choice; the released midair
    # config narrows the arm's range instead).
    box_lo: [-1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1,
             -1, -1, -1, 0, 0, 0]
    box_hi: [1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1,
             1, 1, 1, 0, 0, 0]
    goal_m: [-0.025, 0.10, 0.25]         # rotate.py target (0.72, 0.15, 1.0): same as flip-up
    goal_angle_rad: 3.141592653589793    # reorient.py fixed target yaw pi
    symmetry_rad: 2.0943951023931953     # 120 degrees (3 prongs)
    success_angle_rad: 0.2               # docs/design.md §10
    xyz_weight: 5.0                      # rotate.py weights: xyz 5, mod-120 angle 1
    angle_weight: 1.0
    small_bonus_xyz_m: 0.1
    small_bonus_angle_rad: 0.25
    small_bonus: 10.0
    big_bonus_xyz_m: 0.075
    big_bonus_angle_rad: 0.1
    big_bonus: 50.0
    drop_penalty: 5.0

  perturb:
    # Reward: RND novelty, added by the trainer (the family's reward is 0).
    enable: [arm, finger_ff, finger_mf, finger_rf, finger_th]
