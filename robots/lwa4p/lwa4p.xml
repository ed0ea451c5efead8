<!-- A 6-DoF Schunk LWA4p-class arm written for maintbot from the kinematic facts in DESIGN.md
     (public LWA4p URDF): joint 1 at z = 0.11 m about z; joint 2 rotated +90 deg about x; 0.350 m
     upper arm; joint 4 rotated -90 deg about x; 0.305 m forearm with a 0.0053 m offset; joint 5
     rotated +90 deg about x (the wrist pitch, perpendicular to the forearm roll); joint 6 rotated
     -90 deg about x. At q = 0 the arm points straight up.

     Conventions used by sim/ (sim/arm_kinematics.hpp; any arm file, N = 6..8 joints): the arm
     joints are named j1..jN in chain order, move bodies link1..linkN and are driven by motor
     actuators a1..aN (torque, the PI-PI cascade is computed in C++ at 1 kHz); the wrist F/T sensor
     is the force/torque pair "ft_force"/"ft_torque" on site "ft" of body "flange" (its reading is
     the load of everything beyond the sensor, welded tools included); tools weld to body "flange"
     (its face "flange_site" 0.02 m above its origin); the eye-in-hand camera is "wrist_camera" on
     body linkN. Velocity limits (2 rad/s) are enforced by the cascade; MJCF has no field for them,
     so they are the numeric "maintbot_velocity_limits". The numeric "maintbot_home_seed" is where
     the IK for the home configuration starts. Armature models the reflected rotor inertia of the
     geared drives.
     Arm geoms use contype 2 / conaffinity 1: they touch the cell (contype 1) but not each other. -->
<mujoco model="lwa4p">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.001" gravity="0 0 -9.81"/>

  <default>
    <default class="lwa4p">
      <joint type="hinge" axis="0 0 1" damping="0.5"/>
      <geom contype="2" conaffinity="1" rgba="0.55 0.57 0.6 1" group="1"/>
      <motor/>
    </default>
  </default>

  <custom>
    <numeric name="maintbot_velocity_limits" data="2 2 2 2 2 2"/>
    <numeric name="maintbot_home_seed" data="0 -0.437 -0.993 0 -1.712 0"/>
  </custom>

  <worldbody>
    <body name="lwa4p_base" childclass="lwa4p">
      <geom name="base_geom" type="cylinder" size="0.07 0.05" pos="0 0 0.05" rgba="0.2 0.2 0.22 1"
            contype="0" conaffinity="0"/>
      <body name="link1" pos="0 0 0.11">
        <joint name="j1" range="-6.2832 6.2832" armature="0.3"/>
        <inertial pos="0 0 0.02" mass="0.29" diaginertia="0.0012 0.0012 0.0008"/>
        <geom name="link1_geom" type="cylinder" size="0.06 0.045" pos="0 0 0.02"
              contype="0" conaffinity="0"/>
        <body name="link2" euler="1.5707963267948966 0 0">
          <joint name="j2" range="-2.094 2.094" armature="0.3"/>
          <inertial pos="0 0.175 0" mass="1.68" diaginertia="0.0190 0.0020 0.0190"/>
          <geom name="link2_geom" type="capsule" size="0.05" fromto="0 0.05 0 0 0.30 0"/>
          <body name="link3" pos="0 0.350 0">
            <joint name="j3" range="-6.2832 6.2832" armature="0.15"/>
            <inertial pos="0 0.06 0" mass="2.1" diaginertia="0.0060 0.0030 0.0060"/>
            <geom name="link3_geom" type="cylinder" size="0.055 0.06" pos="0 0 0"/>
            <body name="link4" euler="-1.5707963267948966 0 0">
              <joint name="j4" range="-2.094 2.094" armature="0.15"/>
              <inertial pos="0 0 0.15" mass="1.68" diaginertia="0.0140 0.0140 0.0015"/>
              <geom name="link4_geom" type="capsule" size="0.045" fromto="0 0 0.07 0 0 0.24"/>
              <body name="link5" pos="0 0.0053 0.305" euler="1.5707963267948966 0 0">
                <joint name="j5" range="-6.2832 6.2832" armature="0.05"/>
                <inertial pos="0 0 0" mass="0.81" diaginertia="0.0012 0.0012 0.0009"/>
                <geom name="link5_geom" type="cylinder" size="0.045 0.05" pos="0 0 0"/>
                <body name="link6" euler="-1.5707963267948966 0 0">
                  <joint name="j6" range="-2.094 2.094" armature="0.05"/>
                  <inertial pos="0 0 0.05" mass="0.82" diaginertia="0.0012 0.0012 0.0006"/>
                  <geom name="link6_geom" type="cylinder" size="0.04 0.03" pos="0 0 0.055"/>
                  <camera name="wrist_camera" pos="0.075 0 0.06" xyaxes="0 1 0 1 0 0" fovy="45"/>
                  <geom name="camera_geom" type="box" size="0.015 0.03 0.012" pos="0.075 0 0.05"
                        rgba="0.1 0.1 0.1 1"/>
                  <body name="flange" pos="0 0 0.095">
                    <inertial pos="0 0 0.01" mass="0.15" diaginertia="0.0001 0.0001 0.0001"/>
                    <geom name="flange_geom" type="cylinder" size="0.035 0.01" pos="0 0 0.01"
                          rgba="0.3 0.3 0.35 1"/>
                    <site name="ft" pos="0 0 0"/>
                    <site name="flange_site" pos="0 0 0.02"/>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <actuator>
    <motor name="a1" joint="j1" ctrlrange="-370 370" class="lwa4p"/>
    <motor name="a2" joint="j2" ctrlrange="-370 370" class="lwa4p"/>
    <motor name="a3" joint="j3" ctrlrange="-176 176" class="lwa4p"/>
    <motor name="a4" joint="j4" ctrlrange="-176 176" class="lwa4p"/>
    <motor name="a5" joint="j5" ctrlrange="-41.6 41.6" class="lwa4p"/>
    <motor name="a6" joint="j6" ctrlrange="-20.1 20.1" class="lwa4p"/>
  </actuator>

  <sensor>
    <force name="ft_force" site="ft"/>
    <torque name="ft_torque" site="ft"/>
  </sensor>
</mujoco>
