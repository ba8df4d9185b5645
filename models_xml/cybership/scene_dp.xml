<!--
  The CyberShip with a bow tunnel thruster: a DP-capable configuration (dynamic positioning).
  Paper B's ship has no sway actuator; this one is an ASSUMPTION, not data of that ship:
  a tunnel thruster 0.45 m forward of the centre of gravity (the bow is 0.595 m forward)
  giving a sway force F [N], |F| <= 0.5 N, hence also the yaw moment 0.45 F [N m].
  It is scene.xml plus that one actuator, at the CG site: gear = (force along body y,
  moment about body z per unit force).  mjship.vessels.cybership.dynamics.BOW_THRUSTER
  holds the same lever (tests/vessels/test_cybership_dp.py checks the two agree).
-->
<mujoco model="cybership dp scene">
  <include file="scene.xml"/>

  <actuator>
    <general name="bow_thruster" class="cybership/thruster" site="cg" gear="0 1 0 0 0 0.45" ctrlrange="-0.5 0.5"/>
  </actuator>
</mujoco>
