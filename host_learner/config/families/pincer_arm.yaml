# The pincer-drawer family (host_learner/src/host/family/pincer_arm_family.cpp; the MTRF paper's
# appendix B). Positions in the arena frame (x, y from arena.center_m, z above the table) in
# metres, angles in radians. The paper gives the tasks and the cyclic graph but no reward
# constants, and the released code has no pincer environment: the weights, radii and bonuses are
# our choices in the style of the released hand-arm rewards. Positions from
# models/scenes/pincer_arm_drawer.xml (docs/models.md).

robot_file: config/robots/pincer_arm.yaml
scene_file: models/scenes/pincer_arm_drawer.xml

arena:
  center_m: [0.0, 0.0]  # arena_site centre of the pincer scene (interior x, y -0.45..0.45)
  table_z_m: 0.0

action:
  # The opening target is absolute: action -1 closed .. open_from_action open over this range
  # (the joint's range, config/robots/pincer_arm.yaml), fully open from open_from_action to +1, at
  # most max_opening_step_rad from the measured opening.
  # It was the measured opening + 0.1 rad x action: from rest a step then closed the pincer by
  # 0.045 rad, and while it moved (1 rad/s in most states of run R2's policy) the next
  # observation showed the previous step's action more than its own (action -1: +0.011 rad;
  # the step after, -0.033). The policy sat open by the block for 8k steps, closing 88 times in
  # 5700 visits (docs/experiments/README.md "The arm pincer's tuning rounds", fifth round). The step bound: a finger held by a
  # contact while its target is farther away overshoots when freed; at 0.3 rad (and without a
  # bound) saturated random actions faulted the controller on velocity_limit
  # (PincerSafety.SaturatedRandomActionsNeverFault), at 0.2 they do not.
  opening_range_rad: [0.0, 0.8]
  max_opening_step_rad: 0.2
  # Half the action's range is "open". With the range linear over [-1, 1], a policy that
  # approached open held its opening action at +0.83..+0.96 (tanh saturated, M2) and almost never
  # sampled a close by the block; with the open half, policies keep a spread there and try
  # closes (W1 near the block: mean opening action -0.31; docs/experiments/README.md "The arm pincer's tuning rounds", seventh
  # round).
  open_from_action: 0.0
  # The arm is commanded in joint space: each of shoulder, elbow, wrist turns by at most this
  # much per policy step from its measured angle (about 1.5 cm of site motion at full reach for
  # the shoulder and elbow; 0.1 rad of pincer yaw for the wrist).
  max_joint_step_rad: [0.04, 0.06, 0.1]
  # Each arm joint's target stays inside its range (inside the soft ranges of
  # config/robots/pincer_arm.yaml: +-12.35, +-2.85, +-1.95), and every task's reward costs
  # edge_weight per joint at the range's edge, falling linearly to 0 edge_band_rad inside it.
  # Without the cost, policies held joints on their stops (the action moving nothing there) for
  # thousands of steps: the wrist on +1.95 in runs J1, J3, K2, the elbow straight in K2
  # (docs/experiments/README.md "The arm pincer's tuning rounds", sixth round). With it, O3 still held the wrist on a stop by the
  # base collar for up to 3144 of 5000 steps.
  shoulder_range_rad: [-12.3, 12.3]
  elbow_range_rad: [-2.8, 2.8]
  wrist_range_rad: [-1.9, 1.9]
  edge_band_rad: 0.15
  edge_weight: 1.0

# The drawer (models/scenes/pincer_arm_drawer.xml, docs/models.md): body `drawer` is the interior's
# centre; it slides along its -u axis as it opens. Drawer frame: u along axis_yaw_rad (toward the
# drawer's back), v to its left. It was axis-aligned at (0.30, -0.20): the open drawer's mouth and
# the released knob then lay past the shoulder's reach, so the cycle could not go on after
# pull_open; turned 0.5 rad at (0.33, -0.06) every pose of the cycle is inside the joint ranges.
observation:
  # Offsets in the features (the block, knob and drawer interior relative to the hand or the
  # grasp point, the drawer's opening) are scaled by this (10: decimetres), so the centimetres a
  # grasp needs are tenths at the network's input, as the angles and sines are.
  offset_scale_per_m: 10.0

drawer:
  closed_xy_m: [0.33, -0.06]           # body `drawer` (mocap body 1) and target_site when closed
  axis_yaw_rad: 0.5                    # +u in the world; opening moves the drawer along -u
  interior_half_size_m: [0.06, 0.075]  # interior 0.12 (u) x 0.15 (v) m
  handle_uv_m: [-0.12, -0.08]          # drawer_handle_site (the knob) in the drawer frame

tasks:
  # The grasp point is grasp_offset_m ahead of pincer_site along the pincer's axis. Why: the
  # fingers are hinged 0.02 m off the axis with 4 mm half-thick plates (inner gap 0.032 m when
  # closed), so they stop on the 4 cm block at sin(opening) = 0.004 m / (distance from the hinges
  # to the block's near face): 0.27 rad with the block centred on pincer_site (0.035 m from the
  # hinges), 0.38 rad 5 mm deeper, about the home opening 0.4. The old disc of 2.5 cm around
  # pincer_site with opening < 0.3 therefore held only where the block sat at most 1.5 mm deeper
  # than the site: half the disc could never succeed, however tightly the pincer closed. With the
  # disc of 1.5 cm around a point 1.5 cm ahead, the block's centre is 0..0.03 m ahead of the site
  # and the closed opening 0.09..0.27 rad: every centred block the pincer closes on counts.
  grasp:
    enable: [arm, pincer]
    # Weights per metre and per radian, 10x the first values: with rewards of a few tenths per
    # step the learned temperature's entropy bonus (alpha starts at 1) drowned the distance terms
    # for the first ~10k steps.
    reach_weight: 10.0         # grasp point to block centre (xy)
    align_weight: 0.0          # block's lateral offset from the pincer axis (off: with it, the
                               # policies pointed at the block from afar and came no nearer)
    close_weight: 5.0          # per rad of opening: near, closing below approach_opening pays;
                               # from 3 x close_near_m on, opening below it costs; linear between
    far_close_weight: 5.0      # per rad of opening below approach_opening, from 3 x close_near_m on.
                               # At 0 (runs Q, T, U, V) policies approached half closed and
                               # pushed the block away (docs/experiments/README.md "The arm pincer's tuning rounds", seventh round)
    close_near_m: 0.015        # "near": the block centre within the grasp radius, between the
                               # fingers (at 0.04 m a closed pincer pushed the block ahead of it)
    approach_opening_rad: 0.8  # fully open (home 0.4 rad): near, every bit of closing pays.
                               # Below it nothing paid closing near the block, and policies sat
                               # there open for 15-30k steps: Z1 (0.5), Z6, Z9 (0.7); Z6 then
                               # learned to grasp (docs/experiments/README.md "The arm pincer's tuning rounds", third round)
    grasp_offset_m: 0.015      # grasp point ahead of pincer_site
    grasp_radius_m: 0.015      # block centre within 1.5 cm of the grasp point (the block is 4 cm)
    grasp_opening_max_rad: 0.3 # closed on the block (home opening 0.4 rad)
    success_bonus: 10.0
  fill_drawer:
    enable: [arm, pincer]
    block_weight: 10.0
    drawer_weight: 10.0
    fill_radius_m: 0.05        # block within 5 cm of the closed drawer's interior centre: a
                               # block pushed against the back wall (the interior is 0.12 m
                               # deep) is 4 cm behind it, so pushing the open drawer shut with
                               # the held block fills it
    # The block's way in (pincer_arm_family.cpp block_route_m): the lane in front of and inside the
    # drawer, |v| <= lane_half_width_m (the interior is 0.15 m wide, the block 0.04 m), opens
    # at the mouth point mouth_margin_m in front of the interior's open front; from beside the
    # drawer the block is paid for going round its front corner to that point, not for being
    # pressed against the outside of a side wall.
    lane_half_width_m: 0.05
    mouth_margin_m: 0.04
    closed_tolerance_m: 0.01
    success_bonus: 10.0
  pull_open:
    enable: [arm, pincer]
    reach_weight: 10.0
    open_weight: 50.0
    open_success_m: 0.12       # of the 0.14 m slide
    success_bonus: 10.0
