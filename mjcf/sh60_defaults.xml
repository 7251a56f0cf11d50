<!--
  Shared <default> classes and options of the SH-60 seat models.
  Values are seatmj's calibrated parameter set (seatmj/sh60.py, SeatParameters);
  tests/test_sh60.py checks that these files and that set agree.
-->
<mujoco>
  <compiler angle="radian" autolimits="true"/>
  <!-- 0.2 ms: the largest step at which no constraint time constant below
       (solref 0.4-0.5 ms) falls under MuJoCo's 2 dt floor, so the model is the
       same as at 0.1 ms; halving it moves every Table 4.1 entry < 0.25 points
       (tests/test_sh60.py; issue 10) -->
  <!-- elliptic friction cones: each roller contact has one normal and two
       tangential rows, so its friction force and slip power are read directly -->
  <option timestep="2e-4" integrator="implicitfast" cone="elliptic"/>
  <visual>
    <global offwidth="1280" offheight="960"/>
  </visual>

  <default>
    <default class="visual">
      <geom contype="0" conaffinity="0" group="1"/>
    </default>
    <default class="column">
      <!-- the rollers' running surface; stiff contact so the rollers' mounting
           springs, not contact softness, set the rocking (mujoco-notes.md) -->
      <!-- friction 0: the roller's coefficient sets the pair's (MuJoCo takes the max) -->
      <geom type="box" contype="0" conaffinity="1" condim="1" friction="0 0 0" solref="0.0005 1"
            solimp="0.99 0.999 0.0002" rgba="0.55 0.55 0.6 1"/>
    </default>
    <default class="roller">
      <!-- roller on its own sprung mount, normal to the column face (x); the mount
           bottoms after 4 mm (estimate), which only crash loads reach.
           mount stiffness (derived: rigid-body pitch at 6 Hz, seatmj/sh60.py);
           no dashpot: damping = structural loss factor eta k / (2 pi 8.5 Hz) -->
      <joint type="slide" axis="1 0 0" stiffness="128130" damping="47.982" range="-0.004 0.004"
             solreflimit="0.0004 1" solimplimit="0.99 0.999 0.0002"/>
      <!-- Coulomb friction at the column face, proportional to the roller's normal
           force (condim 3: MuJoCo contact friction, implicit, no chatter); the
           coefficient is an effective one (rolling + bearing + skidding), 0.026 calibrated -->
      <geom type="sphere" size="0.02" contype="1" conaffinity="0" condim="3" friction="0.026 0 0"
            solref="0.0005 1" solimp="0.99 0.999 0.0002" rgba="0.15 0.15 0.15 1"/>
    </default>
    <default class="flea">
      <!-- inversion-tube FLEA: rigid below its stroking load, constant force above.
           Stiff friction regularisation (mujoco-notes.md "FLEA"): plateau at the set
           force, creep ~8 um/s at rest. frictionloss = 14.5 g x 80.0 kg -->
      <joint type="slide" axis="0 0 1" frictionloss="11380" solreffriction="0.0004 1"
             solimpfriction="0.9999 0.9999 0.001 0.5 2" range="-0.292 0.001"
             solreflimit="0.0004 1" solimplimit="0.99 0.999 0.0002"/>
    </default>
    <default class="imu">
      <site type="box" size="0.012 0.012 0.006" rgba="0.9 0.1 0.1 1" group="2"/>
    </default>
  </default>
</mujoco>
