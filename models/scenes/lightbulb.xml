<!--
  Lightbulb scene (bulb + lamp family): the dhand_sawyer robot, the walled table arena, a free
  light bulb lying on the table and a lamp whose socket opens upward.
  Names the task code reads (docs/models.md):
    body object (free joint object_joint): the bulb; site object_site (glass centre, z = bulb axis
    toward the glass top); site object_base_site (end of the screw base);
    body lamp (static); site target_site (socket mouth, z up); site arena_site (arena interior).
-->
<mujoco model="lightbulb">
  <compiler angle="radian" eulerseq="XYZ" inertiafromgeom="true"/>
  <option timestep="0.001" integrator="Euler"/>
  <include file="../dhand_sawyer/robot.xml"/>
  <include file="arena.xml"/>

  <worldbody>
    <!-- Bulb: 0.03 m radius glass, 0.013 m radius screw base, 0.098 m overall, 0.05 kg. Starts
         lying on glass and base end (tilted 0.314 rad), its resting pose. -->
    <body name="object" pos="0.66 -0.12 0.03" euler="0 1.2566 0">
      <freejoint name="object_joint"/>
      <geom class="object" name="bulb_glass" type="sphere" size="0.03" mass="0.03"
            rgba="0.95 0.95 0.7 0.9"/>
      <geom class="object" name="bulb_base" type="capsule" fromto="0 0 -0.028 0 0 -0.055" size="0.013"
            mass="0.02" rgba="0.6 0.6 0.6 1"/>
      <site name="object_site" pos="0 0 0" size="0.01" rgba="1 0 0 0.5"/>
      <site name="object_base_site" pos="0 0 -0.068" size="0.006" rgba="1 0 0 0.5"/>
    </body>

    <!-- Lamp: 0.06 m base disc, post to 0.14 m, square socket cup (inner half-width 0.017 m, 0.035
         m deep: 4 mm clearance for the bulb base) opening upward. -->
    <body name="lamp" pos="0.85 0.25 0">
      <geom class="static" name="lamp_base" type="cylinder" pos="0 0 0.006" size="0.06 0.006"
            rgba="0.2 0.2 0.2 1"/>
      <geom class="static" name="lamp_post" type="cylinder" pos="0 0 0.073" size="0.012 0.067"
            rgba="0.2 0.2 0.2 1"/>
      <geom class="static" name="socket_bottom" type="box" pos="0 0 0.142" size="0.021 0.021 0.002"/>
      <geom class="static" name="socket_wall0" type="box" pos="0.019 0 0.1615" size="0.002 0.021 0.0175"/>
      <geom class="static" name="socket_wall1" type="box" pos="-0.019 0 0.1615" size="0.002 0.021 0.0175"/>
      <geom class="static" name="socket_wall2" type="box" pos="0 0.019 0.1615" size="0.017 0.002 0.0175"/>
      <geom class="static" name="socket_wall3" type="box" pos="0 -0.019 0.1615" size="0.017 0.002 0.0175"/>
      <site name="target_site" pos="0 0 0.179" size="0.008" rgba="0 0 1 0.3"/>
    </body>
    <camera name="scene_camera" mode="fixed" pos="0.55 -1.55 1.15" xyaxes="0.999 -0.032 0 0.017 0.530 0.848"/>
  </worldbody>
</mujoco>
