<!-- Walker2d for orthorl, written for this project from the published figures of Gymnasium's
     Walker2d-v4 model: the hopper's torso with two legs of thigh, leg and foot capsules (radii
     0.05, 0.04, 0.06, density 1000; feet 0.2 m long, forward of the ankle), hinge ranges -150..0
     and -45..45 degrees, armature 0.01 and damping 0.1, motor gear 100, friction 0.9 (the left
     foot 1.9, as in v4), timestep 0.002 with RK4. Body positions are relative to the parent; the
     joints sit at the bodies' origins, at the same world heights as in the published model.
     rootz's reference is 1.25, so qpos[1] is the torso's height. qpos = [rootx, rootz, rooty,
     thigh, leg, foot, thigh_left, leg_left, foot_left]; ctrl in [-1, 1]^6. -->
<mujoco model="walker2d">
  <compiler angle="degree" inertiafromgeom="true"/>
  <option integrator="RK4" timestep="0.002"/>
  <default>
    <joint limited="true" armature="0.01" damping=".1"/>
    <geom type="capsule" contype="1" conaffinity="0" condim="3" density="1000"
          friction=".7 .1 .1" rgba="0.8 0.6 0.4 1"/>
    <motor ctrllimited="true" ctrlrange="-1 1"/>
  </default>
  <worldbody>
    <light pos="0 0 1.3" dir="0 0 -1" directional="true" diffuse=".8 .8 .8"/>
    <geom name="floor" type="plane" pos="0 0 0" size="40 40 40" conaffinity="1" condim="3"
          rgba=".4 .5 .4 1"/>
    <body name="torso" pos="0 0 1.25">
      <!-- The planar root: free x and z, pitch about y; no limit, armature or damping. -->
      <joint name="rootx" type="slide" axis="1 0 0" limited="false" armature="0" damping="0"
             stiffness="0"/>
      <joint name="rootz" type="slide" axis="0 0 1" ref="1.25" limited="false" armature="0"
             damping="0" stiffness="0"/>
      <joint name="rooty" type="hinge" axis="0 1 0" limited="false" armature="0" damping="0"
             stiffness="0"/>
      <geom name="torso_geom" fromto="0 0 .2 0 0 -.2" size="0.05" friction="0.9"/>
      <!-- Right leg. -->
      <body name="thigh" pos="0 0 -.2">
        <joint name="thigh_joint" type="hinge" axis="0 -1 0" range="-150 0"/>
        <geom name="thigh_geom" fromto="0 0 0 0 0 -.45" size="0.05" friction="0.9"/>
        <body name="leg" pos="0 0 -.45">
          <joint name="leg_joint" type="hinge" axis="0 -1 0" range="-150 0"/>
          <geom name="leg_geom" fromto="0 0 0 0 0 -.5" size="0.04" friction="0.9"/>
          <body name="foot" pos="0 0 -.5">
            <joint name="foot_joint" type="hinge" axis="0 -1 0" range="-45 45"/>
            <geom name="foot_geom" fromto="0 0 0 .2 0 0" size="0.06" friction="0.9"/>
          </body>
        </body>
      </body>
      <!-- Left leg. -->
      <body name="thigh_left" pos="0 0 -.2">
        <joint name="thigh_left_joint" type="hinge" axis="0 -1 0" range="-150 0"/>
        <geom name="thigh_left_geom" fromto="0 0 0 0 0 -.45" size="0.05" friction="0.9"
              rgba=".7 .3 .6 1"/>
        <body name="leg_left" pos="0 0 -.45">
          <joint name="leg_left_joint" type="hinge" axis="0 -1 0" range="-150 0"/>
          <geom name="leg_left_geom" fromto="0 0 0 0 0 -.5" size="0.04" friction="0.9"
                rgba=".7 .3 .6 1"/>
          <body name="foot_left" pos="0 0 -.5">
            <joint name="foot_left_joint" type="hinge" axis="0 -1 0" range="-45 45"/>
            <geom name="foot_left_geom" fromto="0 0 0 .2 0 0" size="0.06" friction="1.9"
                  rgba=".7 .3 .6 1"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="thigh_joint" joint="thigh_joint" gear="100"/>
    <motor name="leg_joint" joint="leg_joint" gear="100"/>
    <motor name="foot_joint" joint="foot_joint" gear="100"/>
    <motor name="thigh_left_joint" joint="thigh_left_joint" gear="100"/>
    <motor name="leg_left_joint" joint="leg_left_joint" gear="100"/>
    <motor name="foot_left_joint" joint="foot_left_joint" gear="100"/>
  </actuator>
</mujoco>
