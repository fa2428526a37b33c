<!-- Pusher for orthorl, written for this project from the published figures of Gymnasium's
     Pusher-v4 model (a 7-joint arm after the PR2's right arm, pushing a cylinder to a goal on a
     table): the link offsets and capsule sizes, geom density 300 and margin 0.002, frictionless
     (condim 1) contacts between the table, the cylinder and the wrist's three capsules only,
     joint armature 0.04 with each joint's range and damping, motors of gear 1 with ctrl in
     [-2, 2], and v4's object and goal density 0.00001; timestep 0.01, Euler, no gravity,
     20 solver iterations. Angles in radians; body positions are relative to the parent body.
     qpos = [r_shoulder_pan, r_shoulder_lift, r_upper_arm_roll, r_elbow_flex, r_forearm_roll,
     r_wrist_flex, r_wrist_roll, obj_slidey, obj_slidex, goal_slidey, goal_slidex], all 0 in
     qpos0; the bodies tips_arm, object and goal are the ones the observation and the reward
     read. -->
<mujoco model="pusher">
  <compiler angle="radian" inertiafromgeom="true"/>
  <option timestep="0.01" gravity="0 0 0" integrator="Euler" iterations="20"/>
  <default>
    <joint type="hinge" limited="true" armature=".04" damping="1"/>
    <geom contype="0" conaffinity="0" condim="1" friction=".8 .1 .1" density="300"
          margin=".002"/>
    <motor ctrllimited="true" ctrlrange="-2 2"/>
    <!-- The wrist's capsules: the only part of the arm that touches the table and the cylinder. -->
    <default class="touch">
      <geom type="capsule" size=".02" contype="1" conaffinity="1"/>
    </default>
    <!-- The cylinder and the goal marker slide freely in the table's plane. -->
    <default class="slide">
      <joint type="slide" range="-10.3213 10.3" damping=".5"/>
    </default>
  </default>
  <worldbody>
    <light pos="0 0 3" dir="0 0 -1" diffuse=".5 .5 .5"/>
    <geom name="table" type="plane" pos="0 .5 -.325" size="1 1 .1" contype="1" conaffinity="1"/>
    <!-- Shoulder: pan about z, with the head's four spheres and the torso capsule. -->
    <body name="r_shoulder_pan_link" pos="0 -.6 0">
      <joint name="r_shoulder_pan_joint" axis="0 0 1" range="-2.2854 1.714602"/>
      <geom name="sp" type="capsule" fromto="0 0 -.4 0 0 .2" size=".1"/>
      <geom name="e1" type="sphere" pos="-.06 .05 .2" size=".05" rgba=".6 .6 .6 1"/>
      <geom name="e2" type="sphere" pos=".06 .05 .2" size=".05" rgba=".6 .6 .6 1"/>
      <geom name="e1p" type="sphere" pos="-.06 .09 .2" size=".03" rgba=".1 .1 .1 1"/>
      <geom name="e2p" type="sphere" pos=".06 .09 .2" size=".03" rgba=".1 .1 .1 1"/>
      <!-- Shoulder lift about y, then the upper arm's roll about x and its 0.4 link. -->
      <body name="r_shoulder_lift_link" pos=".1 0 0">
        <joint name="r_shoulder_lift_joint" axis="0 1 0" range="-.5236 1.3963"/>
        <geom name="sl" type="capsule" fromto="0 -.1 0 0 .1 0" size=".1"/>
        <body name="r_upper_arm_roll_link">
          <joint name="r_upper_arm_roll_joint" axis="1 0 0" range="-1.5 1.7" damping=".1"/>
          <geom name="uar" type="capsule" fromto="-.1 0 0 .1 0 0" size=".02"/>
          <body name="r_upper_arm_link">
            <geom name="ua" type="capsule" fromto="0 0 0 .4 0 0" size=".06"/>
            <!-- Elbow flex about y, then the forearm's roll about x and its 0.291 link. -->
            <body name="r_elbow_flex_link" pos=".4 0 0">
              <joint name="r_elbow_flex_joint" axis="0 1 0" range="-2.3213 0" damping=".1"/>
              <geom name="ef" type="capsule" fromto="0 -.02 0 0 .02 0" size=".06"/>
              <body name="r_forearm_roll_link">
                <joint name="r_forearm_roll_joint" axis="1 0 0" range="-1.5 1.5" damping=".1"/>
                <geom name="fr" type="capsule" fromto="-.1 0 0 .1 0 0" size=".02"/>
                <body name="r_forearm_link">
                  <geom name="fa" type="capsule" fromto="0 0 0 .291 0 0" size=".05"/>
                  <!-- Wrist flex about y and roll about x; the fingertips 0.1 ahead. -->
                  <body name="r_wrist_flex_link" pos=".321 0 0">
                    <joint name="r_wrist_flex_joint" axis="0 1 0" range="-1.094 0" damping=".1"/>
                    <geom name="wf" type="capsule" fromto="0 -.02 0 0 .02 0" size=".01"/>
                    <body name="r_wrist_roll_link">
                      <joint name="r_wrist_roll_joint" axis="1 0 0" range="-1.5 1.5"
                             damping=".1"/>
                      <geom class="touch" fromto="0 -.1 0 0 .1 0"/>
                      <geom class="touch" fromto="0 -.1 0 .1 -.1 0"/>
                      <geom class="touch" fromto="0 .1 0 .1 .1 0"/>
                      <body name="tips_arm">
                        <geom name="tip_arml" type="sphere" pos=".1 -.1 0" size=".01"/>
                        <geom name="tip_armr" type="sphere" pos=".1 .1 0" size=".01"/>
                      </body>
                    </body>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
    <!-- The cylinder (0.05 radius and half-height, standing on the table) with an invisible
         sphere of the same radius that adds only inertia; y slide first, then x. -->
    <body name="object" pos=".45 -.05 -.275">
      <joint name="obj_slidey" class="slide" axis="0 1 0"/>
      <joint name="obj_slidex" class="slide" axis="1 0 0"/>
      <geom type="sphere" size=".05" density=".00001" rgba="1 1 1 0"/>
      <geom type="cylinder" size=".05 .05" density=".00001" contype="1" rgba="1 1 1 1"/>
    </body>
    <!-- The goal: a flat red disc of radius 0.08 that touches nothing. -->
    <body name="goal" pos=".45 -.05 -.323">
      <joint name="goal_slidey" class="slide" axis="0 1 0"/>
      <joint name="goal_slidex" class="slide" axis="1 0 0"/>
      <geom type="cylinder" size=".08 .001" density=".00001" rgba="1 0 0 1"/>
    </body>
  </worldbody>
  <actuator>
    <motor name="r_shoulder_pan" joint="r_shoulder_pan_joint"/>
    <motor name="r_shoulder_lift" joint="r_shoulder_lift_joint"/>
    <motor name="r_upper_arm_roll" joint="r_upper_arm_roll_joint"/>
    <motor name="r_elbow_flex" joint="r_elbow_flex_joint"/>
    <motor name="r_forearm_roll" joint="r_forearm_roll_joint"/>
    <motor name="r_wrist_flex" joint="r_wrist_flex_joint"/>
    <motor name="r_wrist_roll" joint="r_wrist_roll_joint"/>
  </actuator>
</mujoco>
