<!--
  Valve scene (in-hand reorientation family): the dhand_sawyer robot, a walled table arena and a
  free 3-pronged valve. Names the task code reads (docs/models.md):
    body object (free joint object_joint), site object_site (valve hub centre, z = valve axis),
    site target_site (goal position on the table), site arena_site (box = arena interior).
-->
<mujoco model="valve">
  <compiler angle="radian" eulerseq="XYZ" inertiafromgeom="true"/>
  <option timestep="0.001" integrator="Euler"/>
  <include file="../dhand_sawyer/robot.xml"/>
  <include file="arena.xml"/>

  <worldbody>
    <!-- 3-pronged valve (D'Claw-style): hub 0.03 m radius, three prongs 120 deg apart reaching
         0.112 m from the axis (diameter ~0.22 m); ABS-like, 0.16 kg. Rests flat on its prongs (a
         tripod: a stable contact; a cylinder on a box gets a single contact point and rocks). -->
    <body name="object" pos="0.68 -0.12 0.0145">
      <freejoint name="object_joint"/>
      <geom class="object" name="valve_hub" type="cylinder" size="0.03 0.012" mass="0.07"/>
      <geom class="object" name="valve_prong0" type="capsule" fromto="0.03 0 -0.002 0.1 0 -0.002"
            size="0.012" mass="0.03"/>
      <geom class="object" name="valve_prong1" type="capsule" fromto="-0.015 0.026 -0.002 -0.05 0.0866 -0.002"
            size="0.012" mass="0.03"/>
      <geom class="object" name="valve_prong2" type="capsule" fromto="-0.015 -0.026 -0.002 -0.05 -0.0866 -0.002"
            size="0.012" mass="0.03"/>
      <!-- Marks prong 0 so the valve's angle about its axis is visible in renders. -->
      <geom class="object_mark" name="valve_mark" type="sphere" pos="0.1 0 0.01" size="0.006"/>
      <site name="object_site" pos="0 0 0" size="0.01" rgba="1 0 0 0.5"/>
    </body>
    <site name="target_site" pos="0.65 0.1 0.0145" size="0.01" rgba="0 0 1 0.3" group="4"/>
    <camera name="scene_camera" mode="fixed" pos="0.55 -1.55 1.15" xyaxes="0.999 -0.032 0 0.017 0.530 0.848"/>
  </worldbody>
</mujoco>
