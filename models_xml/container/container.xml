<!--
  Son & Nomoto (1982) high-speed container ship, 175 m between perpendiculars.
  The vessel alone; scene.xml adds water, sky and light.  Source of the ship data:
  K. Son and K. Nomoto, Naval Architect of Ocean Engineering 20:73-83 (1982); numbers
  used by the dynamics live in mjship/vessels/container/params.py (ContainerParams).

  Frame: x forward, y to port, z up (MuJoCo's); the body origin is the centre of
  gravity, KG = KM - GM = 10.39 - 0.3 = 10.09 m above the keel, i.e. 1.59 m above the
  waterline at the mean draught d = 8.50 m.  Geoms are drawn in the frame "hull_frame"
  whose z = 0 is the waterline.

  Rigid body: mass m rho L^3 / 2 = 0.00792 * 512.5 * 175^3 = 2.174e7 kg (= rho nabla);
  roll inertia Ix rho L^5 / 2 = 1.48e9 kg m^2, yaw inertia Iz rho L^5 / 2 = 3.83e10 kg m^2
  (Son & Nomoto prime Ix = 0.0000176, Iz = 0.000456); pitch inertia 3.7e10 kg m^2 is an
  estimate (pitch is not a degree of freedom).  Added mass, damping, rudder and
  propeller loads are not here: mjship.vessels.container.dynamics holds them and mjship.vessels.container.plant
  applies them exactly every physics step.

  Joints (in this order): slide x, slide y (world), hinge yaw (z), hinge roll (x) of the
  hull; hinge "rudder" (rudder angle delta [rad], about the up axis: delta > 0 moves the
  trailing edge to starboard); hinge "propeller" (shaft angle, its rate is the shaft
  speed).  Actuators: "rudder" (command delta_c [rad]) and "shaft" (command n_c [rpm]).
  mjship sets their ctrlrange from the steering machine and shaft parameters and makes
  the joints follow the servo and shaft models exactly; the kp/kv gains below only
  matter when the model is simulated without mjship.
  Every geom is visual only (contype = conaffinity = 0): no contacts.
-->
<mujoco model="container">
  <compiler angle="radian" autolimits="true"/>

  <default>
    <default class="container">
      <default class="container/visual">
        <geom contype="0" conaffinity="0" group="2" density="0"/>
      </default>
    </default>
  </default>

  <asset>
    <!-- Hull below the boot-topping (z <= 0.4 m above the waterline) [m], convex. -->
    <mesh name="container_hull_lower" vertex="
      -74 -1 -8.5   -74 1 -8.5   -74 -5.5 -4   -74 5.5 -4   -74 -10.5 0.4   -74 10.5 0.4
      -62 -6.5 -8.5   -62 6.5 -8.5   -62 -11 -6.5   -62 11 -6.5   -62 -12.6 0.4   -62 12.6 0.4
      -45 -10.8 -8.5   -45 10.8 -8.5   -45 -12.7 -7   -45 12.7 -7   -45 -12.7 0.4   -45 12.7 0.4
      50 -10.8 -8.5   50 10.8 -8.5   50 -12.7 -7   50 12.7 -7   50 -12.7 0.4   50 12.7 0.4
      68 -7 -8.5   68 7 -8.5   68 -11 -6.5   68 11 -6.5   68 -12 0.4   68 12 0.4
      80 -2 -8.5   80 2 -8.5   80 -5 -4   80 5 -4   80 -8 0.4   80 8 0.4
      87.5 -0.4 -6   87.5 0.4 -6   87.5 -2 0.4   87.5 2 0.4"/>
    <!-- Topsides from the waterline to the main deck (z = 7.5 m), raked stem, transom at -91.5 m. -->
    <mesh name="container_hull_upper" vertex="
      -91.5 -9.5 0   -91.5 9.5 0   -91.5 -11.8 7.5   -91.5 11.8 7.5
      -80 -12 0   -80 12 0   -80 -12.7 7.5   -80 12.7 7.5
      60 -12.7 0   60 12.7 0   60 -12.7 7.5   60 12.7 7.5
      75 -10.8 0   75 10.8 0   75 -12.3 7.5   75 12.3 7.5
      84 -6.5 0   84 6.5 0   84 -9.8 7.5   84 9.8 7.5
      88 -2 0   88 2 0   88 -6 7.5   88 6 7.5
      93.5 -0.6 7.5   93.5 0.6 7.5   93.5 -0.4 3   93.5 0.4 3"/>
    <!-- Stern counter over the propeller and rudder. -->
    <mesh name="container_counter" vertex="
      -92 -8.5 -0.2   -92 8.5 -0.2   -92 -9 0.3   -92 9 0.3
      -72 -9 -2.4   -72 9 -2.4   -72 -11.5 0.3   -72 11.5 0.3"/>
    <material name="container/bottom" rgba="0.62 0.14 0.12 1"/>
    <material name="container/topsides" rgba="0.10 0.16 0.26 1"/>
    <material name="container/deck" rgba="0.35 0.38 0.36 1"/>
    <material name="container/house" rgba="0.94 0.94 0.92 1"/>
    <material name="container/window" rgba="0.08 0.12 0.18 1"/>
    <material name="container/funnel" rgba="0.80 0.62 0.12 1"/>
    <material name="container/bronze" rgba="0.72 0.52 0.25 1" specular="0.6" shininess="0.6"/>
    <material name="container/rudder" rgba="0.55 0.12 0.10 1"/>
    <material name="container/box0" rgba="0.70 0.16 0.12 1"/>
    <material name="container/box1" rgba="0.12 0.30 0.60 1"/>
    <material name="container/box2" rgba="0.15 0.45 0.25 1"/>
    <material name="container/box3" rgba="0.85 0.50 0.10 1"/>
    <material name="container/box4" rgba="0.55 0.55 0.58 1"/>
    <material name="container/box5" rgba="0.88 0.88 0.85 1"/>
    <material name="container/box6" rgba="0.45 0.10 0.12 1"/>
    <material name="container/box7" rgba="0.20 0.55 0.65 1"/>
  </asset>

  <!-- Son & Nomoto (1982) hull data mjship applies (mjship.vessels.container.params.ContainerParams;
       units and sources there): main dimensions in SI [m, kg/m^3, m/s^2, m^3], the
       hydrodynamic coefficients non-dimensional (prime system).  Read by
       tests/test_models_xml.py against the Python parameters; MuJoCo does not use them. -->
  <custom>
    <text name="mjship/parameter_set" data="son_nomoto_1982"/>
    <numeric name="mjship/L" data="175.0"/>
    <numeric name="mjship/rho" data="1025.0"/>
    <numeric name="mjship/g" data="9.81"/>
    <numeric name="mjship/nabla" data="21222.0"/>
    <numeric name="mjship/GM" data="0.3"/>
    <numeric name="mjship/B" data="25.4"/>
    <numeric name="mjship/dF" data="8.0"/>
    <numeric name="mjship/dA" data="9.0"/>
    <numeric name="mjship/d" data="8.5"/>
    <numeric name="mjship/KM" data="10.39"/>
    <numeric name="mjship/KB" data="4.6154"/>
    <numeric name="mjship/m" data="0.00792"/>
    <numeric name="mjship/mx" data="0.000238"/>
    <numeric name="mjship/my" data="0.007049"/>
    <numeric name="mjship/Ix" data="1.76e-05"/>
    <numeric name="mjship/Iz" data="0.000456"/>
    <numeric name="mjship/Jx" data="3.4e-06"/>
    <numeric name="mjship/Jz" data="0.000419"/>
    <numeric name="mjship/alpha_y" data="0.05"/>
    <numeric name="mjship/lx" data="0.0313"/>
    <numeric name="mjship/ly" data="0.0313"/>
    <numeric name="mjship/xG" data="0.0"/>
    <numeric name="mjship/Xuu" data="-0.0004226"/>
    <numeric name="mjship/Xvr" data="-0.00311"/>
    <numeric name="mjship/Xrr" data="0.0002"/>
    <numeric name="mjship/Xphiphi" data="-0.0002"/>
    <numeric name="mjship/Xvv" data="-0.00386"/>
    <numeric name="mjship/Kv" data="0.0003026"/>
    <numeric name="mjship/Kr" data="-6.3e-05"/>
    <numeric name="mjship/Kp" data="-7.5e-06"/>
    <numeric name="mjship/Kphi" data="-2.1e-05"/>
    <numeric name="mjship/Kvvv" data="0.002843"/>
    <numeric name="mjship/Krrr" data="-4.62e-05"/>
    <numeric name="mjship/Kvvr" data="-0.000588"/>
    <numeric name="mjship/Kvrr" data="0.0010565"/>
    <numeric name="mjship/Kvvphi" data="-0.0012012"/>
    <numeric name="mjship/Kvphiphi" data="-7.93e-05"/>
    <numeric name="mjship/Krrphi" data="-0.000243"/>
    <numeric name="mjship/Krphiphi" data="3.569e-05"/>
    <numeric name="mjship/Yv" data="-0.0116"/>
    <numeric name="mjship/Yr" data="0.00242"/>
    <numeric name="mjship/Yp" data="0.0"/>
    <numeric name="mjship/Yphi" data="-6.3e-05"/>
    <numeric name="mjship/Yvvv" data="-0.109"/>
    <numeric name="mjship/Yrrr" data="0.00177"/>
    <numeric name="mjship/Yvvr" data="0.0214"/>
    <numeric name="mjship/Yvrr" data="-0.0405"/>
    <numeric name="mjship/Yvvphi" data="0.04605"/>
    <numeric name="mjship/Yvphiphi" data="0.00304"/>
    <numeric name="mjship/Yrrphi" data="0.009325"/>
    <numeric name="mjship/Yrphiphi" data="-0.001368"/>
    <numeric name="mjship/Nv" data="-0.0038545"/>
    <numeric name="mjship/Nr" data="-0.00222"/>
    <numeric name="mjship/Np" data="0.000213"/>
    <numeric name="mjship/Nphi" data="-0.0001424"/>
    <numeric name="mjship/Nvvv" data="0.001492"/>
    <numeric name="mjship/Nrrr" data="-0.00229"/>
    <numeric name="mjship/Nvvr" data="-0.0424"/>
    <numeric name="mjship/Nvrr" data="0.00156"/>
    <numeric name="mjship/Nvvphi" data="-0.019058"/>
    <numeric name="mjship/Nvphiphi" data="-0.0053766"/>
    <numeric name="mjship/Nrrphi" data="-0.0038592"/>
    <numeric name="mjship/Nrphiphi" data="0.0024195"/>
    <numeric name="mjship/AR" data="33.0376"/>
    <numeric name="mjship/Delta" data="1.8219"/>
    <numeric name="mjship/D" data="6.533"/>
    <numeric name="mjship/t" data="0.175"/>
    <numeric name="mjship/kk" data="0.631"/>
    <numeric name="mjship/epsilon" data="0.921"/>
    <numeric name="mjship/xR" data="-0.5"/>
    <numeric name="mjship/wp" data="0.184"/>
    <numeric name="mjship/tau" data="1.09"/>
    <numeric name="mjship/xp" data="-0.526"/>
    <numeric name="mjship/cpv" data="0.0"/>
    <numeric name="mjship/cpr" data="0.0"/>
    <numeric name="mjship/gamma" data="0.088"/>
    <numeric name="mjship/cRr" data="-0.156"/>
    <numeric name="mjship/cRrrr" data="-0.275"/>
    <numeric name="mjship/cRrrv" data="1.96"/>
    <numeric name="mjship/cRX" data="0.71"/>
    <numeric name="mjship/aH" data="0.237"/>
    <numeric name="mjship/zR" data="0.033"/>
    <numeric name="mjship/xH" data="-0.48"/>
    <numeric name="mjship/fujii_a" data="6.13"/>
    <numeric name="mjship/fujii_b" data="2.25"/>
    <numeric name="mjship/kt0" data="0.527"/>
    <numeric name="mjship/kt1" data="-0.455"/>
  </custom>

  <worldbody>
    <!-- The centre of gravity is 1.59 m above the waterline (header). -->
    <body name="container" pos="0 0 1.59" childclass="container">
      <joint name="x" type="slide" axis="1 0 0"/>
      <joint name="y" type="slide" axis="0 1 0"/>
      <joint name="yaw" type="hinge" axis="0 0 1"/>
      <joint name="roll" type="hinge" axis="1 0 0"/>
      <!-- 2.174e7 kg; inertia about the CG [kg m^2] (header). -->
      <inertial pos="0 0 0" mass="2.174e7" diaginertia="1.48e9 3.7e10 3.83e10"/>
      <site name="cg" pos="0 0 0" size="1"/>
      <camera name="chase" mode="trackcom" pos="-230 -170 95" xyaxes="0.594 -0.804 0 0.253 0.187 0.949"/>
      <camera name="beam" mode="trackcom" pos="0 -420 160" xyaxes="1 0 0 0 0.356 0.934"/>

      <frame name="hull_frame" pos="0 0 -1.59">
        <geom name="hull_lower" class="container/visual" type="mesh" mesh="container_hull_lower" material="container/bottom"/>
        <geom name="hull_upper" class="container/visual" type="mesh" mesh="container_hull_upper" material="container/topsides"/>
        <geom name="counter" class="container/visual" type="mesh" mesh="container_counter" material="container/topsides"/>
        <geom name="bulb" class="container/visual" type="ellipsoid" size="6 1.9 2.6" pos="85.5 0 -5.4" material="container/bottom"/>
        <geom name="skeg" class="container/visual" type="box" size="4 0.5 3" pos="-76 0 -5.5" material="container/bottom"/>
        <geom name="deck" class="container/visual" type="box" size="84 12.5 0.25" pos="-6 0 7.5" material="container/deck"/>
        <geom name="forecastle" class="container/visual" type="box" size="6 8 1.2" pos="85 0 8.4" material="container/topsides"/>
        <!-- Accommodation and bridge aft (3/4 aft), funnel behind them. -->
        <geom name="house" class="container/visual" type="box" size="6 10.5 8" pos="-68 0 15.5" material="container/house"/>
        <geom name="bridge" class="container/visual" type="box" size="4.5 12.7 1.6" pos="-66.5 0 25" material="container/house"/>
        <geom name="bridge_windows" class="container/visual" type="box" size="4.55 12.4 0.6" pos="-66.5 0 25.3" material="container/window"/>
        <geom name="house_windows" class="container/visual" type="box" size="6.05 10.2 0.35" pos="-68 0 19" material="container/window"/>
        <geom name="mast" class="container/visual" type="cylinder" size="0.35 4" pos="-66.5 0 30.6" material="container/house"/>
        <geom name="funnel" class="container/visual" type="box" size="3 3.5 6" pos="-80 0 13.5" material="container/funnel"/>
        <geom name="funnel_top" class="container/visual" type="box" size="3.05 3.55 0.7" pos="-80 0 19" material="container/window"/>
        <!-- Container stacks: 40 ft boxes (12.2 m x 2.44 m x 2.6 m) in 11 bays, 3 to 4 tiers. -->
      <geom name="containers_0_0" class="container/visual" type="box" size="6.1 3.90 3.90" pos="-54 -7.80 11.90" material="container/box0"/>
      <geom name="containers_0_1" class="container/visual" type="box" size="6.1 3.90 3.90" pos="-54 0.00 11.90" material="container/box2"/>
      <geom name="containers_0_2" class="container/visual" type="box" size="6.1 3.90 3.90" pos="-54 7.80 11.90" material="container/box4"/>
      <geom name="containers_1_0" class="container/visual" type="box" size="6.1 3.90 5.20" pos="-41 -7.80 13.20" material="container/box3"/>
      <geom name="containers_1_1" class="container/visual" type="box" size="6.1 3.90 5.20" pos="-41 0.00 13.20" material="container/box5"/>
      <geom name="containers_1_2" class="container/visual" type="box" size="6.1 3.90 3.90" pos="-41 7.80 11.90" material="container/box7"/>
      <geom name="containers_2_0" class="container/visual" type="box" size="6.1 3.90 5.20" pos="-28 -7.80 13.20" material="container/box6"/>
      <geom name="containers_2_1" class="container/visual" type="box" size="6.1 3.90 3.90" pos="-28 0.00 11.90" material="container/box0"/>
      <geom name="containers_2_2" class="container/visual" type="box" size="6.1 3.90 5.20" pos="-28 7.80 13.20" material="container/box2"/>
      <geom name="containers_3_0" class="container/visual" type="box" size="6.1 3.90 3.90" pos="-15 -7.80 11.90" material="container/box1"/>
      <geom name="containers_3_1" class="container/visual" type="box" size="6.1 3.90 5.20" pos="-15 0.00 13.20" material="container/box3"/>
      <geom name="containers_3_2" class="container/visual" type="box" size="6.1 3.90 5.20" pos="-15 7.80 13.20" material="container/box5"/>
      <geom name="containers_4_0" class="container/visual" type="box" size="6.1 3.90 5.20" pos="-2 -7.80 13.20" material="container/box4"/>
      <geom name="containers_4_1" class="container/visual" type="box" size="6.1 3.90 5.20" pos="-2 0.00 13.20" material="container/box6"/>
      <geom name="containers_4_2" class="container/visual" type="box" size="6.1 3.90 5.20" pos="-2 7.80 13.20" material="container/box0"/>
      <geom name="containers_5_0" class="container/visual" type="box" size="6.1 3.90 5.20" pos="11 -7.80 13.20" material="container/box7"/>
      <geom name="containers_5_1" class="container/visual" type="box" size="6.1 3.90 5.20" pos="11 0.00 13.20" material="container/box1"/>
      <geom name="containers_5_2" class="container/visual" type="box" size="6.1 3.90 3.90" pos="11 7.80 11.90" material="container/box3"/>
      <geom name="containers_6_0" class="container/visual" type="box" size="6.1 3.90 5.20" pos="24 -7.80 13.20" material="container/box2"/>
      <geom name="containers_6_1" class="container/visual" type="box" size="6.1 3.90 3.90" pos="24 0.00 11.90" material="container/box4"/>
      <geom name="containers_6_2" class="container/visual" type="box" size="6.1 3.90 5.20" pos="24 7.80 13.20" material="container/box6"/>
      <geom name="containers_7_0" class="container/visual" type="box" size="6.1 3.90 3.90" pos="37 -7.80 11.90" material="container/box5"/>
      <geom name="containers_7_1" class="container/visual" type="box" size="6.1 3.90 5.20" pos="37 0.00 13.20" material="container/box7"/>
      <geom name="containers_7_2" class="container/visual" type="box" size="6.1 3.90 5.20" pos="37 7.80 13.20" material="container/box1"/>
      <geom name="containers_8_0" class="container/visual" type="box" size="6.1 3.90 3.90" pos="50 -7.80 11.90" material="container/box0"/>
      <geom name="containers_8_1" class="container/visual" type="box" size="6.1 3.90 3.90" pos="50 0.00 11.90" material="container/box2"/>
      <geom name="containers_8_2" class="container/visual" type="box" size="6.1 3.90 3.90" pos="50 7.80 11.90" material="container/box4"/>
      <geom name="containers_9_0" class="container/visual" type="box" size="6.1 3.90 3.90" pos="63 -7.80 11.90" material="container/box3"/>
      <geom name="containers_9_1" class="container/visual" type="box" size="6.1 3.90 3.90" pos="63 0.00 11.90" material="container/box5"/>
      <geom name="containers_9_2" class="container/visual" type="box" size="6.1 3.90 2.60" pos="63 7.80 10.60" material="container/box7"/>
      <geom name="containers_10_0" class="container/visual" type="box" size="6.1 2.90 2.60" pos="75 -5.80 10.60" material="container/box6"/>
      <geom name="containers_10_1" class="container/visual" type="box" size="6.1 2.90 1.30" pos="75 0.00 9.30" material="container/box0"/>
      <geom name="containers_10_2" class="container/visual" type="box" size="6.1 2.90 2.60" pos="75 5.80 10.60" material="container/box2"/>
      </frame>

      <!-- Rudder: stock 87 m aft of the CG; centre of pressure zR L = 0.033 * 175 = 5.78 m below the
           CG (Son & Nomoto).  Area 33.04 m^2, aspect ratio 1.82: span 7.76 m, chord 4.26 m. -->
      <body name="rudder" pos="-87 0 -5.78">
        <joint name="rudder" type="hinge" axis="0 0 1"/>
        <inertial pos="-1.0 0 0" mass="5e4" diaginertia="3e5 3e5 1e5"/>
        <site name="rudder" pos="-1.0 0 0" size="0.5"/>
        <geom name="rudder_blade" class="container/visual" type="box" size="2.13 0.35 3.88" pos="-1.0 0 0" material="container/rudder"/>
        <geom name="rudder_stock" class="container/visual" type="cylinder" size="0.4 1.2" pos="0 0 4.6" material="container/rudder"/>
      </body>

      <!-- Propeller, diameter D = 6.533 m (Son & Nomoto), shaft 4.9 m below the waterline. -->
      <body name="propeller" pos="-80 0 -6.5">
        <joint name="propeller" type="hinge" axis="1 0 0"/>
        <inertial pos="0 0 0" mass="3e4" diaginertia="1.6e5 8e4 8e4"/>
        <site name="propeller" pos="0 0 0" size="0.5"/>
        <geom name="propeller_hub" class="container/visual" type="cylinder" size="0.7 0.8" euler="0 1.5708 0" material="container/bronze"/>
        <geom name="propeller_blade_0" class="container/visual" type="box" size="0.12 0.75 1.6" pos="0 0 1.75" euler="0.35 0 0" material="container/bronze"/>
        <geom name="propeller_blade_1" class="container/visual" type="box" size="0.12 0.75 1.6" pos="0 -1.75 0" euler="1.9208 0 0" material="container/bronze"/>
        <geom name="propeller_blade_2" class="container/visual" type="box" size="0.12 0.75 1.6" pos="0 0 -1.75" euler="0.35 0 0" material="container/bronze"/>
        <geom name="propeller_blade_3" class="container/visual" type="box" size="0.12 0.75 1.6" pos="0 1.75 0" euler="1.9208 0 0" material="container/bronze"/>
      </body>
    </body>
  </worldbody>

  <actuator>
    <!-- Rudder command delta_c [rad]; ctrlrange = the steering machine's angle limit (set by mjship;
         35 deg here). -->
    <position name="rudder" joint="rudder" kp="3e5" dampratio="1" ctrlrange="-0.610865 0.610865"/>
    <!-- Shaft speed command n_c [rpm]: gear 60 / (2 pi) turns the hinge rate [rad/s] into rpm;
         +-160 rpm (spec "Actuators"; set by mjship from the shaft parameters). -->
    <velocity name="shaft" joint="propeller" kv="1e4" gear="9.549297" ctrlrange="-160 160"/>
  </actuator>

  <keyframe>
    <key name="home" qpos="0 0 0 0 0 0"/>
  </keyframe>
</mujoco>
