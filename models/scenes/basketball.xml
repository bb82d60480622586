<!--
  Basketball scene (ball + hoop family): the dhand_sawyer robot, the walled table arena, a free
  ball and a hoop on a post inside the arena (rim 0.35 m above the table).
  Names the task code reads (docs/models.md):
    body object (free joint object_joint): the ball; site object_site (ball centre);
    body hoop (static); site target_site (rim centre); site arena_site (arena interior).
-->
<mujoco model="basketball">
  <compiler angle="radian" eulerseq="XYZ" inertiafromgeom="true"/>
  <option timestep="0.001" integrator="Euler"/>
  <include file="../dhand_sawyer/robot.xml"/>
  <include file="arena.xml"/>

  <worldbody>
    <!-- Ball: 0.045 m radius foam ball, 0.06 kg (fits the hand; the rim's clear radius is 0.077 m). -->
    <body name="object" pos="0.66 -0.15 0.045">
      <freejoint name="object_joint"/>
      <geom class="object" name="ball_geom" type="sphere" size="0.045" mass="0.06"
            rgba="0.9 0.45 0.1 1"/>
      <site name="object_site" pos="0 0 0" size="0.01" rgba="1 0 0 0.5"/>
    </body>

    <!-- Hoop: post at x 0.95 m, backboard, and an octagonal rim (circumradius 0.09 m, 6 mm tube)
         centred at (0.80, 0.25, 0.35). -->
    <body name="hoop" pos="0 0 0">
      <geom class="static" name="hoop_post" type="cylinder" pos="0.95 0.25 0.25" size="0.015 0.25"
            rgba="0.3 0.3 0.3 1"/>
      <geom class="static" name="hoop_backboard" type="box" pos="0.905 0.25 0.40"
            size="0.005 0.12 0.09"
            rgba="0.95 0.95 0.95 1"/>
      <geom class="static" name="hoop_bracket" type="box" pos="0.8935 0.25 0.35"
            size="0.0115 0.02 0.005"
            rgba="0.9 0.3 0.1 1"/>
      <geom class="static" name="hoop_rim0" type="capsule"
            fromto="0.8831 0.2844 0.35 0.8344 0.3331 0.35" size="0.006" rgba="0.9 0.3 0.1 1"/>
      <geom class="static" name="hoop_rim1" type="capsule"
            fromto="0.8344 0.3331 0.35 0.7656 0.3331 0.35" size="0.006" rgba="0.9 0.3 0.1 1"/>
      <geom class="static" name="hoop_rim2" type="capsule"
            fromto="0.7656 0.3331 0.35 0.7169 0.2844 0.35" size="0.006" rgba="0.9 0.3 0.1 1"/>
      <geom class="static" name="hoop_rim3" type="capsule"
            fromto="0.7169 0.2844 0.35 0.7169 0.2156 0.35" size="0.006" rgba="0.9 0.3 0.1 1"/>
      <geom class="static" name="hoop_rim4" type="capsule"
            fromto="0.7169 0.2156 0.35 0.7656 0.1669 0.35" size="0.006" rgba="0.9 0.3 0.1 1"/>
      <geom class="static" name="hoop_rim5" type="capsule"
            fromto="0.7656 0.1669 0.35 0.8344 0.1669 0.35" size="0.006" rgba="0.9 0.3 0.1 1"/>
      <geom class="static" name="hoop_rim6" type="capsule"
            fromto="0.8344 0.1669 0.35 0.8831 0.2156 0.35" size="0.006" rgba="0.9 0.3 0.1 1"/>
      <geom class="static" name="hoop_rim7" type="capsule"
            fromto="0.8831 0.2156 0.35 0.8831 0.2844 0.35" size="0.006" rgba="0.9 0.3 0.1 1"/>
      <site name="target_site" pos="0.80 0.25 0.35" size="0.01" rgba="0 0 1 0.3"/>
    </body>
    <camera name="scene_camera" mode="fixed" pos="0.55 -1.55 1.15" xyaxes="0.999 -0.032 0 0.017 0.530 0.848"/>
  </worldbody>
</mujoco>
