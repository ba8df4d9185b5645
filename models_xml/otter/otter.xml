<!--
  Maritime Robotics Otter USV as Fossen models it (Handbook of Marine Craft Hydrodynamics
  and Motion Control, 2nd ed. 2021; PythonVehicleSimulator vehicles/otter.py).
  The vessel alone; scene.xml adds water, sky and light.  README.md: sources and frames.

  Body frame: origin at CO (midships, on the centre line, at the waterline), x forward,
  y to port, z up.  A catamaran: two pontoons (L = 2.0 m, beam 0.25 m each, centre lines
  at y = +-0.395 m, draft 0.195 m) under a deck.

  Rigid body: every number below is derived from Fossen's data in
  mjship/vessels/otter/params.py (OtterParams); tests/vessels/test_otter.py checks them against it.
  Hydrodynamic terms (added mass, damping, cross-flow drag) are not here:
  mjship.vessels.otter.dynamics applies them exactly every physics step.

  Joints (planar motion, in this order): slide x, slide y (world), hinge yaw (z).
  Actuators: the thrust [N] of the port and starboard propellers, along body x at the
  sites prop_port / prop_starboard, limited by ctrlrange to the reverse and forward
  bollard pull of one propeller.  Every geom is visual only (contype = conaffinity = 0).
-->
<mujoco model="otter">
  <compiler angle="radian" autolimits="true"/>

  <default>
    <default class="otter">
      <default class="otter/visual">
        <geom contype="0" conaffinity="0" group="2" density="0"/>
      </default>
      <default class="otter/thruster">
        <general ctrllimited="true" forcelimited="false"/>
      </default>
    </default>
  </default>

  <asset>
    <material name="otter/pontoon" rgba="0.95 0.55 0.10 1"/>
    <material name="otter/deck" rgba="0.20 0.22 0.25 1"/>
    <material name="otter/box" rgba="0.85 0.85 0.82 1"/>
    <material name="otter/dark" rgba="0.10 0.10 0.10 1"/>
  </asset>

  <worldbody>
    <body name="otter" childclass="otter">
      <joint name="x" type="slide" axis="1 0 0"/>
      <joint name="y" type="slide" axis="0 1 0"/>
      <joint name="yaw" type="hinge" axis="0 0 1"/>
      <!-- Mass 80 kg = hull 55 kg + payload 25 kg (otter.py).  CG from CO [m]:
           (55 (0.2, 0, 0.2) + 25 (0, 0, 0.35)) / 80, z up.  Inertia about the CG [kg m^2]:
           otter.py's I_g = m diag((0.4 B)^2, (0.25 L)^2, (0.25 L)^2) - m S(r_g)^2 - m_p S(r_p)^2
           (m = 55 kg, r_g the combined CG, r_p the payload), in mjship's z-up axes
           (ixx iyy izz ixy ixz iyz). -->
      <inertial pos="0.1375 0 0.246875" mass="80"
                fullinertia="16.678919609 21.204443359 14.789843750 0 -1.866992188 0"/>
      <site name="co" pos="0 0 0" size="0.01"/>

      <!-- Pontoons: 2.0 m x 0.25 m (a box from the stern at -0.9 m and a rounded bow to +1.0 m), keel 0.195 m below the waterline (the draft of
           nabla = 80 kg / 1025 kg/m^3 at block coefficient 0.4). -->
      <geom name="pontoon_port" class="otter/visual" type="box" size="0.85 0.125 0.16" pos="-0.05 0.395 -0.035" material="otter/pontoon"/>
      <geom name="bow_port" class="otter/visual" type="ellipsoid" size="0.20 0.125 0.16" pos="0.80 0.395 -0.035" material="otter/pontoon"/>
      <geom name="pontoon_starboard" class="otter/visual" type="box" size="0.85 0.125 0.16" pos="-0.05 -0.395 -0.035" material="otter/pontoon"/>
      <geom name="bow_starboard" class="otter/visual" type="ellipsoid" size="0.20 0.125 0.16" pos="0.80 -0.395 -0.035" material="otter/pontoon"/>
      <!-- Deck bridging the pontoons (beam over all 1.08 m), payload box and mast. -->
      <geom name="deck" class="otter/visual" type="box" size="0.70 0.54 0.02" pos="0.0 0 0.145" material="otter/deck"/>
      <geom name="payload" class="otter/visual" type="box" size="0.25 0.20 0.08" pos="0.0 0 0.245" material="otter/box"/>
      <geom name="mast" class="otter/visual" type="cylinder" size="0.015 0.25" pos="-0.30 0 0.415" material="otter/dark"/>
      <geom name="antenna" class="otter/visual" type="sphere" size="0.04" pos="-0.30 0 0.68" material="otter/box"/>

      <!-- Propellers at the pontoons' sterns, x = -L/2, y = +-0.395 m (otter.py y_pont). -->
      <site name="prop_port" pos="-1.0 0.395 -0.15" size="0.02"/>
      <site name="prop_starboard" pos="-1.0 -0.395 -0.15" size="0.02"/>
      <geom name="propeller_port" class="otter/visual" type="cylinder" size="0.06 0.01" pos="-1.0 0.395 -0.15" euler="0 1.5708 0" material="otter/dark"/>
      <geom name="propeller_starboard" class="otter/visual" type="cylinder" size="0.06 0.01" pos="-1.0 -0.395 -0.15" euler="0 1.5708 0" material="otter/dark"/>
    </body>
  </worldbody>

  <actuator>
    <!-- Thrust of one propeller [N] along body x: -66.708 N astern (13.6 kgf / 2) to
         119.682 N ahead (24.4 kgf / 2), g = 9.81 m/s^2 (otter.py bollard pulls). -->
    <general name="thrust_port" class="otter/thruster" site="prop_port" gear="1 0 0 0 0 0" ctrlrange="-66.708 119.682"/>
    <general name="thrust_starboard" class="otter/thruster" site="prop_starboard" gear="1 0 0 0 0 0" ctrlrange="-66.708 119.682"/>
  </actuator>

  <keyframe>
    <key name="home" qpos="0 0 0"/>
  </keyframe>
</mujoco>
