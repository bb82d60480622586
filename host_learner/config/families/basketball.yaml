# Basketball family (host_learner/src/host/family/basketball_family.cpp; models/scenes/basketball.xml).
# Positions in the arena frame: x, y from arena.center_m, z above the table [m].
# Weights and bonuses are the released MTRF code's (basket.py BasketPhased and its phase envs);
# heights are its thresholds moved to our scene (its objects rest at world z 0.76 m; our ball's
# centre rests 0.045 m above the table); values marked "ours" are plausible choices.
robot_file: config/robots/dhand_sawyer.yaml
scene_file: models/scenes/basketball.xml
phase_steps: 100                  # T (docs/design.md §10)

arena:
  center_m: [0.675, 0.0]          # arena interior x 0.35..1.00, y -0.45..0.45 (models/scenes/arena.xml)
  table_z_m: 0.0

action:                           # the released code's 22-D mapping (docs/design.md §10)
  max_hand_delta_rad: 0.1
  max_ee_delta_m: 0.01
  max_ee_rotation_rad: 0.03

drop_z_m: 0.135                   # ball centre below: dropped (released 0.85 m world: rest + 0.09)
carry_z_m: 0.30                   # ball centre above: carried high, the graph picks the dunk
                                  # (released 1.1 m world: rest + 0.34; ours a bit lower)

hoop:
  rim_center_m: [0.125, 0.25, 0.35]  # target_site, world (0.80, 0.25, 0.35)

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

  lift:                           # pickup.py
    enable: [arm, finger_ff, finger_mf, finger_rf, finger_th]
    # Released BASKET_PICKUP velocity limits (0.001, 0.001, 0.01 m, no rotation): slow x, y.
    box_lo: [-1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -0.1, -0.1, -1, 0, 0, 0]
    box_hi: [1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 0.1, 0.1, 1, 0, 0, 0]
    goal_z_m: 0.45                # released 1.2 m world: rest + 0.44 (ours: within reach)
    reach_weight: 1.0
    xy_weight: 2.0
    z_weight: 2.0
    small_bonus_z_m: 0.105        # released 0.82 m world: rest + 0.06
    small_bonus: 20.0             # doubled within small_bonus_near_m of the goal
    small_bonus_near_m: 0.2
    big_bonus_z_m: 0.165          # released 0.88 m world: rest + 0.12
    big_bonus: 50.0               # doubled within big_bonus_near_m of the goal
    big_bonus_near_m: 0.1
    table_clear_z_m: 0.12         # palm below: fingers jammed into the table (ours)
    table_clear_weight: 2.0

  dunk:                           # basket.py BasketFixed (the released "reposition midair" phase)
    enable: [arm, finger_ff, finger_mf, finger_rf, finger_th]
    # Released BASKET_SAWYER limits: no wrist rotation. Unlike the released hoop (straight ahead
    # of the lift point), ours is offset in y, so x, y and z stay open.
    box_lo: [-1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, 0, 0, 0]
    box_hi: [1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 0, 0, 0]
    # Target point above the rim centre (released: 0.175 m above its hoop site). Ours: the ball's
    # bottom 0.07 m over the rim (ball radius 0.045 m, rim tube 0.006 m).
    above_rim_m: 0.12
    xy_weight: 2.0
    z_weight: 2.0
    small_bonus_m: 0.1
    small_bonus: 10.0
    big_bonus_m: 0.05
    big_bonus: 50.0
    drop_penalty: 1.0
    success_distance_m: 0.05      # ours: over the rim's opening (clear radius 0.077 m)

  perturb:                        # reward: RND novelty from the trainer
    enable: [arm, finger_ff, finger_mf, finger_rf, finger_th]
