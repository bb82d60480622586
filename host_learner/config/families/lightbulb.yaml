# Lightbulb family (host_learner/src/host/family/lightbulb_family.cpp; models/scenes/lightbulb.xml).
# Positions in the arena frame: x, y from arena.center_m, z above the table [m]; angles [rad].
# Weights and bonuses are the released MTRF code's (bulb.py BulbPhased and its phase envs);
# heights are its thresholds moved to our scene (its objects rest at world z 0.76 m; our bulb's
# glass centre rests 0.03 m above the table); values marked "ours" are plausible choices.
robot_file: config/robots/dhand_sawyer.yaml
scene_file: models/scenes/lightbulb.xml
phase_steps: 100                  # T (docs/design.md §10)

arena:
  center_m: [0.675, 0.0]          # arena interior x 0.35..1.00, y -0.45..0.45 (models/scenes/arena.xml)
  table_z_m: 0.0

action:                           # the released code's 22-D mapping (docs/design.md §10)
  max_hand_delta_rad: 0.1
  max_ee_delta_m: 0.01
  max_ee_rotation_rad: 0.03

# Bulb centre above this height: off the table (graph and drop penalties; released 0.85 m world,
# 0.09 m above its resting objects).
lifted_z_m: 0.12

lamp:
  socket_mouth_m: [0.175, 0.25, 0.179]  # target_site, world (0.85, 0.25, 0.179)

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

  pickup:                         # pickup.py
    enable: [arm, finger_ff, finger_mf, finger_rf, finger_th]
    # Released BULB_PICKUP range: wrist roll and pitch fixed, yaw free.
    box_lo: [-1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, 0, 0, -1]
    box_hi: [1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 0, 0, 1]
    goal_z_m: 0.19                # released 0.92 m world: 0.16 m above its rest height
    reach_weight: 1.0
    xy_weight: 2.0
    z_weight: 2.0
    small_bonus_z_m: 0.09         # released 0.82 m world: rest + 0.06
    small_bonus: 20.0             # doubled within small_bonus_near_m of the goal
    small_bonus_near_m: 0.2
    big_bonus_z_m: 0.15           # released 0.88 m world: rest + 0.12
    big_bonus: 50.0               # doubled within big_bonus_near_m of the goal
    big_bonus_near_m: 0.1
    table_clear_z_m: 0.12         # palm below: fingers jammed into the table (ours)
    table_clear_weight: 2.0
    success_z_m: 0.12             # = lifted_z_m: the graph moves on to flip_up

  flip_up:                        # flipup.py
    enable: [arm, finger_ff, finger_mf, finger_rf, finger_th]
    # Released BULB_FLIPUP velocity limits: no x, y motion. Rotations stay open: with our palm
    # frame the roll that turns the palm up is not a single world-axis rotation.
    box_lo: [-1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, 0, 0, -1, -1, -1, -1]
    box_hi: [1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 0, 0, 1, 1, 1, 1]
    target_m: [0.0, 0.0, 0.245]   # released 0.975 m world over the arena centre: rest + 0.215
    palm_up_wrist_x_rad: 3.141592653589793  # palm up (TaskState wrist angle: 0 = palm down)
    wrist_weight: 5.0
    position_weight: 2.0
    wrist_bonus_rad: 0.2
    wrist_bonus: 10.0
    lifted_bonus: 1.0
    big_bonus_m: 0.075
    big_bonus: 50.0
    drop_penalty: 5.0
    success_wrist_rad: 0.5236     # pi/6 (docs/design.md §10); also the graph's flip_up -> insertion test

  bulb_insertion:                 # bulb.py BulbFixed
    enable: [arm, finger_ff, finger_mf, finger_rf, finger_th]
    # Released BULB_SAWYER velocity limits: no wrist rotation.
    box_lo: [-1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, 0, 0, 0]
    box_hi: [1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 0, 0, 0]
    # Glass centre above the mouth with the base on the socket's bottom (lightbulb.xml: base end
    # 0.068 m below the glass centre, socket floor 0.035 m below the mouth).
    seat_offset_m: 0.033
    xy_weight: 1.0
    z_weight: 2.0
    upright_weight: 1.0           # ours (the socket takes only an upright bulb)
    small_bonus_xy_m: 0.1
    small_bonus: 1.0
    big_bonus_m: 0.03             # ours (released 0.105 m around a free target point)
    big_bonus: 10.0
    drop_penalty: 5.0
    success_xy_m: 0.008           # ours: within the socket's 4 mm clearance (x2)
    success_z_m: 0.01
    success_tilt_rad: 0.2

  perturb:                        # reward: RND novelty from the trainer
    enable: [arm, finger_ff, finger_mf, finger_rf, finger_th]
