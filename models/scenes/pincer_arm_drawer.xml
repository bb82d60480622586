<!--
  Pincer + drawer scene (the MTRF paper's planar pincer domain): the pincer robot
  (models/pincer_arm/robot.xml) at the centre of a walled square table arena, a free block and a
  drawer on a slide joint whose handle faces the robot.
  Names the task code reads (docs/models.md):
    body object (free joint object_joint): the block; site object_site (block centre);
    body drawer, slide joint drawer_slide (0 closed .. 0.14 m open, toward the robot along the
    drawer's -u axis, which points 0.5 rad from -x: see the drawer below);
    site drawer_handle_site (knob handle centre); site target_site (drawer interior centre, moves
    with the drawer); site arena_site (box = arena interior).
  The drawer is a frame on the table (back and two sides, open front, no bottom plate) with a knob
  handle on a post ahead of its right side: a held block goes in through the open front, pulling
  the drawer open drags a block at the back out with the back wall.
  Contact bits (conaffinity 0 for everything static or carried by a joint):
    1  the table, the knob and its post: touched by the block and the pincer;
    16 the fence (walls, corner cuts, the base collar, the drawer's rails) and the drawer's
       frame (back and sides): touched by the block only. The pincer works in a layer above the
       fence (our abstraction: the paper does not describe its pincer's contacts): it moves the
       block and pulls the knob, and the block moves the drawer's frame. With the fence solid
       for the pincer too, reset-free runs lost thousands of steps with a finger pressed on a
       wall, a corner cut or the drawer's outside, every action moving nothing
       (docs/experiments/README.md "The arm pincer's tuning rounds", seventh round).
  The drawer never touches its rails or the table (the slide joint carries it).
-->
<mujoco model="pincer_drawer">
  <compiler angle="radian" eulerseq="XYZ" inertiafromgeom="true"/>
  <option timestep="0.001" integrator="Euler" cone="elliptic" impratio="10" noslip_iterations="5"/>
  <include file="../pincer_arm/robot.xml"/>

  <default>
    <default class="pd_static">
      <geom contype="1" conaffinity="0" condim="3" friction="0.8 0.005 0.0001" rgba="0.55 0.45 0.35 1"/>
    </default>
    <default class="pd_fence">
      <geom contype="16" conaffinity="0" condim="3" friction="0.8 0.005 0.0001" rgba="0.55 0.45 0.35 1"/>
    </default>
    <default class="pd_drawer">
      <geom type="box" contype="1" conaffinity="0" condim="3" friction="0.8 0.005 0.0001"
            rgba="0.6 0.4 0.25 1"/>
    </default>
    <default class="pd_drawer_frame">
      <geom type="box" contype="16" conaffinity="0" condim="3" friction="0.8 0.005 0.0001"
            rgba="0.6 0.4 0.25 1"/>
    </default>
    <default class="pd_object">
      <geom contype="8" conaffinity="31" condim="4" friction="0.8 0.01 0.0002" rgba="0.9 0.55 0.1 1"/>
    </default>
  </default>

  <worldbody>
    <light name="top_light" pos="0 0 2.0" dir="0 0 -1" directional="true" diffuse="0.7 0.7 0.7"/>
    <!-- Table top at z = 0. Walls 0.2 m high (a block lifted and thrown must not clear the
         nearer walls), 0.02 m thick, the corners cut at 45 degrees: every
         place a block can rest is within the pincer's grasping reach (site 0.405 m from the
         base, the grasp point 0.015 m beyond it). The arena was the full square |x|, |y| < 0.45:
         its corners lay 0.64 m out and its side walls 0.45 m, and in reset-free training random
         pushes left the block there for good (MTRF run, docs/experiments/README.md "The arm pincer's tuning rounds"). Now the
         side and back walls' inner faces are at 0.38 m and the corner cuts 0.35 m from the
         base (0.38 m at the front right, outside the drawer; 0.40 m at the front left), so a block against any wall has
         its centre <= 0.38 m out (0.40 m at the front-left cut, which must clear the pincer's home
         pose); the front wall stays at 0.45 m behind the drawer, and a filler closes the space
         between the drawer's back and the front-left cut. -->
    <geom class="pd_static" name="table" type="box" pos="0 0 -0.025" size="0.6 0.6 0.025"
          rgba="0.75 0.7 0.6 1"/>
    <geom class="pd_fence" name="wall_back" type="box" pos="-0.39 0 0.1" size="0.01 0.40 0.1"/>
    <geom class="pd_fence" name="wall_front" type="box" pos="0.46 0 0.1" size="0.01 0.40 0.1"/>
    <geom class="pd_fence" name="wall_left" type="box" pos="0.03 0.39 0.1" size="0.43 0.01 0.1"/>
    <geom class="pd_fence" name="wall_right" type="box" pos="0.03 -0.39 0.1" size="0.43 0.01 0.1"/>
    <!-- Collar round the robot's base, radius 0.16 m, 0.04 m high (the block's height; part of
         the fence, so the pincer and the drawer's frame pass over it): a block pushed toward the
         base stops with its centre >= 0.18 m out. At 0.12 m (the block >= 0.14 m out) the
         pincer reached a block there only with the elbow nearly folded and the pincer turned
         across, and reset-free runs left it there for good (J3, K1, L1, O3, U1:
         docs/experiments/README.md "The arm pincer's tuning rounds"). A larger collar would close the block's way round the
         front end of the drawer's left wall (0.23 m from the base) into its mouth. -->
    <geom class="pd_fence" name="base_collar" type="cylinder" pos="0 0 0.02" size="0.16 0.02"/>
    <!-- Corner cuts: inner face at distance d from the base along the diagonal (d + 0.01 to the
         box centre), long enough to meet both walls. -->
    <geom class="pd_fence" name="wall_corner_back_left" type="box" pos="-0.2546 0.2546 0.1"
          euler="0 0 -0.785398" size="0.01 0.2 0.1"/>
    <geom class="pd_fence" name="wall_corner_back_right" type="box" pos="-0.2546 -0.2546 0.1"
          euler="0 0 0.785398" size="0.01 0.2 0.1"/>
    <geom class="pd_fence" name="wall_corner_front_left" type="box" pos="0.2899 0.2899 0.1"
          euler="0 0 0.785398" size="0.01 0.2 0.1"/>
    <!-- Filler between the front-left cut, the front wall and the drawer's back (>= 7 mm behind
         it): closes the pocket there, 0.40-0.45 m out. -->
    <geom class="pd_fence" name="wall_behind_drawer" type="box" pos="0.4175 0.09 0.1"
          size="0.0325 0.09 0.1"/>
    <geom class="pd_fence" name="wall_corner_front_right" type="box" pos="0.2758 -0.2758 0.1"
          euler="0 0 -0.785398" size="0.01 0.22 0.1"/>
    <site name="arena_site" type="box" pos="0 0 0.06" size="0.45 0.45 0.06" rgba="0 1 0 0.1" group="4"/>

    <!-- Drawer, in its housing (a static body: rails either side), both turned 0.5 rad about z:
         the drawer's back faces the direction 0.5 rad from +x, and it opens along the opposite
         direction, toward the robot and its -y side. Drawer frame: u along that axis (+u = toward
         the back), v across (+v = its left), origin at the closed interior's centre
         (0.33, -0.06) in the world. Interior 0.12 (u) x 0.15 (v) m, walls 0.05 m high, 0.29 kg;
         open front and no bottom; slide 0..0.14 m along -u.
         Why this shape and place (each replaced something unsolvable):
         - the finger plates hang from z 0.08 to 0.01, so no drawer part may lie across the
           entrance at finger height: a front bar kept the fingers (and the held block) out of the
           interior; with no bottom, closing the drawer carries nothing in, so the pincer carries
           the block in (or pushes the open drawer shut with the held block against the back wall);
         - to pull, the pincer needs something to grip: its closed inner gap is 0.032 m, so the
           handle is a 0.04 m knob (like the block) on a post 0.05 m ahead of the right (-v) side
           wall's front end; the pincer grasps it pointing along +u, the post between the fingers;
         - reach: the planar arm (models/pincer_arm/robot.xml) on its home (elbow-positive) branch
           points the pincer well only near its radial direction. An axis-aligned drawer at
           (0.30, -0.20) put the open drawer's mouth and the released knob ~0.05 m from the base,
           past the shoulder's stop (-2.6 rad), so the pincer could pull the drawer but never
           get back to the block inside it. Turned 0.5 rad, every pose of the cycle (block at
           the back of the closed drawer, knob closed and open, backing off the open knob, the
           open drawer's mouth) stays >= 0.26 rad inside every joint's soft range (the route
           round the left wall's front end >= 0.14 rad), with the drawer's far corner 0.013 m
           inside the front wall. -->
    <body name="drawer_housing" pos="0.33 -0.06 0" euler="0 0 0.5">
      <geom class="pd_fence" name="drawer_rail_left" type="box" pos="0.01 0.09 0.025"
            size="0.06 0.005 0.025"/>
      <geom class="pd_fence" name="drawer_rail_right" type="box" pos="0.01 -0.09 0.025"
            size="0.06 0.005 0.025"/>
      <body name="drawer" pos="0 0 0">
        <joint name="drawer_slide" type="slide" axis="-1 0 0" limited="true" range="0 0.14"
               damping="2" frictionloss="0.2" armature="0.01"/>
        <geom class="pd_drawer_frame" name="drawer_back" pos="0.065 0 0.026" size="0.005 0.08 0.025"
              mass="0.1"/>
        <geom class="pd_drawer_frame" name="drawer_side_left" pos="0 0.08 0.026" size="0.07 0.005 0.025"
              mass="0.08"/>
        <geom class="pd_drawer_frame" name="drawer_side_right" pos="0 -0.08 0.026" size="0.07 0.005 0.025"
              mass="0.08"/>
        <geom class="pd_drawer" name="drawer_handle_post" pos="-0.085 -0.08 0.03"
              size="0.015 0.004 0.02" mass="0.005"/>
        <geom class="pd_drawer" name="drawer_handle" pos="-0.12 -0.08 0.03" size="0.02 0.02 0.02"
              mass="0.02" rgba="0.3 0.3 0.3 1"/>
        <site name="drawer_handle_site" pos="-0.12 -0.08 0.03" size="0.006" rgba="1 0 0 0.5"/>
        <site name="target_site" pos="0 0 0.02" size="0.01" rgba="0 0 1 0.3"/>
      </body>
    </body>

    <!-- Block: 0.04 m cube, 0.05 kg, on the table away from the arm and the drawer. -->
    <body name="object" pos="0.12 0.28 0.02">
      <freejoint name="object_joint"/>
      <geom class="pd_object" name="block_geom" type="box" size="0.02 0.02 0.02" mass="0.05"/>
      <site name="object_site" pos="0 0 0" size="0.008" rgba="1 0 0 0.5"/>
    </body>
    <camera name="scene_camera" mode="fixed" pos="0 -1 1.1" xyaxes="1 0 0 0 0.74 0.673"/>
  </worldbody>
</mujoco>
