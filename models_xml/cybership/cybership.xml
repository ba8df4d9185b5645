<!--
  CyberShip-type 1:70 supply-ship model (paper B section 4; Lefeber et al. 2003).
  The vessel alone; scene.xml adds water, sky and light.

  Rigid body: length over all 1.19 m, mass 17.6 kg (paper B section 4).  The yaw
  inertia 2.2 kg m^2 is an estimate m (L^2 + B^2) / 12 with beam B = 0.30 m (the
  paper gives only the total m33 = 4.2 kg m^2); roll/pitch inertias likewise.
  Hydrodynamic totals (added mass, damping) are not here: mjship.vessels.cybership.params holds
  them and mjship.core.vessel applies them exactly every physics step.

  Joints (planar motion, in this order): slide x, slide y (world), hinge yaw (z).
  Actuators: surge thrust Tu [N] and yaw moment Tr [N m], both at the
  centre-of-gravity site, limited to +-1 (paper B section 4) by ctrlrange.
  Every geom is visual only (contype = conaffinity = 0): no contacts.
-->
<mujoco model="cybership">
  <compiler angle="radian" autolimits="true"/>

  <default>
    <default class="cybership">
      <default class="cybership/visual">
        <geom contype="0" conaffinity="0" group="2" density="0"/>
      </default>
      <default class="cybership/thruster">
        <general ctrllimited="true" forcelimited="false"/>
      </default>
    </default>
  </default>

  <asset>
    <!-- Convex hull of a supply-ship hull: flat transom aft, raked bow, z = 0 at the waterline [m]. -->
    <mesh name="cybership_hull" vertex="
      -0.595 -0.130  0.060   -0.595  0.130  0.060
      -0.300 -0.140  0.062   -0.300  0.140  0.062
       0.150 -0.140  0.066    0.150  0.140  0.066
       0.380 -0.110  0.074    0.380  0.110  0.074
       0.520 -0.055  0.082    0.520  0.055  0.082
       0.595  0.000  0.088
      -0.595 -0.100 -0.020   -0.595  0.100 -0.020
      -0.450 -0.115 -0.060   -0.450  0.115 -0.060
       0.150 -0.120 -0.070    0.150  0.120 -0.070
       0.350 -0.080 -0.065    0.350  0.080 -0.065
       0.480  0.000 -0.060"/>
    <material name="cybership/hull" rgba="0.85 0.18 0.12 1"/>
    <material name="cybership/deck" rgba="0.55 0.55 0.52 1"/>
    <material name="cybership/house" rgba="0.95 0.95 0.93 1"/>
    <material name="cybership/window" rgba="0.10 0.15 0.20 1"/>
    <material name="cybership/dark" rgba="0.15 0.15 0.15 1"/>
  </asset>

  <!-- Hydrodynamic parameters mjship applies (mjship.vessels.cybership.params.PAPER_B, paper B section 4):
       M = diag(m11, m22, m33) rigid body plus added mass, linear damping dii and
       quadratic damping diiq (force = -(dii + diiq |w|) w).  Read by tests/test_models_xml.py
       against the Python parameter set; MuJoCo itself does not use them. -->
  <custom>
    <text name="mjship/parameter_set" data="paper_b"/>
    <numeric name="mjship/m11" data="19.0"/>  <!-- [kg] -->
    <numeric name="mjship/m22" data="35.2"/>  <!-- [kg] -->
    <numeric name="mjship/m33" data="4.2"/>  <!-- [kg m^2] -->
    <numeric name="mjship/d11" data="4.0"/>  <!-- [kg/s] -->
    <numeric name="mjship/d22" data="1.0"/>  <!-- [kg/s] -->
    <numeric name="mjship/d33" data="10.0"/>  <!-- [kg m^2/s] -->
    <numeric name="mjship/d11q" data="0.0"/>  <!-- [kg/m] -->
    <numeric name="mjship/d22q" data="0.0"/>  <!-- [kg/m] -->
    <numeric name="mjship/d33q" data="0.0"/>  <!-- [kg m^2] -->
  </custom>

  <worldbody>
    <body name="cybership" childclass="cybership">
      <joint name="x" type="slide" axis="1 0 0"/>
      <joint name="y" type="slide" axis="0 1 0"/>
      <joint name="yaw" type="hinge" axis="0 0 1"/>
      <!-- 17.6 kg (paper B); inertia about the CG [kg m^2], see header. -->
      <inertial pos="0 0 0" mass="17.6" diaginertia="0.14 2.1 2.2"/>
      <site name="cg" pos="0 0 0" size="0.01"/>

      <geom name="hull" class="cybership/visual" type="mesh" mesh="cybership_hull" material="cybership/hull"/>
      <geom name="deck" class="cybership/visual" type="box" size="0.40 0.125 0.004" pos="-0.19 0 0.064" material="cybership/deck"/>
      <!-- Forward deckhouse and bridge of a supply ship. -->
      <geom name="house" class="cybership/visual" type="box" size="0.10 0.10 0.035" pos="0.27 0 0.100" material="cybership/house"/>
      <geom name="bridge" class="cybership/visual" type="box" size="0.06 0.11 0.025" pos="0.29 0 0.160" material="cybership/house"/>
      <geom name="bridge_windows" class="cybership/visual" type="box" size="0.062 0.102 0.008" pos="0.29 0 0.165" material="cybership/window"/>
      <geom name="mast" class="cybership/visual" type="cylinder" size="0.006 0.06" pos="0.25 0 0.245" material="cybership/dark"/>
      <geom name="funnel" class="cybership/visual" type="box" size="0.025 0.05 0.03" pos="0.17 0 0.12" material="cybership/dark"/>
      <!-- Stern roller and propulsion, visual only. -->
      <geom name="stern_roller" class="cybership/visual" type="cylinder" size="0.02 0.06" pos="-0.585 0 0.065" euler="1.5708 0 0" material="cybership/dark"/>
      <geom name="propeller_port" class="cybership/visual" type="cylinder" size="0.03 0.005" pos="-0.53 -0.05 -0.05" euler="0 1.5708 0" material="cybership/dark"/>
      <geom name="propeller_starboard" class="cybership/visual" type="cylinder" size="0.03 0.005" pos="-0.53 0.05 -0.05" euler="0 1.5708 0" material="cybership/dark"/>
    </body>
  </worldbody>

  <actuator>
    <!-- Surge thrust Tu [N], body x axis; |Tu| <= 1 N (paper B section 4). -->
    <general name="surge" class="cybership/thruster" site="cg" gear="1 0 0 0 0 0" ctrlrange="-1 1"/>
    <!-- Yaw moment Tr [N m], body z axis; |Tr| <= 1 N m (paper B section 4). -->
    <general name="yaw_moment" class="cybership/thruster" site="cg" gear="0 0 0 0 0 1" ctrlrange="-1 1"/>
  </actuator>

  <keyframe>
    <key name="home" qpos="0 0 0"/>
  </keyframe>
</mujoco>
