<!--
  pincer: the planar pincer robot of the MTRF paper's appendix B (the 2D pincer + drawer domain),
  our own MuJoCo 2.2.2 model. A gantry moves a parallel-jaw gripper in the table's x-y plane: two
  linear axes and the jaws' opening, no rotation. Used by rt_controller (forward kinematics of
  pincer_site) and included by models/scenes/pincer_drawer.xml. Must match
  config/robots/pincer.yaml (checked by tests/sim_bridge/models_test.cpp): joint names and ranges,
  one motor per YAML joint named after it, ctrlrange = +-torque_Nm, gear 1, in YAML order;
  end-effector site pincer_site.

  Transmissions: every motor is a rotary joint (the YAML joints x_drive, y_drive, pincer, in rad),
  as on a belt- or leadscrew-driven stage. Each turns a pulley that moves a slide through a joint
  equality (slide = 0.05 m/rad x motor angle: a 50 mm-radius pulley):
    x_drive -> slide x_axis (the x carriage, carrying the y axis);
    y_drive -> slide y_axis (the y carriage, carrying the gripper);
    pincer  -> slides finger_left and finger_right (each finger 0.05 m/rad outward).
  The slides are not in the YAML and not actuated. sim_bridge starts them where the equalities
  put them, and rt_controller's kinematics places them the same way (kinematic_model.hpp), so
  pincer_site follows the motor angles. The host's families read the transmission ratio from
  host_learner/config/families/pincer.yaml (drive.m_per_rad), which a test keeps equal to these
  equalities.

  Frames: world origin at the arena centre on the table top, z up. With every motor at 0 the
  site is at (0, 0, 0.035). The jaws point along +y. The fingers are 0.06 m long (y) and hang
  from z 0.08 down to 0.02; they and the palm touch only what the scene lets them (the puck and
  the drawer's handle post in models/scenes/pincer_drawer.xml).

  Contact bits as in the other robots: the palm and fingers are contype 4 / conaffinity 9
  (environment and objects); the gantry itself has no contacts (contype 0, conaffinity 0).
-->
<mujoco model="pincer">
  <compiler angle="radian" eulerseq="XYZ" inertiafromgeom="true"/>
  <option timestep="0.001"/>

  <!-- Joint stops (docs/models.md "Joint stops"): the motors' ranges are the YAML hard ranges,
       made stiff (solreflimit 5 ms) and engaged 0.01 rad inside (margin), as for the other
       robots. Each slide has its own stop too, at the motor's range times the transmission
       ratio, as stiff and engaged the same 0.01 rad (0.5 mm) inside: a contact pushing a finger
       (the puck pressed against its outside by the gantry, up to 60 N) is held by the finger's
       stop instead of turning the motor past its range through the equality. The equalities
       are stiffer still (2 ms, impedance 0.99-0.999):  with 5 ms, the fingers' and carriages'
       small masses let the jaws' motor turn 0.23 rad past the fingers stopped on a squeezed
       puck, so the opening read 0.17 rad with the puck held at 0.4.
       The jaws' stops are stiffer (2 ms) and engage farther inside: each finger's 0.02 rad
       (1 mm), the motor's 0.04 rad (the YAML soft margin). The gantry can slam a finger outward
       onto its stop at 6 rad/s (a puck between the open jaws pushed sideways), and with a 0.01
       rad margin that went 0.3 mrad past the hard range; the jaws opening by themselves at
       21 rad/s (1.5 x their velocity limit, where velocity_limit faults) at full torque peak at
       0.798 rad with the motor's stop 0.02 rad inside, at 0.772 with 0.04 (tested in
       tests/sim_bridge/models_test.cpp). -->
  <default>
    <default class="pincer_drive">
      <joint type="hinge" axis="0 0 1" limited="true" armature="0.00125" damping="0.02"
             margin="0.01" solreflimit="0.005 1"/>
      <geom type="cylinder" contype="0" conaffinity="0" size="0.02 0.01" mass="0.05"
            rgba="0.3 0.3 0.35 1"/>
      <motor ctrllimited="true" gear="1"/>
    </default>
    <default class="pincer_gantry">
      <joint type="slide" limited="true" damping="0" margin="0.0005" solreflimit="0.005 1"/>
      <geom type="box" contype="0" conaffinity="0" rgba="0.2 0.4 0.7 1"/>
    </default>
    <default class="pincer_jaw">
      <geom type="box" contype="4" conaffinity="9" condim="4" friction="1.0 0.01 0.0002"
            rgba="0.25 0.25 0.28 1"/>
    </default>
  </default>

  <worldbody>
    <!-- The gantry's fixed frame: everything of the robot hangs from it. -->
    <body name="pincer_base" pos="0 0 0">
      <geom class="pincer_gantry" name="pincer_frame" pos="-0.25 -0.3 0.12" size="0.08 0.02 0.01"
            mass="1.0"/>
      <!-- The three motors stand on the gantry's frame, outside the arena, as on an H-bot
           stage: the belts and the jaws' cable carry their motion to the carriages. Their bodies
           come first, so the YAML joints lead qpos and qvel in YAML order. -->
      <body name="pincer_x_pulley" pos="-0.3 -0.3 0.12">
        <joint class="pincer_drive" name="x_drive" range="-4.2 5.2"/>
        <geom class="pincer_drive" name="pincer_x_pulley_geom"/>
      </body>
      <body name="pincer_y_pulley" pos="-0.25 -0.3 0.12">
        <joint class="pincer_drive" name="y_drive" range="-4.2 4.2"/>
        <geom class="pincer_drive" name="pincer_y_pulley_geom"/>
      </body>
      <body name="pincer_jaw_pulley" pos="-0.2 -0.3 0.12">
        <joint class="pincer_drive" name="pincer" range="0 0.8" armature="0.0005" damping="0.005"
               margin="0.04" solreflimit="0.002 1"/>
        <geom class="pincer_drive" name="pincer_jaw_pulley_geom" size="0.01 0.005" mass="0.02"/>
      </body>
      <body name="pincer_x_carriage" pos="0 0 0.12">
        <joint class="pincer_gantry" name="x_axis" axis="1 0 0" range="-0.21 0.26"/>
        <geom class="pincer_gantry" name="pincer_x_beam" pos="0 0 0" size="0.015 0.3 0.01" mass="0.15"/>
        <body name="pincer_y_carriage" pos="0 0 -0.02">
          <joint class="pincer_gantry" name="y_axis" axis="0 1 0" range="-0.21 0.21"/>
          <geom class="pincer_gantry" name="pincer_y_block" pos="0 -0.02 0" size="0.03 0.03 0.01"
                mass="0.05"/>
          <!-- Palm: the bar the fingers slide on, behind the grasp point (its face at y = -0.03),
               wide enough for the open jaws, low (z 0.02..0.05): it pushes the puck and passes
               under the drawer's handle, which hangs above the puck's height. -->
          <geom class="pincer_jaw" name="pincer_palm" pos="0 -0.036 -0.065" size="0.055 0.006 0.015"
                mass="0.05"/>
          <!-- End effector: the grasp point, between the fingers at mid-finger, 0.035 m above the
               table (the puck's upper half). -->
          <site name="pincer_site" pos="0 0 -0.065" size="0.006" rgba="0 1 0 0.5"/>
          <!-- Fingers: 8 mm plates, inner faces 5 mm off the axis when closed (0 rad), 45 mm at
               0.8 rad: a 50 mm puck is held at 0.4 rad, the 30 mm handle post at 0.2 rad. -->
          <body name="pincer_finger_left" pos="-0.009 0 -0.05">
            <joint class="pincer_gantry" name="finger_left" axis="-1 0 0" range="0 0.04"
                   margin="0.001" solreflimit="0.002 1"/>
            <geom class="pincer_jaw" name="pincer_finger_left_geom" size="0.004 0.03 0.03" mass="0.03"/>
          </body>
          <body name="pincer_finger_right" pos="0.009 0 -0.05">
            <joint class="pincer_gantry" name="finger_right" axis="1 0 0" range="0 0.04"
                   margin="0.001" solreflimit="0.002 1"/>
            <geom class="pincer_jaw" name="pincer_finger_right_geom" size="0.004 0.03 0.03" mass="0.03"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <equality>
    <joint name="x_transmission" joint1="x_axis" joint2="x_drive" polycoef="0 0.05 0 0 0"
           solref="0.002 1" solimp="0.99 0.999 0.001"/>
    <joint name="y_transmission" joint1="y_axis" joint2="y_drive" polycoef="0 0.05 0 0 0"
           solref="0.002 1" solimp="0.99 0.999 0.001"/>
    <joint name="finger_left_transmission" joint1="finger_left" joint2="pincer"
           polycoef="0 0.05 0 0 0"
           solref="0.002 1" solimp="0.99 0.999 0.001"/>
    <joint name="finger_right_transmission" joint1="finger_right" joint2="pincer"
           polycoef="0 0.05 0 0 0"
           solref="0.002 1" solimp="0.99 0.999 0.001"/>
  </equality>

  <!-- YAML joint order, ctrlrange = +-torque_Nm, gear 1 (ctrl in N·m). -->
  <actuator>
    <motor class="pincer_drive" name="x_drive" joint="x_drive" ctrlrange="-3 3"/>
    <motor class="pincer_drive" name="y_drive" joint="y_drive" ctrlrange="-3 3"/>
    <motor class="pincer_drive" name="pincer" joint="pincer" ctrlrange="-1 1"/>
  </actuator>
</mujoco>
