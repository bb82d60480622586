<!--
  dhand_sawyer: a 7-joint Sawyer-like arm carrying a 16-joint, 4-finger D'Hand-like hand.
  Our own model (primitives only, no meshes) for MuJoCo 2.2.2. Used two ways:
    - rt_controller: kinematic/dynamic model for IK and gravity compensation (mj_rne / qfrc_bias);
    - sim_bridge:    included by every hand-arm scene under models/scenes/ (<include file=.../>).
  Sizes, masses and sources: docs/models.md.

  Frames: world = arm base frame: origin at the centre of the arm's base on the table top,
  x forward (toward the task arena), z up. The scenes put the table top at z = 0.

  Must stay consistent with config/robots/dhand_sawyer.yaml (tests/sim_bridge/models_test.cpp
  checks it): joint names, ranges (limited="true": MuJoCo 2.2.2 ignores a range without it),
  one torque actuator per joint named after the joint, ctrlrange = +-torque_Nm, gear 1, in YAML
  joint order; end-effector site palm_site.

  Contact bits (contype / conaffinity), shared with the scenes:
    1 = static environment (table, walls, props), 2 = arm links, 4 = hand, 8 = task objects.
  Arm:  contype 2, conaffinity 1   -> touches environment only (no arm self-collision).
  Hand: contype 4, conaffinity 9   -> touches environment and objects (not arm, not itself).
-->
<mujoco model="dhand_sawyer">
  <compiler angle="radian" eulerseq="XYZ" inertiafromgeom="true"/>
  <option timestep="0.001"/>

  <default>
    <default class="dhs_arm">
      <!-- Armature ~ reflected rotor inertia through the harmonic drive, damping ~ drive and
           series-elastic losses: plausible values, not published. -->
      <!-- margin: the joint-limit constraint engages 0.01 rad inside the range, so a limp joint
           resting on its mechanical stop still reads inside the controller's hard limit (the
           YAML range) and a reset_fault is possible without moving it by hand. -->
      <joint type="hinge" axis="0 0 1" limited="true" armature="0.3" damping="5" margin="0.01"/>
      <geom type="capsule" contype="2" conaffinity="1" condim="3" friction="0.8 0.005 0.0001"
            rgba="0.70 0.12 0.12 1"/>
      <motor ctrllimited="true" gear="1"/>
    </default>
    <default class="dhs_hand">
      <!-- Smart-servo joints (D'Hand / ROBEL class, docs/design.md §10): gearbox reflected inertia
           and friction dominate the tiny link inertias, which keeps 1 ms steps stable.
           solreflimit 5 ms (default 20 ms): the range is a stiff mechanical stop, so a limp
           finger falling onto it stops inside the hard range (docs/models.md "Joint stops"). -->
      <joint type="hinge" limited="true" armature="0.002" damping="0.1" margin="0.01" solreflimit="0.005 1"/>
      <geom type="capsule" contype="4" conaffinity="9" condim="3" friction="1.0 0.01 0.0002"
            rgba="0.25 0.25 0.28 1"/>
      <motor ctrllimited="true" gear="1"/>
      <default class="dhs_tip">
        <!-- Torsional friction at the fingertips helps in-hand reorientation. -->
        <geom condim="4" rgba="0.15 0.15 0.15 1"/>
      </default>
      <default class="dhs_abduct">
        <joint axis="1 0 0"/>
      </default>
      <default class="dhs_flex">
        <joint axis="0 1 0"/>
      </default>
    </default>
  </default>

  <worldbody>
    <!-- Fixed base: a 0.12 m riser plus the Sawyer base (0.08 m to j0), welded to the world. The
         riser lifts the hand's fingertips ~0.1 m above the table at the home pose. Its mass
         only counts toward the total: it never moves. -->
    <body name="arm_base" pos="0 0 0">
      <geom class="dhs_arm" type="cylinder" name="arm_base_geom" pos="0 0 0.1" size="0.09 0.1"
            mass="2.0"/>
      <!-- Joint offsets (pos / euler as URDF origin xyz / rpy) follow the published Sawyer URDF
           kinematics (sawyer_description), so the Intera "neutral" home pose of the YAML puts
           the hand palm-down in front of the robot as on the real arm. Masses are rounded
           published link masses (docs/design.md §10 for ranges and efforts); moving links 17.0 kg,
           with the base 19.0 kg (Sawyer datasheet: 19 kg). Geoms are capsules between joint
           origins, so inertias follow from the masses. -->
      <body name="arm_l0" pos="0 0 0.2">
        <joint class="dhs_arm" name="arm_j0" range="-3.05 3.05" armature="0.5" damping="8"/>
        <geom class="dhs_arm" name="arm_l0_geom" fromto="0 0 0.03 0 0 0.237" size="0.075" mass="4.3"/>
        <geom class="dhs_arm" name="arm_l0_shoulder" fromto="0 0 0.237 0.081 0.05 0.237" size="0.07"
              mass="1.0"/>
        <body name="arm_l1" pos="0.081 0.05 0.237" euler="-1.5707963 1.5707963 0">
          <joint class="dhs_arm" name="arm_j1" range="-3.81 2.27" armature="0.5" damping="8"/>
          <geom class="dhs_arm" name="arm_l1_geom" fromto="0 0 0 0 -0.14 0.1425" size="0.065" mass="4.5"/>
          <body name="arm_l2" pos="0 -0.14 0.1425" euler="1.5707963 0 0">
            <joint class="dhs_arm" name="arm_j2" range="-3.04 3.04"/>
            <geom class="dhs_arm" name="arm_l2_geom" fromto="0 0 0 0 -0.042 0.26" size="0.055" mass="1.75"/>
            <body name="arm_l3" pos="0 -0.042 0.26" euler="-1.5707963 0 0">
              <joint class="dhs_arm" name="arm_j3" range="-3.04 3.04"/>
              <geom class="dhs_arm" name="arm_l3_geom" fromto="0 0 0 0 -0.125 -0.1265" size="0.05"
                    mass="2.5"/>
              <body name="arm_l4" pos="0 -0.125 -0.1265" euler="1.5707963 0 0">
                <joint class="dhs_arm" name="arm_j4" range="-2.98 2.98" armature="0.1" damping="1"/>
                <geom class="dhs_arm" name="arm_l4_geom" fromto="0 0 0 0 0.031 0.275" size="0.045"
                      mass="1.1"/>
                <body name="arm_l5" pos="0 0.031 0.275" euler="-1.5707963 0 0">
                  <joint class="dhs_arm" name="arm_j5" range="-2.98 2.98" armature="0.1" damping="1"/>
                  <geom class="dhs_arm" name="arm_l5_geom" fromto="0 0 0 0 -0.11 0.1053" size="0.04"
                        mass="1.55"/>
                  <body name="arm_l6" pos="0 -0.11 0.1053" euler="-1.5707963 -0.17453 3.1415927">
                    <joint class="dhs_arm" name="arm_j6" range="-4.71 4.71" armature="0.05" damping="0.5"/>
                    <geom class="dhs_arm" name="arm_l6_geom" type="cylinder" pos="0 0 0.012"
                          size="0.04 0.012" mass="0.3"/>
                    <!-- Flange frame (URDF right_hand): z out of the wrist. -->
                    <site name="flange_site" pos="0 0 0.0245" euler="0 0 1.5707963" size="0.005"
                          rgba="0 0 1 0.3" group="5"/>
                    <!-- Hand. Palm frame: z along the fingers (out of the wrist), x the palm
                         normal (fingers flex toward +x), y across the palm (thumb on -y). -->
                    <body name="palm" pos="0 0 0.0245" euler="0 0 1.5707963">
                      <geom class="dhs_hand" name="palm_mount" type="cylinder" pos="0 0 0.006"
                            size="0.035 0.006" mass="0.1"/>
                      <geom class="dhs_hand" name="palm_geom" type="box" pos="0 0 0.062"
                            size="0.018 0.052 0.05" mass="0.4"/>
                      <geom class="dhs_tip" name="palm_pad" type="box" pos="0.02 0 0.062"
                            size="0.003 0.045 0.042" mass="0.01"/>
                      <!-- End effector: centre of the palm's front (grasping) face. -->
                      <site name="palm_site" pos="0.023 0 0.062" size="0.008" rgba="0 1 0 0.5"/>

                      <!-- First finger (index, next to the thumb). -->
                      <body name="ff_knuckle" pos="0 -0.035 0.115">
                        <joint class="dhs_abduct" name="ff_j0" range="-0.44 0.44"/>
                        <geom class="dhs_hand" name="ff_knuckle_geom" fromto="0 0 0 0 0 0.02" size="0.012"
                              mass="0.07"/>
                        <body name="ff_proximal" pos="0 0 0.025">
                          <joint class="dhs_flex" name="ff_j1" range="-0.35 1.57"/>
                          <geom class="dhs_hand" name="ff_proximal_geom" fromto="0 0 0 0 0 0.045"
                                size="0.011" mass="0.07"/>
                          <body name="ff_middle" pos="0 0 0.045">
                            <joint class="dhs_flex" name="ff_j2" range="-0.17 1.75"/>
                            <geom class="dhs_hand" name="ff_middle_geom" fromto="0 0 0 0 0 0.035"
                                  size="0.010" mass="0.05"/>
                            <body name="ff_distal" pos="0 0 0.035">
                              <joint class="dhs_flex" name="ff_j3" range="-0.17 1.57"/>
                              <geom class="dhs_tip" name="ff_distal_geom" fromto="0 0 0 0 0 0.022"
                                    size="0.009" mass="0.03"/>
                              <site name="ff_tip_site" pos="0 0 0.031" size="0.004"/>
                            </body>
                          </body>
                        </body>
                      </body>

                      <!-- Middle finger. -->
                      <body name="mf_knuckle" pos="0 0 0.115">
                        <joint class="dhs_abduct" name="mf_j0" range="-0.44 0.44"/>
                        <geom class="dhs_hand" name="mf_knuckle_geom" fromto="0 0 0 0 0 0.02" size="0.012"
                              mass="0.07"/>
                        <body name="mf_proximal" pos="0 0 0.025">
                          <joint class="dhs_flex" name="mf_j1" range="-0.35 1.57"/>
                          <geom class="dhs_hand" name="mf_proximal_geom" fromto="0 0 0 0 0 0.045"
                                size="0.011" mass="0.07"/>
                          <body name="mf_middle" pos="0 0 0.045">
                            <joint class="dhs_flex" name="mf_j2" range="-0.17 1.75"/>
                            <geom class="dhs_hand" name="mf_middle_geom" fromto="0 0 0 0 0 0.035"
                                  size="0.010" mass="0.05"/>
                            <body name="mf_distal" pos="0 0 0.035">
                              <joint class="dhs_flex" name="mf_j3" range="-0.17 1.57"/>
                              <geom class="dhs_tip" name="mf_distal_geom" fromto="0 0 0 0 0 0.022"
                                    size="0.009" mass="0.03"/>
                              <site name="mf_tip_site" pos="0 0 0.031" size="0.004"/>
                            </body>
                          </body>
                        </body>
                      </body>

                      <!-- Ring finger. -->
                      <body name="rf_knuckle" pos="0 0.035 0.115">
                        <joint class="dhs_abduct" name="rf_j0" range="-0.44 0.44"/>
                        <geom class="dhs_hand" name="rf_knuckle_geom" fromto="0 0 0 0 0 0.02" size="0.012"
                              mass="0.07"/>
                        <body name="rf_proximal" pos="0 0 0.025">
                          <joint class="dhs_flex" name="rf_j1" range="-0.35 1.57"/>
                          <geom class="dhs_hand" name="rf_proximal_geom" fromto="0 0 0 0 0 0.045"
                                size="0.011" mass="0.07"/>
                          <body name="rf_middle" pos="0 0 0.045">
                            <joint class="dhs_flex" name="rf_j2" range="-0.17 1.75"/>
                            <geom class="dhs_hand" name="rf_middle_geom" fromto="0 0 0 0 0 0.035"
                                  size="0.010" mass="0.05"/>
                            <body name="rf_distal" pos="0 0 0.035">
                              <joint class="dhs_flex" name="rf_j3" range="-0.17 1.57"/>
                              <geom class="dhs_tip" name="rf_distal_geom" fromto="0 0 0 0 0 0.022"
                                    size="0.009" mass="0.03"/>
                              <site name="rf_tip_site" pos="0 0 0.031" size="0.004"/>
                            </body>
                          </body>
                        </body>
                      </body>

                      <!-- Thumb: on the -y edge of the palm, pointing sideways and toward the
                           fingertips (60 deg about x); th_j0 (opposition) turns it about the
                           palm's z axis toward the palm face (+x). -->
                      <body name="th_knuckle" pos="0 -0.054 0.03" euler="1.0471976 0 0">
                        <joint name="th_j0" class="dhs_hand" axis="0 0.8660254 0.5" range="-0.26 1.05"/>
                        <geom class="dhs_hand" name="th_knuckle_geom" fromto="0 0 0 0 0 0.02" size="0.012"
                              mass="0.07"/>
                        <body name="th_proximal" pos="0 0 0.025">
                          <joint class="dhs_flex" name="th_j1" range="-0.35 1.57"/>
                          <geom class="dhs_hand" name="th_proximal_geom" fromto="0 0 0 0 0 0.04"
                                size="0.011" mass="0.07"/>
                          <body name="th_middle" pos="0 0 0.04">
                            <joint class="dhs_flex" name="th_j2" range="-0.17 1.75"/>
                            <geom class="dhs_hand" name="th_middle_geom" fromto="0 0 0 0 0 0.035"
                                  size="0.010" mass="0.05"/>
                            <body name="th_distal" pos="0 0 0.035">
                              <joint class="dhs_flex" name="th_j3" range="-0.17 1.57"/>
                              <geom class="dhs_tip" name="th_distal_geom" fromto="0 0 0 0 0 0.022"
                                    size="0.009" mass="0.03"/>
                              <site name="th_tip_site" pos="0 0 0.031" size="0.004"/>
                            </body>
                          </body>
                        </body>
                      </body>
                    </body>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <!-- One torque motor per joint, YAML joint order, ctrlrange = +-torque_Nm, gear 1 (ctrl in N·m). -->
  <actuator>
    <motor class="dhs_arm" name="arm_j0" joint="arm_j0" ctrlrange="-80 80"/>
    <motor class="dhs_arm" name="arm_j1" joint="arm_j1" ctrlrange="-80 80"/>
    <motor class="dhs_arm" name="arm_j2" joint="arm_j2" ctrlrange="-40 40"/>
    <motor class="dhs_arm" name="arm_j3" joint="arm_j3" ctrlrange="-40 40"/>
    <motor class="dhs_arm" name="arm_j4" joint="arm_j4" ctrlrange="-9 9"/>
    <motor class="dhs_arm" name="arm_j5" joint="arm_j5" ctrlrange="-9 9"/>
    <motor class="dhs_arm" name="arm_j6" joint="arm_j6" ctrlrange="-9 9"/>
    <motor class="dhs_hand" name="ff_j0" joint="ff_j0" ctrlrange="-1 1"/>
    <motor class="dhs_hand" name="ff_j1" joint="ff_j1" ctrlrange="-1.5 1.5"/>
    <motor class="dhs_hand" name="ff_j2" joint="ff_j2" ctrlrange="-1.5 1.5"/>
    <motor class="dhs_hand" name="ff_j3" joint="ff_j3" ctrlrange="-1.5 1.5"/>
    <motor class="dhs_hand" name="mf_j0" joint="mf_j0" ctrlrange="-1 1"/>
    <motor class="dhs_hand" name="mf_j1" joint="mf_j1" ctrlrange="-1.5 1.5"/>
    <motor class="dhs_hand" name="mf_j2" joint="mf_j2" ctrlrange="-1.5 1.5"/>
    <motor class="dhs_hand" name="mf_j3" joint="mf_j3" ctrlrange="-1.5 1.5"/>
    <motor class="dhs_hand" name="rf_j0" joint="rf_j0" ctrlrange="-1 1"/>
    <motor class="dhs_hand" name="rf_j1" joint="rf_j1" ctrlrange="-1.5 1.5"/>
    <motor class="dhs_hand" name="rf_j2" joint="rf_j2" ctrlrange="-1.5 1.5"/>
    <motor class="dhs_hand" name="rf_j3" joint="rf_j3" ctrlrange="-1.5 1.5"/>
    <motor class="dhs_hand" name="th_j0" joint="th_j0" ctrlrange="-1 1"/>
    <motor class="dhs_hand" name="th_j1" joint="th_j1" ctrlrange="-1.5 1.5"/>
    <motor class="dhs_hand" name="th_j2" joint="th_j2" ctrlrange="-1.5 1.5"/>
    <motor class="dhs_hand" name="th_j3" joint="th_j3" ctrlrange="-1.5 1.5"/>
  </actuator>
</mujoco>
