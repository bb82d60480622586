<!--
  pincer: the planar pincer robot of the MTRF paper's appendix (pincer + drawer domain), our own
  MuJoCo 2.2.2 model. A 3-link planar arm (shoulder, elbow, wrist: hinges about world z) carrying
  a 2-finger pincer. Used by rt_controller (forward kinematics of pincer_site) and included by
  models/scenes/pincer_arm_drawer.xml. Must match config/robots/pincer_arm.yaml (checked by
  tests/sim_bridge/models_test.cpp): joint names and ranges, one motor per YAML joint named after
  it, ctrlrange = +-torque_Nm, gear 1, in YAML order; end-effector site pincer_site.

  Frames: world origin at the centre of the robot's base on the table top, z up. The links move in
  a plane 0.08 m above the table (clear of the drawer walls and rails, <= 0.055 m high); the
  finger plates hang down to 0.01 m above the table, so the fingers (not the links) push objects
  and hook the drawer handle.

  Pincer coupling: YAML joint `pincer` is the opening angle of each finger (0 closed, 0.8 open).
  It drives the left finger; the right finger's hinge `pincer_mirror` (not in the YAML, not
  actuated) is tied to it by a joint equality (q_mirror = q_pincer) and turns the other way.

  Contact bits as in models/dhand_sawyer/robot.xml: links contype 2 / conaffinity 1 (environment
  only); fingers contype 4 / conaffinity 9 (environment and objects). The pincer scene puts its
  fence on bit 16, which only the block touches (models/scenes/pincer_arm_drawer.xml).
-->
<mujoco model="pincer">
  <compiler angle="radian" eulerseq="XYZ" inertiafromgeom="true"/>
  <option timestep="0.001"/>

  <!-- Joint stops (docs/models.md "Joint stops"): the ranges below are the mechanical stops and
       equal the YAML hard ranges, so a stop must not give. MuJoCo's default limit (solref 0.02 s,
       no margin) is a soft spring: the pincer closed onto its 0 stop by a contact (a finger
       pressed against a wall, the drawer or the block) or an arm joint pushed onto its stop sinks
       into it and reads below the hard range: position_hard_limit FAULT (suspected cause of the
       one at step 9288 of a pincer training run; not reproduced yet). margin 0.01 engages the stop 0.01 rad inside the range and
       solreflimit 0.005 (5 ms, critically damped, >= 2 timesteps) makes it stiff, as the hand's
       joints in models/dhand_sawyer/robot.xml. The coupling equality is as stiff: with MuJoCo's
       default (20 ms) the mirror finger trailed a fast one, and a finger freed from a contact
       overshot past velocity_limit (PincerSafety.SaturatedRandomActionsNeverFault). sim_bridge
       starts the mirror where the equality puts it (satisfy_joint_equalities). -->
  <default>
    <default class="pincer_link">
      <!-- Small hobby-class servos (YAML: 2-6 N·m): reflected gearbox inertia and friction. -->
      <joint type="hinge" axis="0 0 1" limited="true" armature="0.01" damping="0.2" margin="0.01"
             solreflimit="0.005 1"/>
      <geom type="capsule" contype="2" conaffinity="1" condim="3" friction="0.8 0.005 0.0001"
            rgba="0.2 0.4 0.7 1"/>
      <motor ctrllimited="true" gear="1"/>
    </default>
    <default class="pincer_finger">
      <joint type="hinge" axis="0 0 1" limited="true" armature="0.002" damping="0.05" margin="0.01"
             solreflimit="0.005 1"/>
      <geom type="box" contype="4" conaffinity="9" condim="4" friction="1.0 0.01 0.0002"
            rgba="0.25 0.25 0.28 1"/>
      <motor ctrllimited="true" gear="1"/>
    </default>
  </default>

  <worldbody>
    <body name="pincer_base" pos="0 0 0">
      <geom class="pincer_link" name="pincer_base_geom" type="cylinder" pos="0 0 0.04"
            size="0.04 0.04" mass="1.0"/>
      <!-- Link lengths 0.18 / 0.15 / 0.04 m + 0.06 m fingers: full reach 0.43 m, inside the
           walls of the pincer arena (0.45 m). -->
      <body name="pincer_l1" pos="0 0 0.08">
        <joint class="pincer_link" name="shoulder" range="-12.4 12.4"/>
        <geom class="pincer_link" name="pincer_l1_geom" fromto="0 0 0 0.18 0 0" size="0.015" mass="0.3"/>
        <body name="pincer_l2" pos="0.18 0 0">
          <joint class="pincer_link" name="elbow" range="-2.95 2.95"/>
          <geom class="pincer_link" name="pincer_l2_geom" fromto="0 0 0 0.15 0 0" size="0.013" mass="0.2"/>
          <body name="pincer_l3" pos="0.15 0 0">
            <joint class="pincer_link" name="wrist" range="-2.0 2.0" armature="0.005" damping="0.1"/>
            <geom class="pincer_link" name="pincer_l3_geom" fromto="0 0 0 0.04 0 0" size="0.012" mass="0.1"/>
            <geom class="pincer_link" name="pincer_crossbar" type="box" pos="0.04 0 0"
                  size="0.006 0.03 0.012" mass="0.04"/>
            <!-- End effector: between the finger plates, at mid-finger height. -->
            <site name="pincer_site" pos="0.075 0 -0.035" size="0.006" rgba="0 1 0 0.5"/>
            <body name="pincer_finger_left" pos="0.04 0.02 0">
              <joint class="pincer_finger" name="pincer" range="0 0.8"/>
              <geom class="pincer_finger" name="pincer_finger_left_geom" pos="0.03 0 -0.035"
                    size="0.03 0.004 0.035" mass="0.03"/>
            </body>
            <body name="pincer_finger_right" pos="0.04 -0.02 0">
              <joint class="pincer_finger" name="pincer_mirror" axis="0 0 -1" range="0 0.8"/>
              <geom class="pincer_finger" name="pincer_finger_right_geom" pos="0.03 0 -0.035"
                    size="0.03 0.004 0.035" mass="0.03"/>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <equality>
    <joint name="pincer_coupling" joint1="pincer_mirror" joint2="pincer" polycoef="0 1 0 0 0"
           solref="0.005 1"/>
  </equality>

  <!-- YAML joint order, ctrlrange = +-torque_Nm, gear 1 (ctrl in N·m). -->
  <actuator>
    <motor class="pincer_link" name="shoulder" joint="shoulder" ctrlrange="-6 6"/>
    <motor class="pincer_link" name="elbow" joint="elbow" ctrlrange="-4 4"/>
    <motor class="pincer_link" name="wrist" joint="wrist" ctrlrange="-2 2"/>
    <motor class="pincer_finger" name="pincer" joint="pincer" ctrlrange="-1 1"/>
  </actuator>
</mujoco>
