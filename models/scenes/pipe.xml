<!--
  Pipe scene (insertion family): the dhand_sawyer robot, the walled table arena, a free pipe and a
  hose fitting mounted on a board above the arena's front wall, opening toward the robot (-x).
  Names the task code reads (docs/models.md):
    body object (free joint object_joint): the pipe; site object_site (pipe centre, x = pipe axis);
    site object_tip_site (the +x end that goes into the fitting);
    body hose_fitting (static); site target_site (fitting mouth, z axis = insertion direction +x);
    site arena_site (box = arena interior).
-->
<mujoco model="pipe">
  <compiler angle="radian" eulerseq="XYZ" inertiafromgeom="true"/>
  <option timestep="0.001" integrator="Euler"/>
  <include file="../dhand_sawyer/robot.xml"/>
  <include file="arena.xml"/>

  <worldbody>
    <!-- Pipe: 0.24 m long overall (capsule, 0.02 m radius), 0.15 kg (PVC-like). -->
    <body name="object" pos="0.65 -0.15 0.02">
      <freejoint name="object_joint"/>
      <geom class="object" name="pipe_geom" type="capsule" fromto="-0.1 0 0 0.1 0 0" size="0.02"
            mass="0.15" rgba="0.85 0.85 0.8 1"/>
      <geom class="object_mark" name="pipe_tip_mark" type="sphere" pos="0.105 0 0" size="0.018"/>
      <site name="object_site" pos="0 0 0" size="0.01" rgba="1 0 0 0.5"/>
      <site name="object_tip_site" pos="0.12 0 0" size="0.006" rgba="1 0 0 0.5"/>
    </body>

    <!-- Hose fitting: a 0.06 m square tube (inner half-width 0.028 m: 8 mm radial clearance
         for the pipe), axis along x at y 0.2 m, z 0.2 m, on a board standing on the front wall. -->
    <body name="hose_fitting" pos="0.97 0.2 0.2">
      <geom class="static" name="fitting_board" type="box" pos="0.04 0 0.04" size="0.01 0.1 0.12"/>
      <geom class="static" name="fitting_top" type="box" pos="0 0 0.032" size="0.03 0.036 0.004"
            rgba="0.3 0.6 0.3 1"/>
      <geom class="static" name="fitting_bottom" type="box" pos="0 0 -0.032" size="0.03 0.036 0.004"
            rgba="0.3 0.6 0.3 1"/>
      <geom class="static" name="fitting_left" type="box" pos="0 0.032 0" size="0.03 0.004 0.028"
            rgba="0.3 0.6 0.3 1"/>
      <geom class="static" name="fitting_right" type="box" pos="0 -0.032 0" size="0.03 0.004 0.028"
            rgba="0.3 0.6 0.3 1"/>
      <site name="target_site" pos="-0.03 0 0" euler="0 1.5707963 0" size="0.008" rgba="0 0 1 0.3"/>
    </body>
    <camera name="scene_camera" mode="fixed" pos="0.55 -1.55 1.15" xyaxes="0.999 -0.032 0 0.017 0.530 0.848"/>
  </worldbody>
</mujoco>
