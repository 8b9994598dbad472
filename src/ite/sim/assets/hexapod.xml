<!--
  Hexapod for the modified-ite replication, written for this project.

  Dimensions follow the resibots "pexod" hexapod: body 0.24 m long, 0.20 m
  wide, 1.03 kg; segments 0.06 m (0.02 kg), 0.085 m (0.184 kg) and 0.115 m
  plus a spherical foot (0.184 kg); about 3.4 kg in all.

  Frame: z up, the robot faces +y (forward) at the start, +x is its right.
  Legs are numbered 1-6 counter-clockwise seen from above, starting at the
  front left: 1 front left, 2 middle left, 3 rear left, 4 rear right,
  5 middle right, 6 front right. The two tripods are the odd legs {1, 3, 5}
  and the even legs {2, 4, 6}.

  Each leg is built in its own frame, pointing along its local +x; the hip
  axis is flipped on the left side so that a positive hip angle swings every
  foot forward, and a positive knee angle lifts every leg.

  Collisions happen only through the explicit <pair> elements below (feet
  and torso against the floor): every geom has contype = conaffinity = 0.
  That, island discovery off and the Euler integrator without implicit
  damping are the speed settings measured in docs/replication-notes.md.
-->
<mujoco model="hexapod">
  <compiler angle="degree" autolimits="true"/>
  <option timestep="0.01" integrator="Euler" solver="Newton" cone="pyramidal">
    <flag eulerdamp="disable" island="disable"/>
  </option>

  <default>
    <geom contype="0" conaffinity="0" rgba="0.35 0.38 0.42 1"/>
    <joint armature="0.005" damping="0.5"/>
    <!-- No ctrlrange: the controller commands at most pi/8 (hip) and pi/4
         (knee, ankle), inside the joint ranges, and a clamp would act on
         rounding noise once the model is written out and read back. -->
    <position kp="6" forcerange="-3 3"/>
    <default class="hip">
      <joint range="-90 90"/>
    </default>
    <default class="pitch">
      <joint axis="0 -1 0" range="-45 45"/>
    </default>
    <default class="coxa">
      <geom type="capsule" size="0.012" fromto="0 0 0 0.06 0 0" mass="0.02"/>
    </default>
    <default class="femur">
      <geom type="capsule" size="0.012" fromto="0 0 0 0.085 0 0" mass="0.184"/>
    </default>
    <default class="tibia">
      <geom type="capsule" size="0.01" fromto="0 0 0 0 0 -0.115" mass="0.164"/>
    </default>
    <default class="foot">
      <geom type="sphere" size="0.02" pos="0 0 -0.115" mass="0.02" rgba="0.85 0.45 0.2 1"/>
    </default>
  </default>

  <worldbody>
    <light name="sun" pos="0 0 3" dir="0 0 -1" directional="true"/>
    <geom name="floor" type="plane" size="0 0 0.05" rgba="0.82 0.84 0.86 1" friction="1 0.005 0.0001"/>
    <!-- Standing height: 0.135 m of leg below the hips, plus 5 mm of clearance. -->
    <body name="torso" pos="0 0 0.14">
      <freejoint name="root"/>
      <geom name="torso" type="box" size="0.10 0.12 0.02" mass="1.03" rgba="0.2 0.3 0.55 1"/>
      <site name="torso" size="0.01"/>
      <!-- leg 1: front left -->
      <body name="leg1" pos="-0.08 0.13 0" euler="0 0 135">
        <joint name="leg1_hip" class="hip" axis="0 0 -1"/>
        <geom name="leg1_coxa" class="coxa"/>
        <body name="leg1_femur" pos="0.06 0 0">
          <joint name="leg1_knee" class="pitch"/>
          <geom name="leg1_femur" class="femur"/>
          <body name="leg1_tibia" pos="0.085 0 0">
            <joint name="leg1_ankle" class="pitch"/>
            <geom name="leg1_tibia" class="tibia"/>
            <geom name="leg1_foot" class="foot"/>
          </body>
        </body>
      </body>
      <!-- leg 2: middle left -->
      <body name="leg2" pos="-0.08 0 0" euler="0 0 180">
        <joint name="leg2_hip" class="hip" axis="0 0 -1"/>
        <geom name="leg2_coxa" class="coxa"/>
        <body name="leg2_femur" pos="0.06 0 0">
          <joint name="leg2_knee" class="pitch"/>
          <geom name="leg2_femur" class="femur"/>
          <body name="leg2_tibia" pos="0.085 0 0">
            <joint name="leg2_ankle" class="pitch"/>
            <geom name="leg2_tibia" class="tibia"/>
            <geom name="leg2_foot" class="foot"/>
          </body>
        </body>
      </body>
      <!-- leg 3: rear left -->
      <body name="leg3" pos="-0.08 -0.13 0" euler="0 0 225">
        <joint name="leg3_hip" class="hip" axis="0 0 -1"/>
        <geom name="leg3_coxa" class="coxa"/>
        <body name="leg3_femur" pos="0.06 0 0">
          <joint name="leg3_knee" class="pitch"/>
          <geom name="leg3_femur" class="femur"/>
          <body name="leg3_tibia" pos="0.085 0 0">
            <joint name="leg3_ankle" class="pitch"/>
            <geom name="leg3_tibia" class="tibia"/>
            <geom name="leg3_foot" class="foot"/>
          </body>
        </body>
      </body>
      <!-- leg 4: rear right -->
      <body name="leg4" pos="0.08 -0.13 0" euler="0 0 -45">
        <joint name="leg4_hip" class="hip" axis="0 0 1"/>
        <geom name="leg4_coxa" class="coxa"/>
        <body name="leg4_femur" pos="0.06 0 0">
          <joint name="leg4_knee" class="pitch"/>
          <geom name="leg4_femur" class="femur"/>
          <body name="leg4_tibia" pos="0.085 0 0">
            <joint name="leg4_ankle" class="pitch"/>
            <geom name="leg4_tibia" class="tibia"/>
            <geom name="leg4_foot" class="foot"/>
          </body>
        </body>
      </body>
      <!-- leg 5: middle right -->
      <body name="leg5" pos="0.08 0 0" euler="0 0 0">
        <joint name="leg5_hip" class="hip" axis="0 0 1"/>
        <geom name="leg5_coxa" class="coxa"/>
        <body name="leg5_femur" pos="0.06 0 0">
          <joint name="leg5_knee" class="pitch"/>
          <geom name="leg5_femur" class="femur"/>
          <body name="leg5_tibia" pos="0.085 0 0">
            <joint name="leg5_ankle" class="pitch"/>
            <geom name="leg5_tibia" class="tibia"/>
            <geom name="leg5_foot" class="foot"/>
          </body>
        </body>
      </body>
      <!-- leg 6: front right -->
      <body name="leg6" pos="0.08 0.13 0" euler="0 0 45">
        <joint name="leg6_hip" class="hip" axis="0 0 1"/>
        <geom name="leg6_coxa" class="coxa"/>
        <body name="leg6_femur" pos="0.06 0 0">
          <joint name="leg6_knee" class="pitch"/>
          <geom name="leg6_femur" class="femur"/>
          <body name="leg6_tibia" pos="0.085 0 0">
            <joint name="leg6_ankle" class="pitch"/>
            <geom name="leg6_tibia" class="tibia"/>
            <geom name="leg6_foot" class="foot"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <contact>
    <pair name="torso_floor" geom1="floor" geom2="torso"/>
    <pair name="leg1_foot_floor" geom1="floor" geom2="leg1_foot"/>
    <pair name="leg2_foot_floor" geom1="floor" geom2="leg2_foot"/>
    <pair name="leg3_foot_floor" geom1="floor" geom2="leg3_foot"/>
    <pair name="leg4_foot_floor" geom1="floor" geom2="leg4_foot"/>
    <pair name="leg5_foot_floor" geom1="floor" geom2="leg5_foot"/>
    <pair name="leg6_foot_floor" geom1="floor" geom2="leg6_foot"/>
  </contact>

  <actuator>
    <position name="leg1_hip" class="hip" joint="leg1_hip"/>
    <position name="leg1_knee" class="pitch" joint="leg1_knee"/>
    <position name="leg1_ankle" class="pitch" joint="leg1_ankle"/>
    <position name="leg2_hip" class="hip" joint="leg2_hip"/>
    <position name="leg2_knee" class="pitch" joint="leg2_knee"/>
    <position name="leg2_ankle" class="pitch" joint="leg2_ankle"/>
    <position name="leg3_hip" class="hip" joint="leg3_hip"/>
    <position name="leg3_knee" class="pitch" joint="leg3_knee"/>
    <position name="leg3_ankle" class="pitch" joint="leg3_ankle"/>
    <position name="leg4_hip" class="hip" joint="leg4_hip"/>
    <position name="leg4_knee" class="pitch" joint="leg4_knee"/>
    <position name="leg4_ankle" class="pitch" joint="leg4_ankle"/>
    <position name="leg5_hip" class="hip" joint="leg5_hip"/>
    <position name="leg5_knee" class="pitch" joint="leg5_knee"/>
    <position name="leg5_ankle" class="pitch" joint="leg5_ankle"/>
    <position name="leg6_hip" class="hip" joint="leg6_hip"/>
    <position name="leg6_knee" class="pitch" joint="leg6_knee"/>
    <position name="leg6_ankle" class="pitch" joint="leg6_ankle"/>
  </actuator>

  <sensor>
    <clock name="clock"/>
    <framepos name="torso_pos" objtype="site" objname="torso"/>
    <framequat name="torso_quat" objtype="site" objname="torso"/>
    <contact name="torso_contact" geom1="floor" geom2="torso" data="found" num="1"/>
    <contact name="leg1_contact" geom1="floor" geom2="leg1_foot" data="found" num="1"/>
    <contact name="leg2_contact" geom1="floor" geom2="leg2_foot" data="found" num="1"/>
    <contact name="leg3_contact" geom1="floor" geom2="leg3_foot" data="found" num="1"/>
    <contact name="leg4_contact" geom1="floor" geom2="leg4_foot" data="found" num="1"/>
    <contact name="leg5_contact" geom1="floor" geom2="leg5_foot" data="found" num="1"/>
    <contact name="leg6_contact" geom1="floor" geom2="leg6_foot" data="found" num="1"/>
  </sensor>
</mujoco>
