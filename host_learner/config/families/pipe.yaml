# Pipe insertion family (host_learner/src/host/family/pipe_family.cpp; models/scenes/pipe.xml).
# Positions in the arena frame: x, y from arena.center_m, z above the table [m]; angles [rad].
# The released MTRF code has the pipe's pickup reward but no insertion task; values marked
# "ours" are plausible choices for our scene (docs/models.md), not published numbers.
robot_file: config/robots/dhand_sawyer.yaml
scene_file: models/scenes/pipe.xml
phase_steps: 100                  # T (docs/design.md §10)

arena:
  center_m: [0.675, 0.0]          # arena interior x 0.35..1.00, y -0.45..0.45 (models/scenes/arena.xml)
  table_z_m: 0.0

action:                           # the released code's 22-D mapping (docs/design.md §10)
  max_hand_delta_rad: 0.1
  max_ee_delta_m: 0.01
  max_ee_rotation_rad: 0.03

# Pipe centre above this height: off the table. The graph's "lifted" test and the drop penalties
# (the released code's 0.85 m world threshold is 0.09 m above its resting objects; ours).
lifted_z_m: 0.08

pipe:
  tip_offset_m: 0.12              # object_site -> object_tip_site along the pipe axis (pipe.xml)
  half_length_m: 0.12             # centre to either end (capsule 0.2 m + 2 x 0.02 m caps)

fitting:
  mouth_m: [0.265, 0.20, 0.20]    # target_site, world (0.94, 0.20, 0.20); insertion along +x
  inner_half_width_m: 0.028       # square tube, 8 mm clearance around the 0.02 m pipe

# Action boxes: 22 numbers = 16 hand joints, ee x y z, ee rotation x y z (world). Omitted: [-1, 1].
# The policy's [-1, 1] is scaled onto [box_lo, box_hi] (not clipped); lo = hi holds that value.
# scripted_arm (the released pickup's optional scripted arm) is off, as in the released code.
tasks:
  recenter:                       # reposition.py
    enable: [arm, finger_ff, finger_mf, finger_rf, finger_th]
    # Released reposition range: wrist roll and pitch fixed, yaw free.
    box_lo: [-1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, 0, 0, -1]
    box_hi: [1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 0, 0, 1]
    goal_xy_m: [0.0, 0.0]
    success_radius_m: 0.10        # docs/design.md §10; also the graph's "centred" test
    reach_weight: 1.0

  lift:                           # pickup.py, ObjectType.Pipe
    enable: [arm, finger_ff, finger_mf, finger_rf, finger_th]
    box_lo: [-1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, 0, 0, 0]
    box_hi: [1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 0, 0, 0]
    goal_z_m: 0.20                # the fitting's height (ours; released: 0.2 m above its box)
    reach_weight: 1.0
    xy_weight: 2.0
    z_weight: 2.0
    small_bonus_z_m: 0.05         # both pipe ends above (ours)
    small_bonus: 20.0             # doubled within small_bonus_near_m of the goal
    small_bonus_near_m: 0.2
    big_bonus_z_m: 0.10           # both pipe ends above (ours)
    big_bonus: 50.0               # doubled within big_bonus_near_m of the goal
    big_bonus_near_m: 0.1
    table_clear_z_m: 0.12         # palm below: fingers jammed into the table (ours)
    table_clear_weight: 2.0
    success_z_m: 0.10             # pipe centre above (docs/design.md §10: above the lift height)

  insert_approach:                # ours: tip in front of the mouth, axis along +x
    enable: [arm, finger_ff, finger_mf, finger_rf, finger_th]
    standoff_m: 0.05              # target point: mouth - standoff along +x
    position_weight: 2.0
    axis_weight: 1.0
    success_distance_m: 0.02
    success_axis_rad: 0.15
    success_bonus: 10.0
    drop_penalty: 5.0             # flipup.py / bulb.py drop penalty

  insert:                         # ours; fingers frozen (enable only the arm)
    enable: [arm]
    depth_m: 0.04                 # target point: mouth + depth along +x (tube 0.06 m deep)
    position_weight: 2.0
    axis_weight: 1.0
    mouth_bonus: 10.0             # tip inside the fitting's opening
    success_depth_m: 0.03
    success_lateral_m: 0.012
    success_bonus: 50.0
    drop_penalty: 5.0

  remove:                         # ours: pull the pipe back out and hold it
    enable: [arm, finger_ff, finger_mf, finger_rf, finger_th]
    standoff_m: 0.10              # target point: mouth - standoff along +x
    position_weight: 2.0
    success_clear_m: 0.05         # tip at least this far in front of the mouth
    success_bonus: 10.0
    drop_penalty: 5.0

  perturb:                        # reward: RND novelty from the trainer
    enable: [arm, finger_ff, finger_mf, finger_rf, finger_th]
