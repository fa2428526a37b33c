<!-- Reacher for orthorl, written for this project from the published figures of Gymnasium's
     Reacher-v4 model: a two-link arm in the horizontal plane reaching for a target. Each link
     is 0.1 long (a capsule of radius 0.01; masses from the geoms at the default density), the
     fingertip a sphere of radius 0.01 placed 0.11 along the second link, the arm 0.01 above the
     floor. Both hinges have armature 1 and damping 1; the shoulder turns freely, the elbow
     within -3 and 3 rad; each is driven by a motor of gear 200 with ctrl in [-1, 1]. The
     target is a sphere of radius 0.009 on two unactuated slide joints (no armature, damping or
     stiffness) within -0.27 and 0.27, at rest at (0.1, -0.1). Nothing collides; the arena's
     walls are drawn only. Timestep 0.01 with RK4. Angles in radians; body positions are
     relative to the parent body. qpos = [joint0, joint1, target_x, target_y]; ctrl in
     [-1, 1]^2. The constraint and contact buffers are sized to the model (at most three
     limit rows, no contacts; a full buffer would be a counted instability): MuJoCo 2.2's
     defaults would make mj_resetData clear 3 MB at every reset. -->
<mujoco model="reacher">
  <compiler angle="radian" inertiafromgeom="true"/>
  <option timestep="0.01" gravity="0 0 -9.81" integrator="RK4"/>
  <size njmax="50" nconmax="10"/>
  <default>
    <joint type="hinge" axis="0 0 1" limited="true" armature="1" damping="1"/>
    <geom contype="0" conaffinity="0" friction="1 .1 .1" rgba=".7 .7 0 1"/>
    <motor ctrllimited="true" ctrlrange="-1 1" gear="200"/>
  </default>
  <worldbody>
    <light pos="0 0 1" dir="0 0 -1" directional="true" diffuse=".8 .8 .8"/>
    <!-- The floor, the arena's four walls at +-0.3 and the arm's base: drawn, massless. -->
    <geom name="ground" type="plane" size="1 1 10" rgba=".9 .9 .9 1"/>
    <geom name="sideS" type="capsule" fromto="-.3 -.3 .01 .3 -.3 .01" size=".02"
          rgba=".9 .4 .6 1"/>
    <geom name="sideE" type="capsule" fromto=".3 -.3 .01 .3 .3 .01" size=".02"
          rgba=".9 .4 .6 1"/>
    <geom name="sideN" type="capsule" fromto="-.3 .3 .01 .3 .3 .01" size=".02"
          rgba=".9 .4 .6 1"/>
    <geom name="sideW" type="capsule" fromto="-.3 -.3 .01 -.3 .3 .01" size=".02"
          rgba=".9 .4 .6 1"/>
    <geom name="root" type="cylinder" fromto="0 0 0 0 0 .02" size=".011" rgba=".9 .4 .6 1"/>
    <!-- The arm: shoulder, first link, elbow, second link, fingertip. -->
    <body name="body0" pos="0 0 .01">
      <joint name="joint0" limited="false"/>
      <geom name="link0" type="capsule" fromto="0 0 0 .1 0 0" size=".01" rgba="0 .4 .6 1"/>
      <body name="body1" pos=".1 0 0">
        <joint name="joint1" range="-3 3"/>
        <geom name="link1" type="capsule" fromto="0 0 0 .1 0 0" size=".01" rgba="0 .4 .6 1"/>
        <body name="fingertip" pos=".11 0 0">
          <geom name="fingertip" type="sphere" size=".01" rgba="0 .8 .6 1"/>
        </body>
      </body>
    </body>
    <!-- The target: qpos[2:4] is its position in the plane (ref = its rest position). -->
    <body name="target" pos=".1 -.1 .01">
      <joint name="target_x" type="slide" axis="1 0 0" range="-.27 .27" ref=".1" armature="0"
             damping="0" stiffness="0"/>
      <joint name="target_y" type="slide" axis="0 1 0" range="-.27 .27" ref="-.1" armature="0"
             damping="0" stiffness="0"/>
      <geom name="target" type="sphere" size=".009" rgba=".9 .2 .2 1"/>
    </body>
  </worldbody>
  <actuator>
    <motor name="joint0" joint="joint0"/>
    <motor name="joint1" joint="joint1"/>
  </actuator>
</mujoco>
