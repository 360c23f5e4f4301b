<!--
  One-legged jumping robot (SPEC §1). Floating base = the torso (free joint "root").
  Joints, numbered as in the paper's findings (joint 3 = hip pitch, joint 5 = knee):
    j1 waist roll (x), j2 waist pitch (y), j3 hip pitch (flexion +), j4 hip roll (x),
    j5 knee (flexion +), j6 ankle pitch (dorsiflexion +).
  A squat that keeps the torso upright and the hip over the ankle is q = (0, 0, phi, 0, 2 phi, phi).
  Lengths (m): foot sole -> ankle 0.07, shank 0.45, thigh 0.45, hip -> waist 0.12,
  waist -> top of torso 0.70. Standing top height 1.79 m (see pipeline/robot.py for masses).
  Foot: a 0.28 x 0.20 m box (no ankle roll joint, so the foot's width is the lateral support
  the landing balances on; a 0.14 m wide foot lost most landings sideways).
  Torque limits (N m) are the motor gears; ctrl in [-1, 1] is the policy action.
-->
<mujoco model="onelegjump">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.002" integrator="implicitfast" gravity="0 0 -9.81"/>

  <default>
    <joint damping="1.0" armature="0.02" limited="true"/>
    <geom contype="2" conaffinity="1" condim="3" friction="1.0 0.02 0.001" rgba="0.75 0.6 0.45 1"/>
    <motor ctrlrange="-1 1" ctrllimited="true"/>
  </default>

  <visual>
    <global offwidth="640" offheight="480"/>
    <headlight ambient="0.4 0.4 0.4" diffuse="0.6 0.6 0.6"/>
  </visual>

  <asset>
    <texture name="grid" type="2d" builtin="checker" rgb1="0.22 0.25 0.3" rgb2="0.3 0.33 0.38" width="512" height="512"/>
    <material name="grid" texture="grid" texrepeat="8 8" reflectance="0.1"/>
    <texture name="sky" type="skybox" builtin="gradient" rgb1="0.55 0.7 0.9" rgb2="0.1 0.15 0.25" width="256" height="256"/>
  </asset>

  <worldbody>
    <light pos="0 0 6" dir="0 0 -1" directional="true"/>
    <geom name="floor" type="plane" size="0 0 0.1" material="grid" contype="1" conaffinity="2"/>
    <camera name="side" pos="0 -5.5 1.6" xyaxes="1 0 0 0 0.2 1" mode="fixed"/>

    <body name="torso" pos="0 0 1.09">
      <freejoint name="root"/>
      <geom name="torso" type="capsule" fromto="0 0 0.08 0 0 0.6" size="0.1" mass="18"/>
      <site name="top" pos="0 0 0.7" size="0.03" rgba="1 0.2 0.2 1"/>
      <site name="imu" pos="0 0 0.3" size="0.02"/>
      <body name="waist">
        <joint name="j1_waist_roll" axis="1 0 0" range="-0.5 0.5"/>
        <geom name="waist" type="sphere" size="0.07" mass="1"/>
        <body name="pelvis">
          <joint name="j2_waist_pitch" axis="0 1 0" range="-0.8 0.8"/>
          <geom name="pelvis" type="capsule" fromto="0 0 0 0 0 -0.1" size="0.08" mass="5"/>
          <body name="hip" pos="0 0 -0.12">
            <joint name="j3_hip_pitch" axis="0 -1 0" range="-0.6 2.2"/>
            <geom name="hip" type="sphere" size="0.06" mass="1"/>
            <body name="thigh">
              <joint name="j4_hip_roll" axis="1 0 0" range="-0.5 0.5"/>
              <geom name="thigh" type="capsule" fromto="0 0 0 0 0 -0.45" size="0.06" mass="7"/>
              <body name="shank" pos="0 0 -0.45">
                <joint name="j5_knee" axis="0 1 0" range="0 2.5"/>
                <geom name="shank" type="capsule" fromto="0 0 0 0 0 -0.45" size="0.05" mass="4"/>
                <body name="foot" pos="0 0 -0.45">
                  <joint name="j6_ankle_pitch" axis="0 -1 0" range="-0.9 1.0"/>
                  <geom name="foot" type="box" pos="0.04 0 -0.045" size="0.14 0.10 0.025" mass="1.5"/>
                  <site name="foot" pos="0.04 0 -0.07" size="0.02"/>
                  <site name="sole" type="box" pos="0.04 0 -0.045" size="0.145 0.105 0.03" rgba="0 0 0 0"/>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <actuator>
    <motor name="m1_waist_roll" joint="j1_waist_roll" gear="150"/>
    <motor name="m2_waist_pitch" joint="j2_waist_pitch" gear="250"/>
    <motor name="m3_hip_pitch" joint="j3_hip_pitch" gear="450"/>
    <motor name="m4_hip_roll" joint="j4_hip_roll" gear="250"/>
    <motor name="m5_knee" joint="j5_knee" gear="550"/>
    <motor name="m6_ankle_pitch" joint="j6_ankle_pitch" gear="250"/>
  </actuator>

  <sensor>
    <framepos name="foot_pos" objtype="site" objname="foot"/>
    <subtreecom name="com" body="torso"/>
    <touch name="foot_touch" site="sole"/>
    <framepos name="top_pos" objtype="site" objname="top"/>
    <subtreeangmom name="angmom" body="torso"/>
    <subtreelinvel name="comvel" body="torso"/>
  </sensor>
</mujoco>
