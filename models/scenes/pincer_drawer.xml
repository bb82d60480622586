<!--
  Pincer + drawer scene (the MTRF paper's 2D pincer domain, appendix B): the gantry pincer
  (models/pincer/robot.xml) over a walled arena, a free puck and a drawer that slides
  along y at the arena's back right.
  Names the task code reads (docs/models.md):
    body object (free joint object_joint): the puck; site object_site (puck centre);
    body drawer (origin: the interior's centre), slide joint drawer_slide (0 closed .. 0.10 m
    open, toward -y); site drawer_handle_site (handle post centre); site target_site (interior
    centre, moves with the drawer); site arena_site (box = arena interior).
  The fence (the walls, the drawer's channel) and the drawer's frame (back and sides) stop the
  puck but not the gripper, which works in a layer above them (our abstraction: the paper does not
  describe its pincer's contacts). So the jaws can take a puck that lies against a wall, and
  nothing holds the gripper but the puck and the drawer's handle post. The fence, and the drawer's
  back wall, are 0.2 m high: a puck thrown up does not leave the arena or land behind the drawer.
  Where the puck can be: |x| <= 0.175, -0.125 <= y <= 0.175 (its centre, against a wall) or
  inside the drawer; the gripper's grasp point reaches |x|, |y| <= 0.205, so every place is
  graspable from behind (the jaws point along +y: coming up to the puck their tips are 0.055 m
  behind its centre, at most y = -0.18). Nothing can get behind the drawer: its channel's only opening is
  the drawer itself.
  Contact bits (conaffinity 0 for everything static or carried by a joint; the drawer never
  touches its channel: the slide joint carries it):
    1  the table and the handle post: touched by the puck and the gripper;
    16 the fence and the drawer's frame: touched by the puck only (the gripper's conaffinity
       is 9).
  The puck is contype 8 / conaffinity 31.
-->
<mujoco model="pincer_drawer">
  <compiler angle="radian" eulerseq="XYZ" inertiafromgeom="true"/>
  <option timestep="0.001" integrator="Euler" cone="elliptic" impratio="10" noslip_iterations="5"/>
  <include file="../pincer/robot.xml"/>

  <default>
    <default class="pd_static">
      <geom type="box" contype="1" conaffinity="0" condim="3" friction="0.8 0.005 0.0001"
            rgba="0.55 0.45 0.35 1"/>
    </default>
    <!-- The fence and the drawer's frame are stiff for the puck: a 2 ms time constant, made the
         contact's by solmix. With MuJoCo's default (20 ms) the gripper, which passes through
         them with up to 60 N, pressed a puck through a wall and off the table. -->
    <default class="pd_fence">
      <geom type="box" contype="16" conaffinity="0" condim="3" friction="0.8 0.005 0.0001"
            solref="0.002 1" solmix="1000000" rgba="0.55 0.45 0.35 0.6"/>
    </default>
    <default class="pd_drawer">
      <geom type="box" contype="1" conaffinity="0" condim="3" friction="0.8 0.005 0.0001"
            rgba="0.6 0.4 0.25 1"/>
    </default>
    <default class="pd_drawer_frame">
      <geom type="box" contype="16" conaffinity="0" condim="3" friction="0.8 0.005 0.0001"
            solref="0.002 1" solmix="1000000" rgba="0.6 0.4 0.25 0.8"/>
    </default>
  </default>

  <worldbody>
    <light name="top_light" pos="0 0 2.0" dir="0 0 -1" directional="true" diffuse="0.7 0.7 0.7"/>
    <geom class="pd_static" name="table" pos="0 0 -0.025" size="0.35 0.35 0.025" friction="0.4 0.005 0.0001"
          rgba="0.75 0.7 0.6 1"/>
    <!-- Walls 0.1 m thick and 0.2 m high, inner faces at |x| = 0.2, y = 0.2 and y = -0.15. The
         front wall stands 5 cm nearer than the reach: the jaws take a puck from behind (-y), their
         tips 5.5 cm behind its centre as they come up to it, and the grasp point reaches
         y = -0.205. A puck against a front wall at y = -0.2 (centre at -0.175) could not be
         taken at all. -->
    <geom class="pd_fence" name="wall_left" pos="-0.25 0 0.1" size="0.05 0.3 0.1"/>
    <geom class="pd_fence" name="wall_right" pos="0.25 0 0.1" size="0.05 0.3 0.1"/>
    <geom class="pd_fence" name="wall_front" pos="0 -0.2 0.1" size="0.3 0.05 0.1"/>
    <geom class="pd_fence" name="wall_back" pos="0 0.25 0.1" size="0.3 0.05 0.1"/>
    <!-- The drawer's channel: from the closed drawer's front (y = 0.085) to the back wall,
         between x = 0.055 and the right wall (0.2). Its left wall is flush with the drawer's
         left side wall: with a ledge there, a puck pushed along the open drawer's side stuck
         in the corner of ledge and side wall, behind the handle. -->
    <geom class="pd_fence" name="channel_left" pos="0.06 0.1425 0.1" size="0.005 0.0575 0.1"/>
    <site name="arena_site" type="box" pos="0 0.025 0.1" size="0.2 0.175 0.1" rgba="0 1 0 0.1" group="4"/>

    <!-- Drawer: interior 0.12 (x) x 0.09 (y) m, centred at (0.125, 0.13) when closed; open
         front (toward -y), no bottom: a puck inside it moves with the back wall as the drawer is
         pulled open and pushes the back wall when it is pushed in. The handle is a short post
         (radius 15 mm, z 0.055..0.085) beyond the arena's right wall, at x = 0.245 and 2.3 cm
         ahead of the drawer's front, on an arm from the right side wall's front end at the same
         height: both hang above the puck (0.05 m high) and the gripper's palm; only the fingers
         reach them. The jaws close on the post from behind (-y) and pull. Nowhere the puck can
         be do the jaws around it, even wide open, reach the post (the puck's centre stays at
         x <= 0.175: the open jaws' outer faces at 0.228, the post from 0.23). A post where the
         puck can go ended between the jaws of a gripper carrying the puck to the mouth, and
         blocked it; standing on the table, it blocked every way to a puck beside the drawer. -->
    <body name="drawer" pos="0.125 0.13 0">
      <!-- A stiff closed stop: the puck pushed in by the gripper presses the drawer onto it. -->
      <joint name="drawer_slide" type="slide" axis="0 -1 0" limited="true" range="0 0.10"
             damping="1" frictionloss="0.05" armature="0.01" solreflimit="0.002 1"/>
      <geom class="pd_drawer_frame" name="drawer_back" pos="0 0.055 0.1" size="0.07 0.01 0.1"
            mass="0.1"/>
      <geom class="pd_drawer_frame" name="drawer_side_left" pos="-0.065 0.005 0.04"
            size="0.005 0.05 0.04" mass="0.05"/>
      <geom class="pd_drawer_frame" name="drawer_side_right" pos="0.065 0.005 0.04"
            size="0.005 0.05 0.04" mass="0.05"/>
      <geom class="pd_drawer_frame" name="drawer_handle_arm" pos="0.095 -0.055 0.07"
            size="0.025 0.01 0.0075" mass="0.005"/>
      <geom class="pd_drawer" name="drawer_handle" type="cylinder" pos="0.12 -0.068 0.07"
            size="0.015 0.015" mass="0.01" rgba="0.3 0.3 0.3 1"/>
      <site name="drawer_handle_site" pos="0.12 -0.068 0.07" size="0.006" rgba="1 0 0 0.5"/>
      <site name="target_site" pos="0 0 0.025" size="0.01" rgba="0 0 1 0.3"/>
    </body>

    <!-- Puck: radius 0.025 m, 0.05 m high, 0.05 kg; it slides on the table and does not tip
         when pushed at the gripper's height (push height x friction < radius). Its contacts are
         as stiff as the fence's: with MuJoCo's default, scaled by the puck's small mass, the
         jaws squeezing it (up to 18 N) sank 9 mm into it. -->
    <body name="object" pos="-0.08 0.05 0.025">
      <freejoint name="object_joint"/>
      <geom name="puck_geom" type="cylinder" size="0.025 0.025" mass="0.05" contype="8"
            conaffinity="31" condim="4" friction="0.5 0.01 0.0002"
            solref="0.002 1" solmix="1000000" rgba="0.9 0.55 0.1 1"/>
      <site name="object_site" pos="0 0 0" size="0.008" rgba="1 0 0 0.5"/>
    </body>
    <camera name="scene_camera" mode="fixed" pos="0 -0.7 0.8" xyaxes="1 0 0 0 0.75 0.66"/>
  </worldbody>
</mujoco>
