<!-- The 3-R planar arm of De la Sen & Almansa (2002), eqs. (17)-(18), for MuJoCo.
     Planar in x-y with gravity along -y; angles from the horizontal (x axis).
     Link 1 carries m1 = 4.6 kg at its end; link 2 carries m2 = 2.3 kg at its end; link 3
     has m3 = 1.0 kg at its proximal end (joint 3) and Izz = 0.1 kg m^2 about it.
     Viscous friction v = 0.5 N m s/rad as joint damping. Coulomb friction is not in this
     file: MuJoCo's frictionloss is a constraint-based dry friction, not the
     tanh(qd / eps) or sign model of adaptarm's plant; adaptarm applies its own Coulomb
     torque through qfrc_applied when it drives this model (see adaptarm.mujoco_plant).
     The tiny inertias (1e-9) are there because MuJoCo needs positive ones; they change
     M(q) by about 1e-9 relative. -->
<mujoco model="paper-3r">
  <compiler angle="radian" autolimits="true"/>
  <option gravity="0 -9.81 0" integrator="RK4" timestep="0.00015"/>
  <default>
    <joint type="hinge" axis="0 0 1" damping="0.5" armature="0"/>
  </default>
  <worldbody>
    <body name="link1" pos="0 0 0">
      <joint name="j1"/>
      <inertial pos="0.5 0 0" mass="4.6" diaginertia="1e-9 1e-9 1e-9"/>
      <body name="link2" pos="0.5 0 0">
        <joint name="j2"/>
        <inertial pos="0.5 0 0" mass="2.3" diaginertia="1e-9 1e-9 1e-9"/>
        <body name="link3" pos="0.5 0 0">
          <joint name="j3"/>
          <inertial pos="0 0 0" mass="1.0" diaginertia="0.1 0.1 0.1"/>
        </body>
      </body>
    </body>
  </worldbody>
</mujoco>
