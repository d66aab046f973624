<!--
  The MoCap flight room of the June 2011 report (Section III-A2, Fig. 13-15), as one MJCF model
  that includes the vehicle (models/hexakopter.xml).

  World frame (MuJoCo): x = north, y = west, z = up; the origin is the MoCap origin on the floor.
  NED is n = x, e = -y, d = -z (converted once, in the Ground Station emulator's Cortex stage).
  Room: 10 m (north-south) x 7 m (east-west) x 4 m. The flyable volume (well covered by the eight
  cameras) is x, y in [-2, 2] m, height 0 to 2.5 m; it is marked by tape on the floor and drawn
  as a translucent box (visual only, geom group 2, never collides).

  MoCap cameras mocap1..mocap8 (named MJCF cameras, usable for rendering): cameras 1-4 along the
  top of the south wall (x = -4.85), left to right as seen facing south (so from east to west);
  cameras 5-8 along the north wall (x = +4.85), left to right facing north (from west to east).
  All look at the centre of the flyable volume, 1 m above the floor. Extra render cameras:
  `top` (straight down, north up and east to the right) and `overview` (south-east corner).

  Collision: only the predefined pairs below are tested (option collision="predefined"): the
  vehicle's four foot spheres against the floor. This keeps a physics step cheap (no geom-pair
  search over the ~80 visual geoms). The walls are visual; the flyable volume ends 2.9 m from
  the nearest wall, and leaving the room is a scenario failure, not a collision to simulate.
  Every geom also has contype = conaffinity = 0 except the feet and the floor, so switching to
  collision="all" gives the same contacts.
-->
<mujoco model="mocap_room">
  <!-- gravity: standard gravity (9.80665 m/s^2) to three digits, the one value of g in the
       simulator (World::gravity_m_s2() reads it for the physics, the hover start and the
       emulated board's 1 g); hexfsw's vehicle.g_m_s2 in fsw/config/default.yaml has the
       same value, which a test checks. -->
  <option timestep="0.001" integrator="Euler" gravity="0 0 -9.81" collision="predefined"/>

  <visual>
    <global offwidth="1280" offheight="720" fovy="45"/>
    <quality shadowsize="2048" offsamples="4"/>
    <headlight ambient="0.25 0.25 0.25" diffuse="0.35 0.35 0.35" specular="0.1 0.1 0.1"/>
    <map znear="0.01" zfar="40"/>
  </visual>

  <statistic center="0 0 1" extent="5"/>

  <default>
    <default class="room_visual">
      <geom contype="0" conaffinity="0" group="2" density="0"/>
    </default>
    <default class="room_wall">
      <geom contype="0" conaffinity="0" group="0"/>
    </default>
    <default class="room_solid">
      <geom contype="1" conaffinity="1" condim="3" friction="1 0.005 0.0001" group="0"
            solref="0.01 1" solimp="0.9 0.95 0.001"/>
    </default>
  </default>

  <asset>
    <texture name="floor_tex" type="2d" builtin="checker" rgb1="0.42 0.42 0.44" rgb2="0.36 0.36 0.38"
             width="512" height="512"/>
    <material name="floor" texture="floor_tex" texrepeat="10 7" texuniform="false" reflectance="0.05"/>
    <material name="wall" rgba="0.82 0.8 0.76 1"/>
    <material name="tape" rgba="0.05 0.05 0.05 1"/>
    <material name="volume" rgba="0.2 0.75 0.3 0.07"/>
    <material name="camera_body" rgba="0.1 0.1 0.12 1"/>
    <texture name="sky" type="skybox" builtin="gradient" rgb1="0.3 0.3 0.35" rgb2="0.05 0.05 0.08" width="256" height="256"/>
  </asset>

  <include file="hexakopter.xml"/>

  <!-- foot-floor contact: soft, critically damped (solref 0.01 s, damping ratio 1) so landings
       neither bounce nor sink (static penetration below 0.1 mm) -->
  <contact>
    <pair geom1="foot1" geom2="floor" condim="3" friction="1 1 0.005 0.0001 0.0001" solref="0.01 1" solimp="0.9 0.95 0.001"/>
    <pair geom1="foot2" geom2="floor" condim="3" friction="1 1 0.005 0.0001 0.0001" solref="0.01 1" solimp="0.9 0.95 0.001"/>
    <pair geom1="foot3" geom2="floor" condim="3" friction="1 1 0.005 0.0001 0.0001" solref="0.01 1" solimp="0.9 0.95 0.001"/>
    <pair geom1="foot4" geom2="floor" condim="3" friction="1 1 0.005 0.0001 0.0001" solref="0.01 1" solimp="0.9 0.95 0.001"/>
  </contact>

  <worldbody>
    <light name="key" pos="0 0 3.9" dir="0 0 -1" directional="false" cutoff="75" exponent="2"
           diffuse="0.55 0.55 0.55" specular="0.2 0.2 0.2" castshadow="true"/>
    <light name="fill_south" pos="-3.5 0 3.8" dir="0.6 0 -0.8" diffuse="0.3 0.3 0.3" specular="0 0 0" castshadow="false"/>
    <light name="fill_north" pos="3.5 0 3.8" dir="-0.6 0 -0.8" diffuse="0.3 0.3 0.3" specular="0 0 0" castshadow="false"/>

    <!-- floor at z = 0 (collides; plane geoms are infinite for collision) -->
    <geom name="floor" class="room_solid" type="plane" size="5 3.5 0.1" material="floor"/>
    <!-- walls, 0.1 m thick, outside the 10 x 7 m interior (visual, see the collision note above) -->
    <geom name="wall_south" class="room_wall" type="box" pos="-5.05 0 2" size="0.05 3.6 2" material="wall"/>
    <geom name="wall_north" class="room_wall" type="box" pos="5.05 0 2" size="0.05 3.6 2" material="wall"/>
    <geom name="wall_east" class="room_wall" type="box" pos="0 -3.55 2" size="5.1 0.05 2" material="wall"/>
    <geom name="wall_west" class="room_wall" type="box" pos="0 3.55 2" size="5.1 0.05 2" material="wall"/>

    <!-- the flyable volume: tape on the floor and a translucent box -->
    <geom name="flyable_volume" class="room_visual" type="box" pos="0 0 1.25" size="2 2 1.25" material="volume"/>
    <geom name="tape_south" class="room_visual" type="box" pos="-2 0 0.001" size="0.025 2.025 0.001" material="tape"/>
    <geom name="tape_north" class="room_visual" type="box" pos="2 0 0.001" size="0.025 2.025 0.001" material="tape"/>
    <geom name="tape_east" class="room_visual" type="box" pos="0 -2 0.001" size="2.025 0.025 0.001" material="tape"/>
    <geom name="tape_west" class="room_visual" type="box" pos="0 2 0.001" size="2.025 0.025 0.001" material="tape"/>

    <!-- the eight MoCap cameras and their housings -->
    <camera name="mocap1" pos="-4.85 -2.7 3.3" xyaxes="0.4864 -0.8737 0 0.3345 0.1862 0.9238" fovy="56"/>
    <geom name="mocap1_body" class="room_visual" type="box" pos="-4.9146 -2.7359 3.3306" xyaxes="0.4864 -0.8737 0 0.3345 0.1862 0.9238" size="0.06 0.06 0.05" material="camera_body"/>
    <camera name="mocap2" pos="-4.85 -0.9 3.3" xyaxes="0.1825 -0.9832 0 0.4155 0.0771 0.9063" fovy="56"/>
    <geom name="mocap2_body" class="room_visual" type="box" pos="-4.9213 -0.9132 3.3338" xyaxes="0.1825 -0.9832 0 0.4155 0.0771 0.9063" size="0.06 0.06 0.05" material="camera_body"/>
    <camera name="mocap3" pos="-4.85 0.9 3.3" xyaxes="-0.1825 -0.9832 0 0.4155 -0.0771 0.9063" fovy="56"/>
    <geom name="mocap3_body" class="room_visual" type="box" pos="-4.9213 0.9132 3.3338" xyaxes="-0.1825 -0.9832 0 0.4155 -0.0771 0.9063" size="0.06 0.06 0.05" material="camera_body"/>
    <camera name="mocap4" pos="-4.85 2.7 3.3" xyaxes="-0.4864 -0.8737 0 0.3345 -0.1862 0.9238" fovy="56"/>
    <geom name="mocap4_body" class="room_visual" type="box" pos="-4.9146 2.7359 3.3306" xyaxes="-0.4864 -0.8737 0 0.3345 -0.1862 0.9238" size="0.06 0.06 0.05" material="camera_body"/>
    <camera name="mocap5" pos="4.85 2.7 3.3" xyaxes="-0.4864 0.8737 0 -0.3345 -0.1862 0.9238" fovy="56"/>
    <geom name="mocap5_body" class="room_visual" type="box" pos="4.9146 2.7359 3.3306" xyaxes="-0.4864 0.8737 0 -0.3345 -0.1862 0.9238" size="0.06 0.06 0.05" material="camera_body"/>
    <camera name="mocap6" pos="4.85 0.9 3.3" xyaxes="-0.1825 0.9832 0 -0.4155 -0.0771 0.9063" fovy="56"/>
    <geom name="mocap6_body" class="room_visual" type="box" pos="4.9213 0.9132 3.3338" xyaxes="-0.1825 0.9832 0 -0.4155 -0.0771 0.9063" size="0.06 0.06 0.05" material="camera_body"/>
    <camera name="mocap7" pos="4.85 -0.9 3.3" xyaxes="0.1825 0.9832 0 -0.4155 0.0771 0.9063" fovy="56"/>
    <geom name="mocap7_body" class="room_visual" type="box" pos="4.9213 -0.9132 3.3338" xyaxes="0.1825 0.9832 0 -0.4155 0.0771 0.9063" size="0.06 0.06 0.05" material="camera_body"/>
    <camera name="mocap8" pos="4.85 -2.7 3.3" xyaxes="0.4864 0.8737 0 -0.3345 0.1862 0.9238" fovy="56"/>
    <geom name="mocap8_body" class="room_visual" type="box" pos="4.9146 -2.7359 3.3306" xyaxes="0.4864 0.8737 0 -0.3345 0.1862 0.9238" size="0.06 0.06 0.05" material="camera_body"/>

    <!-- render cameras -->
    <camera name="top" pos="0 0 3.9" xyaxes="0 -1 0 1 0 0" fovy="70"/>
    <camera name="overview" pos="-4.5 -3.2 2.8" xyaxes="0.5795 -0.815 0 0.2775 0.1974 0.9402" fovy="60"/>
  </worldbody>
</mujoco>
