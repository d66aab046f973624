<!--
  MikroKopter HexaKopter as flown in the June 2011 baseline system report (Fig. 1, Fig. 7-12):
  six arms, motors, 10x4.5 inch propellers, a perimeter propeller guard, four-leg landing gear
  and the payload (Bumblebee2 stereo camera at the front, 4S 5000 mAh LiPo at the back, onboard
  computer on the balsa ring above the FlightCtrl). Total mass 2.0 kg.

  Frames: the body frame is FLU (x forward, y left, z up) with its origin at the centre of mass G.
  The geometric centre A (centroid of the six rotor hubs, in the propeller plane) lies h = 0.045 m
  above G, as in the report ("G is h in direction k_b from A"). The payload is balanced in x and
  symmetric in y, so G is on the vertical axis through A; camera and battery hang at different
  depths, so the product of inertia I13 (x-z) is non-zero while I12 = I23 = 0.

  Rotor numbering (report eq. (12), (16)), seen from above, angles clockwise from forward:
  rotor1 0 deg (front), rotor2 60, rotor3 120, rotor4 180 (back), rotor5 240, rotor6 300.
  epsilon = +1 for rotors 1, 3, 5 and -1 for 2, 4, 6 (the `epsilon` numeric below).

  Propellers: geoms prop1..prop6 are visual only and belong to the vehicle body (no joints,
  so they add no degrees of freedom). Each is centred on its rotor site with its blade along
  the site's x axis at zero spin angle; a renderer spins it about the site's z axis.
  Physically the propeller of rotor i turns at eps_i * omega_i * omega_rad_s_per_unit about
  the body's DOWN axis k_b (FRD), i.e. about -z of the body FLU frame. See models/README.md.

  Collision: only the four foot spheres collide (contype/conaffinity 1). Everything else has
  contype = conaffinity = 0, so props, guards and payload never generate contacts.
  All physics parameters of the rotor model are in <custom> below (units in the comments).
-->
<mujoco model="hexakopter">
  <default>
    <default class="hexakopter">
      <geom contype="0" conaffinity="0" group="1"/>
      <site group="4" rgba="1 0.2 0.2 1"/>
      <default class="hk_body">
        <geom/>
      </default>
      <default class="hk_prop">
        <geom type="box" size="0.127 0.012 0.0015" density="0" material="hk_prop"/>
      </default>
      <default class="hk_marker">
        <geom type="sphere" size="0.008" density="0" material="hk_marker"/>
      </default>
      <default class="hk_contact">
        <geom contype="1" conaffinity="1" condim="3" friction="1 0.005 0.0001" group="1"
              solref="0.01 1" solimp="0.9 0.95 0.001"/>
      </default>
      <default class="hk_rotor">
        <site type="cylinder" size="0.127 0.001"/>
      </default>
    </default>
  </default>

  <asset>
    <material name="hk_frame" rgba="0.12 0.12 0.12 1"/>
    <material name="hk_arm" rgba="0.15 0.15 0.15 1" specular="0.4"/>
    <material name="hk_arm_front" rgba="0.85 0.1 0.1 1" specular="0.4"/>
    <material name="hk_motor" rgba="0.7 0.7 0.72 1" specular="0.8" shininess="0.6"/>
    <material name="hk_prop" rgba="0.2 0.2 0.22 1"/>
    <material name="hk_pcb" rgba="0.1 0.45 0.15 1"/>
    <material name="hk_computer" rgba="0.2 0.3 0.55 1"/>
    <material name="hk_balsa" rgba="0.85 0.75 0.55 1"/>
    <material name="hk_battery" rgba="0.15 0.3 0.8 1"/>
    <material name="hk_camera" rgba="0.55 0.55 0.58 1" specular="0.5"/>
    <material name="hk_dark" rgba="0.08 0.08 0.08 1"/>
    <material name="hk_guard" rgba="0.95 0.95 0.95 1"/>
    <material name="hk_marker" rgba="0.95 0.95 0.95 1" specular="1" shininess="1" emission="0.3"/>
  </asset>

  <custom>
    <!-- thrust per omega^2 [N / unit^2]; omega in MikroKopter motor units 0-255 (report) -->
    <numeric name="k_F" data="0.00017"/>
    <!-- reaction torque per omega^2 [N m / unit^2]; k_M / k_F = 0.016 m (10x4.5 prop) -->
    <numeric name="k_M" data="2.72e-06"/>
    <!-- rotor drag per (omega * hub speed) [N / (unit m/s)] (report) -->
    <numeric name="lambda_1" data="0.0001"/>
    <!-- eq. (8) lambda_2', CoM-referenced, per (omega * body rate) [N / (unit rad/s)]; 0 = stiff prop -->
    <numeric name="lambda_2_prime" data="0"/>
    <!-- drag moment per (omega * hub speed) [N m / (unit m/s)] -->
    <numeric name="mu_1" data="2e-06"/>
    <!-- CoM-referenced drag moment per (omega * body rate) [N m / (unit rad/s)] -->
    <numeric name="mu_2_prime" data="1e-06"/>
    <!-- motor first-order rate of eq. (15) [1/s] (time constant 50 ms) -->
    <numeric name="k_m" data="20"/>
    <!-- motor setpoint clamp, Gas_Min and Gas_Max [unit] -->
    <numeric name="motor_min" data="8"/>
    <numeric name="motor_max" data="230"/>
    <!-- l_1, centre A to each rotor hub [m] -->
    <numeric name="arm_length" data="0.28"/>
    <!-- arm angle alpha of Fig. 1 [rad] (60 deg: l_2 = l_1 sin alpha, l_3 = l_1 cos alpha) -->
    <numeric name="alpha" data="1.0471975511965976"/>
    <!-- h, centre of mass below the geometric centre A [m] -->
    <numeric name="h" data="0.045"/>
    <!-- spin direction epsilon_i of eq. (2) for rotors 1..6 [-] -->
    <numeric name="epsilon" data="1 -1 1 -1 1 -1"/>
    <!-- propeller radius, for ground effect [m] (10 inch propeller) -->
    <numeric name="prop_radius" data="0.127"/>
    <!-- propeller speed per motor unit at the nominal battery voltage [rad/s / unit] (about 5300 rpm
         at hover): the shaft speed of the rotors' mechanical power k_M omega^2 x speed -->
    <numeric name="omega_rad_s_per_unit" data="4.0"/>
    <!-- the 4S LiPo flight pack (sim/battery.h); see models/README.md for the sources -->
    <!-- cells in series [-] -->
    <numeric name="battery_cells" data="4"/>
    <!-- charge of a full pack [mAh] -->
    <numeric name="battery_capacity_mAh" data="5000"/>
    <!-- series resistance of the pack with its leads [ohm] -->
    <numeric name="battery_internal_resistance_ohm" data="0.05"/>
    <!-- motor and BL-Ctrl efficiency, shaft power / electrical power [-] -->
    <numeric name="battery_efficiency" data="0.7"/>
    <!-- FlightCtrl, BL-Ctrls, onboard computer, camera and radio [A] -->
    <numeric name="battery_avionics_current_A" data="1.0"/>
    <!-- terminal voltage at which k_F holds (rotor speed = motor setpoint) [V]; 4 x 3.7 V -->
    <numeric name="battery_nominal_voltage_V" data="14.8"/>
    <!-- per-cell open-circuit voltage [V] at the states of charge [-] above it (Chen and
         Rincon-Mora 2006, Li-polymer cell) -->
    <numeric name="battery_ocv_soc" data="0 0.05 0.1 0.15 0.2 0.3 0.4 0.5 0.6 0.7 0.8 0.9 1"/>
    <numeric name="battery_ocv_cell_V" data="2.654 3.516 3.675 3.71 3.725 3.748 3.773 3.803 3.841 3.888 3.946 4.017 4.103"/>
  </custom>

  <worldbody>
    <body name="hexakopter" pos="0 0 0.222" childclass="hexakopter">
      <freejoint name="hexakopter_root"/>
      <geom name="frame_plate" class="hk_body" type="cylinder" pos="0 0 0.005" size="0.065 0.004" mass="0.08" material="hk_frame"/>
      <geom name="electronics" class="hk_body" type="box" pos="0 0 0.027" size="0.025 0.025 0.012" mass="0.08" material="hk_pcb"/>
      <geom name="balsa_ring" class="hk_body" type="cylinder" pos="0 0 0.065" size="0.085 0.003" mass="0.02" material="hk_balsa"/>
      <geom name="regulator" class="hk_body" type="box" pos="0 0 0.0725" size="0.02 0.015 0.0045" mass="0.04" material="hk_pcb"/>
      <geom name="ssd" class="hk_body" type="box" pos="0 0 -0.007" size="0.035 0.05 0.004" mass="0.04" material="hk_dark"/>
      <geom name="ranger" class="hk_body" type="box" pos="0.07 0 -0.015" size="0.01 0.02 0.01" mass="0.03" material="hk_dark"/>
      <geom name="stereo_camera" class="hk_body" type="box" pos="0.125 0 -0.043" size="0.018 0.0785 0.024" mass="0.34" material="hk_camera"/>
      <geom name="battery" class="hk_body" type="box" pos="-0.0892 0 -0.035" size="0.075 0.024 0.022" mass="0.5" material="hk_battery"/>
      <geom name="motor1" class="hk_body" type="cylinder" pos="0.28 0 0.023" size="0.0175 0.0135" mass="0.07" material="hk_motor"/>
      <geom name="arm1" class="hk_body" type="capsule" fromto="0.06 0 0.005 0.262 0 0.005" size="0.006" mass="0.022" material="hk_arm_front"/>
      <geom name="motor2" class="hk_body" type="cylinder" pos="0.14 -0.242487 0.023" size="0.0175 0.0135" mass="0.07" material="hk_motor"/>
      <geom name="arm2" class="hk_body" type="capsule" fromto="0.03 -0.051962 0.005 0.131 -0.226899 0.005" size="0.006" mass="0.022" material="hk_arm"/>
      <geom name="motor3" class="hk_body" type="cylinder" pos="-0.14 -0.242487 0.023" size="0.0175 0.0135" mass="0.07" material="hk_motor"/>
      <geom name="arm3" class="hk_body" type="capsule" fromto="-0.03 -0.051962 0.005 -0.131 -0.226899 0.005" size="0.006" mass="0.022" material="hk_arm"/>
      <geom name="motor4" class="hk_body" type="cylinder" pos="-0.28 0 0.023" size="0.0175 0.0135" mass="0.07" material="hk_motor"/>
      <geom name="arm4" class="hk_body" type="capsule" fromto="-0.06 0 0.005 -0.262 0 0.005" size="0.006" mass="0.022" material="hk_arm"/>
      <geom name="motor5" class="hk_body" type="cylinder" pos="-0.14 0.242487 0.023" size="0.0175 0.0135" mass="0.07" material="hk_motor"/>
      <geom name="arm5" class="hk_body" type="capsule" fromto="-0.03 0.051962 0.005 -0.131 0.226899 0.005" size="0.006" mass="0.022" material="hk_arm"/>
      <geom name="motor6" class="hk_body" type="cylinder" pos="0.14 0.242487 0.023" size="0.0175 0.0135" mass="0.07" material="hk_motor"/>
      <geom name="arm6" class="hk_body" type="capsule" fromto="0.03 0.051962 0.005 0.131 0.226899 0.005" size="0.006" mass="0.022" material="hk_arm"/>
      <geom name="guard_ring1" class="hk_body" type="capsule" fromto="0.426939 0.114398 0.045 0.312541 0.312541 0.045" size="0.003" mass="0.003" material="hk_guard"/>
      <geom name="guard_ring2" class="hk_body" type="capsule" fromto="0.312541 0.312541 0.045 0.114398 0.426939 0.045" size="0.003" mass="0.003" material="hk_guard"/>
      <geom name="guard_ring3" class="hk_body" type="capsule" fromto="0.114398 0.426939 0.045 -0.114398 0.426939 0.045" size="0.003" mass="0.003" material="hk_guard"/>
      <geom name="guard_ring4" class="hk_body" type="capsule" fromto="-0.114398 0.426939 0.045 -0.312541 0.312541 0.045" size="0.003" mass="0.003" material="hk_guard"/>
      <geom name="guard_ring5" class="hk_body" type="capsule" fromto="-0.312541 0.312541 0.045 -0.426939 0.114398 0.045" size="0.003" mass="0.003" material="hk_guard"/>
      <geom name="guard_ring6" class="hk_body" type="capsule" fromto="-0.426939 0.114398 0.045 -0.426939 -0.114398 0.045" size="0.003" mass="0.003" material="hk_guard"/>
      <geom name="guard_ring7" class="hk_body" type="capsule" fromto="-0.426939 -0.114398 0.045 -0.312541 -0.312541 0.045" size="0.003" mass="0.003" material="hk_guard"/>
      <geom name="guard_ring8" class="hk_body" type="capsule" fromto="-0.312541 -0.312541 0.045 -0.114398 -0.426939 0.045" size="0.003" mass="0.003" material="hk_guard"/>
      <geom name="guard_ring9" class="hk_body" type="capsule" fromto="-0.114398 -0.426939 0.045 0.114398 -0.426939 0.045" size="0.003" mass="0.003" material="hk_guard"/>
      <geom name="guard_ring10" class="hk_body" type="capsule" fromto="0.114398 -0.426939 0.045 0.312541 -0.312541 0.045" size="0.003" mass="0.003" material="hk_guard"/>
      <geom name="guard_ring11" class="hk_body" type="capsule" fromto="0.312541 -0.312541 0.045 0.426939 -0.114398 0.045" size="0.003" mass="0.003" material="hk_guard"/>
      <geom name="guard_ring12" class="hk_body" type="capsule" fromto="0.426939 -0.114398 0.045 0.426939 0.114398 0.045" size="0.003" mass="0.003" material="hk_guard"/>
      <geom name="guard_strut1" class="hk_body" type="capsule" fromto="0.3 0 0.01 0.426939 0 0.045" size="0.002" mass="0.0025" material="hk_guard"/>
      <geom name="guard_strut2" class="hk_body" type="capsule" fromto="0.15 -0.259808 0.01 0.21347 -0.36974 0.045" size="0.002" mass="0.0025" material="hk_guard"/>
      <geom name="guard_strut3" class="hk_body" type="capsule" fromto="-0.15 -0.259808 0.01 -0.21347 -0.36974 0.045" size="0.002" mass="0.0025" material="hk_guard"/>
      <geom name="guard_strut4" class="hk_body" type="capsule" fromto="-0.3 0 0.01 -0.426939 0 0.045" size="0.002" mass="0.0025" material="hk_guard"/>
      <geom name="guard_strut5" class="hk_body" type="capsule" fromto="-0.15 0.259808 0.01 -0.21347 0.36974 0.045" size="0.002" mass="0.0025" material="hk_guard"/>
      <geom name="guard_strut6" class="hk_body" type="capsule" fromto="0.15 0.259808 0.01 0.21347 0.36974 0.045" size="0.002" mass="0.0025" material="hk_guard"/>
      <geom name="leg1" class="hk_body" type="capsule" fromto="0.06364 0.06364 -0.007 0.113137 0.113137 -0.21" size="0.005" mass="0.01" material="hk_dark"/>
      <geom name="foot1" class="hk_contact" type="sphere" pos="0.113137 0.113137 -0.21" size="0.012" mass="0.002" material="hk_dark"/>
      <geom name="leg2" class="hk_body" type="capsule" fromto="-0.06364 0.06364 -0.007 -0.113137 0.113137 -0.21" size="0.005" mass="0.01" material="hk_dark"/>
      <geom name="foot2" class="hk_contact" type="sphere" pos="-0.113137 0.113137 -0.21" size="0.012" mass="0.002" material="hk_dark"/>
      <geom name="leg3" class="hk_body" type="capsule" fromto="-0.06364 -0.06364 -0.007 -0.113137 -0.113137 -0.21" size="0.005" mass="0.01" material="hk_dark"/>
      <geom name="foot3" class="hk_contact" type="sphere" pos="-0.113137 -0.113137 -0.21" size="0.012" mass="0.002" material="hk_dark"/>
      <geom name="leg4" class="hk_body" type="capsule" fromto="0.06364 -0.06364 -0.007 0.113137 -0.113137 -0.21" size="0.005" mass="0.01" material="hk_dark"/>
      <geom name="foot4" class="hk_contact" type="sphere" pos="0.113137 -0.113137 -0.21" size="0.012" mass="0.002" material="hk_dark"/>
      <geom name="computer" class="hk_body" type="box" pos="0 0 0.090217" size="0.05 0.05 0.012" mass="0.219" material="hk_computer"/>
      <geom name="prop1" class="hk_prop" pos="0.28 0 0.045"/>
      <geom name="prop2" class="hk_prop" pos="0.14 -0.242487 0.045"/>
      <geom name="prop3" class="hk_prop" pos="-0.14 -0.242487 0.045"/>
      <geom name="prop4" class="hk_prop" pos="-0.28 0 0.045"/>
      <geom name="prop5" class="hk_prop" pos="-0.14 0.242487 0.045"/>
      <geom name="prop6" class="hk_prop" pos="0.14 0.242487 0.045"/>
      <geom name="marker1" class="hk_marker" pos="0.426939 0.114398 0.056"/>
      <geom name="marker2" class="hk_marker" pos="-0.114398 0.426939 0.056"/>
      <geom name="marker3" class="hk_marker" pos="-0.312541 -0.312541 0.056"/>
      <geom name="marker4" class="hk_marker" pos="0.03 0.04 0.110217"/>
      <geom name="marker5" class="hk_marker" pos="-0.035 -0.02 0.110217"/>
      <site name="rotor1" class="hk_rotor" pos="0.28 0 0.045"/>
      <site name="rotor2" class="hk_rotor" pos="0.14 -0.242487 0.045"/>
      <site name="rotor3" class="hk_rotor" pos="-0.14 -0.242487 0.045"/>
      <site name="rotor4" class="hk_rotor" pos="-0.28 0 0.045"/>
      <site name="rotor5" class="hk_rotor" pos="-0.14 0.242487 0.045"/>
      <site name="rotor6" class="hk_rotor" pos="0.14 0.242487 0.045"/>
      <!-- FlightCtrl board: the accelerometers and gyros, axes aligned with the body -->
      <site name="imu" pos="0 0 0.039" size="0.01" type="box"/>
      <!-- the stereo camera's optical centre, looking forward -->
      <camera name="stereo" pos="0.143 0 -0.043" xyaxes="0 -1 0 0 0 1" fovy="66"/>
    </body>
  </worldbody>
</mujoco>

