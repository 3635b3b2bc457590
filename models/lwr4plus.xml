<!--
  KUKA LWR4+ with its gripper tool, MJCF for MuJoCo 2.2.2: the twin of lwr4plus.urdf (sources and
  conventions are listed there; test/kinematics proves that both files agree on kinematics, masses,
  centres of mass, inertias and limits).

  No actuators: the emulator applies joint torques through qfrc_applied. Armature, damping and
  friction are zero so that mj_fullM and qfrc_bias equal the rigid-body M(q) and g(q) of the URDF.
  Geoms are visual only (contype = conaffinity = 0): the arm does not collide in the door scene.

  The door scene (components/lwr_sim/door_scene.cpp) embeds the body "base_link" of this file under
  its own worldbody, so everything that belongs to the arm lives inside that body, without defaults.
-->
<mujoco model="lwr4plus">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.0005"/>
  <worldbody>
    <body name="base_link" pos="0 0 0">
      <inertial pos="0 0 0.055" mass="1.2" fullinertia="0.0027 0.0027 0.0029 0 0 0"/>
      <geom type="cylinder" size="0.07 0.055" pos="0 0 0.055" rgba="0.9 0.5 0.1 1" contype="0" conaffinity="0" group="1"/>
      <body name="link1" pos="0 0 0.11">
        <joint name="a1" type="hinge" axis="0 0 1" range="-2.9670597 2.9670597"/>
        <inertial pos="0 -0.010 0.125" mass="2.3" fullinertia="0.0130 0.0127 0.0044 0 0 0.0004"/>
        <geom type="capsule" size="0.06" fromto="0 0 0 0 0 0.2005" rgba="0.9 0.5 0.1 1" contype="0" conaffinity="0" group="1"/>
        <body name="link2" pos="0 0 0.2005">
          <joint name="a2" type="hinge" axis="0 1 0" range="-2.0943951 2.0943951"/>
          <inertial pos="0 0.012 0.075" mass="2.3" fullinertia="0.0122 0.0119 0.0042 0 0 -0.0005"/>
          <geom type="capsule" size="0.06" fromto="0 0 0 0 0 0.20" rgba="0.9 0.5 0.1 1" contype="0" conaffinity="0" group="1"/>
          <body name="link3" pos="0 0 0.20">
            <joint name="a3" type="hinge" axis="0 0 1" range="-2.9670597 2.9670597"/>
            <inertial pos="0 0.010 0.125" mass="2.3" fullinertia="0.0130 0.0127 0.0044 0 0 0.0004"/>
            <geom type="capsule" size="0.06" fromto="0 0 0 0 0 0.20" rgba="0.9 0.5 0.1 1" contype="0" conaffinity="0" group="1"/>
            <body name="link4" pos="0 0 0.20">
              <joint name="a4" type="hinge" axis="0 -1 0" range="-2.0943951 2.0943951"/>
              <inertial pos="0 -0.012 0.075" mass="2.3" fullinertia="0.0122 0.0119 0.0042 0 0 -0.0005"/>
              <geom type="capsule" size="0.06" fromto="0 0 0 0 0 0.19" rgba="0.9 0.5 0.1 1" contype="0" conaffinity="0" group="1"/>
              <body name="link5" pos="0 0 0.19">
                <joint name="a5" type="hinge" axis="0 0 1" range="-2.9670597 2.9670597"/>
                <inertial pos="0 0.008 0.120" mass="1.6" fullinertia="0.0080 0.0077 0.0028 0 0 0.0003"/>
                <geom type="capsule" size="0.055" fromto="0 0 0 0 0 0.20" rgba="0.9 0.5 0.1 1" contype="0" conaffinity="0" group="1"/>
                <body name="link6" pos="0 0 0.20">
                  <joint name="a6" type="hinge" axis="0 1 0" range="-2.0943951 2.0943951"/>
                  <inertial pos="0 0.004 0.012" mass="1.5" fullinertia="0.0036 0.0035 0.0030 0 0 0.0001"/>
                  <geom type="cylinder" size="0.05 0.039" pos="0 0 0.039" rgba="0.9 0.5 0.1 1" contype="0" conaffinity="0" group="1"/>
                  <body name="flange" pos="0 0 0.078">
                    <joint name="a7" type="hinge" axis="0 0 1" range="-2.9670597 2.9670597"/>
                    <inertial pos="0 0 -0.008" mass="0.11" fullinertia="0.000046 0.000046 0.000088 0 0 0"/>
                    <geom type="cylinder" size="0.04 0.008" pos="0 0 -0.008" rgba="0.3 0.3 0.3 1" contype="0" conaffinity="0" group="1"/>
                    <site name="flange" pos="0 0 0" size="0.01"/>
                    <body name="tool" pos="0 0 0">
                      <inertial pos="0 0 0.05" mass="0.3" fullinertia="0.00032 0.00032 0.00014 0 0 0"/>
                      <geom type="cylinder" size="0.03 0.05" pos="0 0 0.05" rgba="0.2 0.2 0.2 1" contype="0" conaffinity="0" group="1"/>
                      <!-- task frame E: z axis back towards the flange, the pulling direction -->
                      <site name="tcp" pos="0 0 0.10" quat="0 1 0 0" size="0.01"/>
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
</mujoco>
