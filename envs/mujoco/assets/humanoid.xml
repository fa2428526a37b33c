<!-- Humanoid for orthorl, written for this project from the published figures of Gymnasium's
     Humanoid-v4 model (Tassa, Erez and Todorov's humanoid, 13 bodies and 17 motors): a torso on
     a free joint 1.4 m above the floor with a head and an upper waist, a lower waist (abdomen z
     and y) and a pelvis (abdomen x), two legs of thigh (hip x, z, y), shin (knee) and a jointless
     foot sphere, and two arms of upper arm (two shoulder hinges) and lower arm (elbow) with a
     hand sphere. Capsule and sphere radii, link lengths, joint axes, ranges, stiffness, damping
     and armature, motor gears (abdomen and hips x, z 100, hips y 300, knees 200, arms 25) and
     ctrlrange [-0.4, 0.4] are the published ones; density 1000; condim 1 and margin 0.001 on
     the body geoms, condim 3 and friction 1 on the floor; timestep 0.003 with RK4 and the PGS
     solver at 50 iterations. Body positions are relative to the parent. Left out, as they do not
     change the dynamics: the two fixed hip-knee tendons (no stiffness, damping, limit or
     actuator), the keyframes, cameras, materials and the head geom's user value.
     qpos = [root x y z, root quaternion w x y z, abdomen_z, abdomen_y, abdomen_x, right_hip_x,
     right_hip_z, right_hip_y, right_knee, left_hip_x, left_hip_z, left_hip_y, left_knee,
     right_shoulder1, right_shoulder2, right_elbow, left_shoulder1, left_shoulder2, left_elbow]
     (nq 24, nv 23); ctrl in [-0.4, 0.4]^17 in the order of the actuator list below. -->
<mujoco model="humanoid">
  <compiler angle="degree" inertiafromgeom="true"/>
  <option integrator="RK4" solver="PGS" iterations="50" timestep="0.003"/>
  <default>
    <joint type="hinge" limited="true" armature="1" damping="1"/>
    <geom contype="1" conaffinity="1" condim="1" margin="0.001" rgba="0.8 0.6 0.4 1"/>
    <motor ctrllimited="true" ctrlrange="-0.4 0.4"/>
    <!-- The abdomen's and the hips' hinges: damped 5. -->
    <default class="trunk">
      <joint damping="5"/>
    </default>
  </default>
  <worldbody>
    <light pos="0 0 3" dir="0 0 -1" directional="true" diffuse=".8 .8 .8"/>
    <geom name="floor" type="plane" pos="0 0 0" size="20 20 0.125" condim="3"
          friction="1 .1 .1" rgba="0.8 0.9 0.8 1"/>
    <body name="torso" pos="0 0 1.4">
      <joint name="root" type="free" limited="false" armature="0" damping="0" stiffness="0"/>
      <geom name="torso1" type="capsule" fromto="0 -.07 0 0 .07 0" size="0.07"/>
      <geom name="head" type="sphere" pos="0 0 .19" size="0.09"/>
      <geom name="uwaist" type="capsule" fromto="-.01 -.06 -.12 -.01 .06 -.12" size="0.06"/>
      <!-- Abdomen: z and y at the lower waist, x at the pelvis. -->
      <body name="lwaist" pos="-.01 0 -0.26" quat="1 0 -0.002 0">
        <geom name="lwaist" type="capsule" fromto="0 -.06 0 0 .06 0" size="0.06"/>
        <joint name="abdomen_z" class="trunk" pos="0 0 0.065" axis="0 0 1" range="-45 45"
               stiffness="20" armature="0.02"/>
        <joint name="abdomen_y" class="trunk" pos="0 0 0.065" axis="0 1 0" range="-75 30"
               stiffness="10" armature="0.02"/>
        <body name="pelvis" pos="0 0 -0.165" quat="1 0 -0.002 0">
          <joint name="abdomen_x" class="trunk" pos="0 0 0.1" axis="1 0 0" range="-35 35"
                 stiffness="10" armature="0.02"/>
          <geom name="butt" type="capsule" fromto="-.02 -.07 0 -.02 .07 0" size="0.09"/>
          <!-- Right leg: hip x, z, y at the thigh's origin, the knee 2 cm above the shin's. -->
          <body name="right_thigh" pos="0 -0.1 -0.04">
            <joint name="right_hip_x" class="trunk" pos="0 0 0" axis="1 0 0" range="-25 5"
                   stiffness="10" armature="0.01"/>
            <joint name="right_hip_z" class="trunk" pos="0 0 0" axis="0 0 1" range="-60 35"
                   stiffness="10" armature="0.01"/>
            <joint name="right_hip_y" class="trunk" pos="0 0 0" axis="0 1 0" range="-110 20"
                   stiffness="20" armature="0.008"/>
            <geom name="right_thigh1" type="capsule" fromto="0 0 0 0 0.01 -.34" size="0.06"/>
            <body name="right_shin" pos="0 0.01 -0.403">
              <joint name="right_knee" pos="0 0 .02" axis="0 -1 0" range="-160 -2"
                     armature="0.006"/>
              <geom name="right_shin1" type="capsule" fromto="0 0 0 0 0 -.3" size="0.049"/>
              <body name="right_foot" pos="0 0 -0.45">
                <geom name="right_foot" type="sphere" pos="0 0 0.1" size="0.075"/>
              </body>
            </body>
          </body>
          <!-- Left leg: the right one mirrored in y (hip x and z axes reversed). -->
          <body name="left_thigh" pos="0 0.1 -0.04">
            <joint name="left_hip_x" class="trunk" pos="0 0 0" axis="-1 0 0" range="-25 5"
                   stiffness="10" armature="0.01"/>
            <joint name="left_hip_z" class="trunk" pos="0 0 0" axis="0 0 -1" range="-60 35"
                   stiffness="10" armature="0.01"/>
            <joint name="left_hip_y" class="trunk" pos="0 0 0" axis="0 1 0" range="-110 20"
                   stiffness="20" armature="0.01"/>
            <geom name="left_thigh1" type="capsule" fromto="0 0 0 0 -0.01 -.34" size="0.06"/>
            <body name="left_shin" pos="0 -0.01 -0.403">
              <joint name="left_knee" pos="0 0 .02" axis="0 -1 0" range="-160 -2" stiffness="1"
                     armature="0.006"/>
              <geom name="left_shin1" type="capsule" fromto="0 0 0 0 0 -.3" size="0.049"/>
              <body name="left_foot" pos="0 0 -0.45">
                <geom name="left_foot" type="sphere" pos="0 0 0.1" size="0.075"/>
              </body>
            </body>
          </body>
        </body>
      </body>
      <!-- Right arm: two shoulder hinges, the elbow at the lower arm's origin. -->
      <body name="right_upper_arm" pos="0 -0.17 0.06">
        <joint name="right_shoulder1" pos="0 0 0" axis="2 1 1" range="-85 60" stiffness="1"
               armature="0.0068"/>
        <joint name="right_shoulder2" pos="0 0 0" axis="0 -1 1" range="-85 60" stiffness="1"
               armature="0.0051"/>
        <geom name="right_uarm1" type="capsule" fromto="0 0 0 .16 -.16 -.16" size="0.04 0.16"/>
        <body name="right_lower_arm" pos=".18 -.18 -.18">
          <joint name="right_elbow" pos="0 0 0" axis="0 -1 1" range="-90 50" stiffness="0"
                 armature="0.0028"/>
          <geom name="right_larm" type="capsule" fromto="0.01 0.01 0.01 .17 .17 .17"
                size="0.031"/>
          <geom name="right_hand" type="sphere" pos=".18 .18 .18" size="0.04"/>
        </body>
      </body>
      <!-- Left arm: the right one mirrored in y. -->
      <body name="left_upper_arm" pos="0 0.17 0.06">
        <joint name="left_shoulder1" pos="0 0 0" axis="2 -1 1" range="-60 85" stiffness="1"
               armature="0.0068"/>
        <joint name="left_shoulder2" pos="0 0 0" axis="0 1 1" range="-60 85" stiffness="1"
               armature="0.0051"/>
        <geom name="left_uarm1" type="capsule" fromto="0 0 0 .16 .16 -.16" size="0.04 0.16"/>
        <body name="left_lower_arm" pos=".18 .18 -.18">
          <joint name="left_elbow" pos="0 0 0" axis="0 -1 -1" range="-90 50" stiffness="0"
                 armature="0.0028"/>
          <geom name="left_larm" type="capsule" fromto="0.01 -0.01 0.01 .17 -.17 .17"
                size="0.031"/>
          <geom name="left_hand" type="sphere" pos=".18 -.18 .18" size="0.04"/>
        </body>
      </body>
    </body>
  </worldbody>
  <!-- The 17 motors in Gymnasium's action order (abdomen y before z). -->
  <actuator>
    <motor name="abdomen_y" joint="abdomen_y" gear="100"/>
    <motor name="abdomen_z" joint="abdomen_z" gear="100"/>
    <motor name="abdomen_x" joint="abdomen_x" gear="100"/>
    <motor name="right_hip_x" joint="right_hip_x" gear="100"/>
    <motor name="right_hip_z" joint="right_hip_z" gear="100"/>
    <motor name="right_hip_y" joint="right_hip_y" gear="300"/>
    <motor name="right_knee" joint="right_knee" gear="200"/>
    <motor name="left_hip_x" joint="left_hip_x" gear="100"/>
    <motor name="left_hip_z" joint="left_hip_z" gear="100"/>
    <motor name="left_hip_y" joint="left_hip_y" gear="300"/>
    <motor name="left_knee" joint="left_knee" gear="200"/>
    <motor name="right_shoulder1" joint="right_shoulder1" gear="25"/>
    <motor name="right_shoulder2" joint="right_shoulder2" gear="25"/>
    <motor name="right_elbow" joint="right_elbow" gear="25"/>
    <motor name="left_shoulder1" joint="left_shoulder1" gear="25"/>
    <motor name="left_shoulder2" joint="left_shoulder2" gear="25"/>
    <motor name="left_elbow" joint="left_elbow" gear="25"/>
  </actuator>
</mujoco>
