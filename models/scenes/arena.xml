<!--
  Table arena shared by the hand-arm scenes (included by valve.xml, pipe.xml, lightbulb.xml,
  basketball.xml). World frame = arm base frame (models/dhand_sawyer/robot.xml): the table top is
  z = 0. The walls enclose the part of the table inside the arm's end-effector workspace
  (config/robots/dhand_sawyer.yaml: x 0.40..0.95, y -0.40..0.40), so a dropped object always stays
  reachable: that is what makes reset-free training possible.
    arena interior: x 0.35..1.00, y -0.45..0.45, walls 0.12 m high, 0.02 m thick.
  site arena_site: box whose centre and half sizes are the interior (floor to wall top).
  Also defines the default classes the scenes use: static (environment), object, object_mark.
-->
<mujoco model="arena">
  <compiler angle="radian" eulerseq="XYZ" inertiafromgeom="true"/>
  <default>
    <default class="static">
      <!-- Contact bit 1 (environment); conaffinity 0: static geoms never test each other. -->
      <geom contype="1" conaffinity="0" condim="3" friction="0.8 0.005 0.0001" rgba="0.55 0.45 0.35 1"/>
    </default>
    <default class="object">
      <!-- Contact bit 8 (objects): touch environment, arm, hand and each other. -->
      <geom contype="8" conaffinity="15" condim="4" friction="0.9 0.01 0.0002" rgba="0.9 0.55 0.1 1"/>
    </default>
    <default class="object_mark">
      <geom contype="0" conaffinity="0" mass="0" rgba="0.1 0.1 0.9 1"/>
    </default>
  </default>

  <asset>
    <texture name="grid" type="2d" builtin="checker" rgb1="0.3 0.35 0.4" rgb2="0.25 0.3 0.35"
             width="256" height="256"/>
    <material name="grid" texture="grid" texrepeat="8 8" reflectance="0.1"/>
  </asset>

  <worldbody>
    <light name="top_light" pos="0.6 0 2.0" dir="0 0 -1" directional="true" diffuse="0.7 0.7 0.7"/>
    <geom class="static" name="floor" type="plane" pos="0 0 -0.75" size="3 3 0.1" material="grid"/>
    <!-- Table: top at z = 0, 1.4 x 1.2 m, 0.05 m thick. -->
    <geom class="static" name="table" type="box" pos="0.4 0 -0.025" size="0.7 0.6 0.025"
          rgba="0.75 0.7 0.6 1"/>
    <geom class="static" name="wall_back" type="box" pos="0.34 0 0.06" size="0.01 0.47 0.06"/>
    <geom class="static" name="wall_front" type="box" pos="1.01 0 0.06" size="0.01 0.47 0.06"/>
    <geom class="static" name="wall_left" type="box" pos="0.675 0.46 0.06" size="0.325 0.01 0.06"/>
    <geom class="static" name="wall_right" type="box" pos="0.675 -0.46 0.06" size="0.325 0.01 0.06"/>
    <site name="arena_site" type="box" pos="0.675 0 0.06" size="0.325 0.45 0.06" rgba="0 1 0 0.1"
          group="4"/>
  </worldbody>
</mujoco>
