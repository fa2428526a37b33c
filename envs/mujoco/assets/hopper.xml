<!-- Hopper for orthorl, written for this project from the published figures of Gymnasium's
     Hopper-v4 model (the one-legged hopper of Erez, Tassa and Todorov 2011): a torso standing
     1.05 to 1.45 m high, thigh, leg and foot capsules of radii 0.05, 0.04 and 0.06 (density 1000),
     hinge ranges -150..0 and -45..45 degrees, armature and damping 1, motor gear 200, timestep
     0.002 with RK4. Body positions are relative to the parent; the joints sit at the bodies'
     origins, at the same world heights as in the published model. rootz's reference is 1.25, so
     qpos[1] is the torso's height. qpos = [rootx, rootz, rooty, thigh, leg, foot];
     ctrl in [-1, 1]^3. -->
<mujoco model="hopper">
  <compiler angle="degree" inertiafromgeom="true"/>
  <option integrator="RK4" timestep="0.002"/>
  <default>
    <joint limited="true" armature="1" damping="1"/>
    <geom type="capsule" contype="1" conaffinity="0" condim="1" margin="0.001"
          friction="0.8 .1 .1" solimp=".8 .8 .01" solref=".02 1" rgba="0.8 0.6 0.4 1"/>
    <motor ctrllimited="true" ctrlrange="-1 1"/>
  </default>
  <worldbody>
    <light pos="0 0 1.3" dir="0 0 -1" directional="true" diffuse=".8 .8 .8"/>
    <geom name="floor" type="plane" pos="0 0 0" size="20 20 .125" conaffinity="1" condim="3"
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
      <body name="thigh" pos="0 0 -.2">
        <joint name="thigh_joint" type="hinge" axis="0 -1 0" range="-150 0"/>
        <geom name="thigh_geom" fromto="0 0 0 0 0 -.45" size="0.05"/>
        <body name="leg" pos="0 0 -.45">
          <joint name="leg_joint" type="hinge" axis="0 -1 0" range="-150 0"/>
          <geom name="leg_geom" fromto="0 0 0 0 0 -.5" size="0.04"/>
          <body name="foot" pos="0 0 -.5">
            <joint name="foot_joint" type="hinge" axis="0 -1 0" range="-45 45"/>
            <geom name="foot_geom" fromto="-.13 0 0 .26 0 0" size="0.06" friction="2.0"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="thigh_joint" joint="thigh_joint" gear="200"/>
    <motor name="leg_joint" joint="leg_joint" gear="200"/>
    <motor name="foot_joint" joint="foot_joint" gear="200"/>
  </actuator>
</mujoco>
