# The pincer-drawer family, the paper's 2D pincer (host_learner/src/host/family/pincer_family.cpp;
# the MTRF paper's appendix B). The arena frame is the world frame of
# models/scenes/pincer_drawer.xml (origin at the arena's centre on the table top, z up); lengths
# in metres, angles in radians. The paper gives the tasks and the cyclic graph but no reward
# constants: weights, radii and bonuses are our choices, in appendix A's form.

robot_file: config/robots/pincer.yaml
scene_file: models/scenes/pincer_drawer.xml

# The drives' transmission: metres of carriage travel per radian of motor (the joint equalities
# of models/pincer/robot.xml).
drive:
  m_per_rad: 0.05

action:
  # Per policy step the grasp point moves at most this far along each axis from where it is
  # (0.3 rad of a drive: done within the 100 ms step, config/robots/pincer.yaml), inside the
  # reach ranges (the drives' soft ranges: x -0.205 .. 0.255 m, y +-0.205 m).
  max_step_m: 0.015
  reach_x_m: [-0.2, 0.25]   # to 0.25: the drawer's handle is at x = 0.245
  reach_y_m: [-0.2, 0.2]
  # The jaws' opening is absolute: action -1 closed .. +1 open over this range (the joint's
  # range), at most max_opening_step_rad from the measured opening per step (the jaws freed from
  # what they squeeze then stay inside the velocity limit: config/robots/pincer.yaml).
  opening_range_rad: [0.0, 0.8]
  max_opening_step_rad: 0.3

observation:
  # Positions and offsets in decimetres at the network's input.
  offset_scale_per_m: 10.0

# The drawer (models/scenes/pincer_drawer.xml): body `drawer` is the interior's centre and
# slides along -y as the drawer opens (0 .. 0.10 m).
drawer:
  closed_xy_m: [0.125, 0.13]          # body `drawer` (mocap body 1) when closed
  interior_half_size_m: [0.06, 0.045]  # interior 0.12 (x) x 0.09 (y)
  handle_closed_xy_m: [0.245, 0.062]   # drawer_handle_site with the drawer closed
  # The outer front corner of the left side wall (drawer_side_left), drawer closed: a puck beside
  # the drawer goes round it on its way to the mouth.
  side_front_corner_closed_xy_m: [0.055, 0.085]

puck_radius_m: 0.025                   # geom puck_geom

tasks:
  grasp:
    enable: [gantry, jaws]
    reach_weight: 10.0          # per metre of the grasp point's approach to the puck centre
    jaws_weight: 1.0            # per radian from the wanted opening (closed when near, else open)
    near_m: 0.02                # "near": the puck between the jaws
    # The approach (pincer_family.cpp): straight in from behind the puck (within approach_lane_m
    # of its x: the open jaws' inner faces 0.045 m off the axis minus the puck's radius; and not
    # more than that ahead of its centre), from elsewhere by the point approach_back_m behind it (the
    # fingertips, 0.03 m ahead of the grasp point, then clear the puck's back), going round the
    # puck approach_side_m beside it (the palm's half width 0.055 + the puck's radius + 1 cm) and
    # approach_ahead_m ahead of it (the palm's back 0.042 m behind the grasp point + the radius).
    approach_back_m: 0.065
    approach_lane_m: 0.02
    approach_side_m: 0.09
    approach_ahead_m: 0.07
    grasp_radius_m: 0.015       # success: puck centre within this of the grasp point ...
    grasp_opening_max_rad: 0.55 # ... and the jaws closed on it (they stop on the puck at 0.4)
    success_bonus: 5.0
  fill_drawer:
    enable: [gantry, jaws]
    reach_weight: 2.0           # grasp point to puck centre
    puck_weight: 10.0           # the puck's route into the closed drawer
    # Per metre the drawer is open. Above puck_weight: a puck pushed in from the interior's centre
    # toward the back wall shuts an open drawer by as much as it leaves the centre, and this pays
    # for it (with equal weights the two cancel and only the success bonus tells them apart).
    drawer_weight: 20.0
    # The puck's way in (route_m): the lane in front of and inside the drawer,
    # |x - interior x| <= lane_half_width_m (the interior is 0.12 m wide, the puck 0.05 m), opens
    # at the mouth point mouth_margin_m in front of the drawer's open front.
    lane_half_width_m: 0.03
    mouth_margin_m: 0.03
    closed_tolerance_m: 0.01    # success: the puck in the interior and the drawer within this of closed
    success_bonus: 5.0
  pull_open:
    enable: [gantry, jaws]
    reach_weight: 10.0          # per metre of the grasp point's approach to the handle post
    jaws_weight: 1.0            # closed on the post when near, else open
    near_m: 0.015
    # The approach (pincer_family.cpp): straight to the post from the lane behind it (within
    # approach_lane_m of its x), from elsewhere by the point approach_back_m behind it, where the
    # open jaws' fingertips are clear of it.
    approach_back_m: 0.05
    approach_lane_m: 0.02
    open_weight: 50.0           # per metre the drawer is open
    open_success_m: 0.08        # of the 0.10 m slide
    success_bonus: 5.0
