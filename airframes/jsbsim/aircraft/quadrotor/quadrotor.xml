<?xml version="1.0"?>
<!--
  Spiri-class X quadrotor for the unicontrol plant (Bulka & Nahon, Sect. 4.2.1 and 5; Tables 1-2).

  Sources (keys as in ../shared/AIRFRAME-FACTS.md):
    Table N   the paper (../shared/seed/unified-control-paper.txt)
    [RC]      McGill-AML RecoveryControl-MATLABSimulator initparams_spiri.m (figures only)
    [IRIS]    PX4 gazebo-classic iris.sdf (comparison vehicle)
    [SIHp]    PX4 SIH parameters (comparison vehicle)
    "assumed: why" where no source has the figure.

  Frames: JSBSim structural frame for locations (x aft, y right, z up, metres); body frame FRD
  for force/moment directions. CG at the structural origin.

  The rotors are JSBSim external forces and moments (no JSBSim engine); their speeds come from
  systems/quadrotor_rotors.xml. The PX4 output channel map is the channel "px4_outputs" in
  systems/quadrotor_outputs.xml (Motor1..Motor4, PX4 airframe 1001 order).
-->
<fdm_config name="quadrotor" version="2.0" release="ALPHA">

  <fileheader>
    <author>unicontrol plant</author>
    <filecreationdate>2025-01-01</filecreationdate>
    <version>1.0</version>
    <description>Spiri-class X quadrotor, 1.02 kg, rotors as external forces</description>
  </fileheader>

  <metrics>
    <!-- Reference values only used by JSBSim's bookkeeping (no aero coefficients use them). -->
    <wingarea unit="M2"> 0.05 </wingarea>   <!-- assumed: top-view body area -->
    <wingspan unit="M"> 0.46 </wingspan>    <!-- C: 2 x 0.1626 x sqrt(2) motor-to-motor -->
    <chord unit="M"> 0.10 </chord>          <!-- assumed -->
    <location name="AERORP" unit="M"> <x> 0 </x> <y> 0 </y> <z> 0 </z> </location>
    <location name="EYEPOINT" unit="M"> <x> 0 </x> <y> 0 </y> <z> 0 </z> </location>
    <location name="VRP" unit="M"> <x> 0 </x> <y> 0 </y> <z> 0 </z> </location>
  </metrics>

  <mass_balance>
    <!-- Mass: Table 2 (1.02 kg). [RC] gives 0.933 kg for the same vehicle; the knob mass_kg can
         select it. Inertia: [RC] (measured for the 0.933 kg vehicle); Ixz -5.3e-5 [RC] omitted
         because its sign convention is not stated (it is < 1% of Izz). -->
    <emptywt unit="KG"> 1.02 </emptywt>
    <ixx unit="KG*M2"> 0.008737 </ixx>
    <iyy unit="KG*M2"> 0.008988 </iyy>
    <izz unit="KG*M2"> 0.017143 </izz>
    <ixy unit="KG*M2"> 0 </ixy>
    <ixz unit="KG*M2"> 0 </ixz>
    <iyz unit="KG*M2"> 0 </iyz>
    <location name="CG" unit="M"> <x> 0 </x> <y> 0 </y> <z> 0 </z> </location>
  </mass_balance>

  <ground_reactions>
    <!-- Four landing feet, assumed 0.07 m below the CG under the arms (Spiri has short legs
         under the motors; no public figure). Springs: 2500 N/m per foot gives 1 mm static
         compression and a 16 Hz bounce mode, well resolved at 1 kHz; damping 45 N s/m per foot
         is ~50% critical (C: 2 sqrt(4 k m) = 200 N s/m total). Friction: assumed rubber feet on
         grass/ground, static 0.8 / dynamic 0.5. -->
    <contact type="STRUCTURE" name="foot_front_right">
      <location unit="M"> <x> -0.11 </x> <y> 0.11 </y> <z> -0.07 </z> </location>
      <static_friction> 0.8 </static_friction>
      <dynamic_friction> 0.5 </dynamic_friction>
      <spring_coeff unit="N/M"> 2500 </spring_coeff>
      <damping_coeff unit="N/M/SEC"> 45 </damping_coeff>
    </contact>
    <contact type="STRUCTURE" name="foot_rear_left">
      <location unit="M"> <x> 0.11 </x> <y> -0.11 </y> <z> -0.07 </z> </location>
      <static_friction> 0.8 </static_friction>
      <dynamic_friction> 0.5 </dynamic_friction>
      <spring_coeff unit="N/M"> 2500 </spring_coeff>
      <damping_coeff unit="N/M/SEC"> 45 </damping_coeff>
    </contact>
    <contact type="STRUCTURE" name="foot_front_left">
      <location unit="M"> <x> -0.11 </x> <y> -0.11 </y> <z> -0.07 </z> </location>
      <static_friction> 0.8 </static_friction>
      <dynamic_friction> 0.5 </dynamic_friction>
      <spring_coeff unit="N/M"> 2500 </spring_coeff>
      <damping_coeff unit="N/M/SEC"> 45 </damping_coeff>
    </contact>
    <contact type="STRUCTURE" name="foot_rear_right">
      <location unit="M"> <x> 0.11 </x> <y> 0.11 </y> <z> -0.07 </z> </location>
      <static_friction> 0.8 </static_friction>
      <dynamic_friction> 0.5 </dynamic_friction>
      <spring_coeff unit="N/M"> 2500 </spring_coeff>
      <damping_coeff unit="N/M/SEC"> 45 </damping_coeff>
    </contact>
    <!-- Top of the rotor disks, so the vehicle rests on something when upside down. -->
    <contact type="STRUCTURE" name="top_front">
      <location unit="M"> <x> -0.16 </x> <y> 0 </y> <z> 0.05 </z> </location>
      <static_friction> 0.8 </static_friction>
      <dynamic_friction> 0.5 </dynamic_friction>
      <spring_coeff unit="N/M"> 2500 </spring_coeff>
      <damping_coeff unit="N/M/SEC"> 45 </damping_coeff>
    </contact>
    <contact type="STRUCTURE" name="top_rear">
      <location unit="M"> <x> 0.16 </x> <y> 0 </y> <z> 0.05 </z> </location>
      <static_friction> 0.8 </static_friction>
      <dynamic_friction> 0.5 </dynamic_friction>
      <spring_coeff unit="N/M"> 2500 </spring_coeff>
      <damping_coeff unit="N/M/SEC"> 45 </damping_coeff>
    </contact>
  </ground_reactions>

  <!-- What the software Pixhawk takes from this model for itself (plant/pixhawk_airframe.py), never from
       the controller's airframes/*.toml: MAV_TYPE, and the nominal figures its Hold/Land controller is
       tuned with — mass and inertia (as <mass_balance>), k_t and k_q (Table 1, as quadrotor_rotors.xml),
       the motor range (as quadrotor_outputs.xml), and per rotor its output, position (body FRD, Table 1
       r1..r4) and the sign of its reaction torque about +z_b (Eq. 66: rotors 1, 2 +z; 3, 4 -z). The
       mismatch knobs change the physics, not these. -->
  <system name="pixhawk_airframe">
    <property value="2">pixhawk/mav-type</property>  <!-- MAV_TYPE_QUADROTOR -->
    <property value="1.02">pixhawk/mass-kg</property>
    <property value="0.008737">pixhawk/ixx-kgm2</property>
    <property value="0.008988">pixhawk/iyy-kgm2</property>
    <property value="0.017143">pixhawk/izz-kgm2</property>
    <property value="6.91e-8">pixhawk/kt-N_rpm2</property>
    <property value="1.12e-9">pixhawk/kq-Nm_rpm2</property>
    <property value="3000">pixhawk/idle-rpm</property>
    <property value="10244.5">pixhawk/max-rpm</property>
    <property value="0">pixhawk/rotor[0]/output</property> <property value="0.1626">pixhawk/rotor[0]/x-m</property>
    <property value="0.1626">pixhawk/rotor[0]/y-m</property> <property value="1">pixhawk/rotor[0]/yaw-sign</property>
    <property value="1">pixhawk/rotor[1]/output</property> <property value="-0.1626">pixhawk/rotor[1]/x-m</property>
    <property value="-0.1626">pixhawk/rotor[1]/y-m</property> <property value="1">pixhawk/rotor[1]/yaw-sign</property>
    <property value="2">pixhawk/rotor[2]/output</property> <property value="0.1626">pixhawk/rotor[2]/x-m</property>
    <property value="-0.1626">pixhawk/rotor[2]/y-m</property> <property value="-1">pixhawk/rotor[2]/yaw-sign</property>
    <property value="3">pixhawk/rotor[3]/output</property> <property value="-0.1626">pixhawk/rotor[3]/x-m</property>
    <property value="0.1626">pixhawk/rotor[3]/y-m</property> <property value="-1">pixhawk/rotor[3]/yaw-sign</property>
  </system>

  <system file="quadrotor_outputs"/>
  <system file="quadrotor_rotors"/>

  <external_reactions>
    <!-- Rotor thrust along body -z (Table 1: f_b = [0,0,-1]) at the Table 1 positions
         r1..r4 (FRD) = structural (-x, y, -z). Magnitude in lbf (1 N = 0.2248089 lbf). -->
    <force name="rotor1" frame="BODY">
      <function><product><property>propulsion/rotor[0]/thrust-N</property><value>0.2248089</value></product></function>
      <location unit="M"> <x> -0.1626 </x> <y> 0.1626 </y> <z> 0 </z> </location>
      <direction> <x> 0 </x> <y> 0 </y> <z> -1 </z> </direction>
    </force>
    <force name="rotor2" frame="BODY">
      <function><product><property>propulsion/rotor[1]/thrust-N</property><value>0.2248089</value></product></function>
      <location unit="M"> <x> 0.1626 </x> <y> -0.1626 </y> <z> 0 </z> </location>
      <direction> <x> 0 </x> <y> 0 </y> <z> -1 </z> </direction>
    </force>
    <force name="rotor3" frame="BODY">
      <function><product><property>propulsion/rotor[2]/thrust-N</property><value>0.2248089</value></product></function>
      <location unit="M"> <x> -0.1626 </x> <y> -0.1626 </y> <z> 0 </z> </location>
      <direction> <x> 0 </x> <y> 0 </y> <z> -1 </z> </direction>
    </force>
    <force name="rotor4" frame="BODY">
      <function><product><property>propulsion/rotor[3]/thrust-N</property><value>0.2248089</value></product></function>
      <location unit="M"> <x> 0.1626 </x> <y> 0.1626 </y> <z> 0 </z> </location>
      <direction> <x> 0 </x> <y> 0 </y> <z> -1 </z> </direction>
    </force>

    <!-- Reaction torques of all four rotors about body z (Eq. 66 signs: rotors 1,2 +z, 3,4 -z)
         plus spin-up reaction and gyroscopic torque: computed in systems/quadrotor_rotors.xml
         in N m, converted to lbf ft (1 N m = 0.7375621 lbf ft). -->
    <moment name="rotor_moment_l" frame="BODY">
      <function><product><property>propulsion/rotors/moment-l-Nm</property><value>0.7375621</value></product></function>
      <direction> <x> 1 </x> <y> 0 </y> <z> 0 </z> </direction>
    </moment>
    <moment name="rotor_moment_m" frame="BODY">
      <function><product><property>propulsion/rotors/moment-m-Nm</property><value>0.7375621</value></product></function>
      <direction> <x> 0 </x> <y> 1 </y> <z> 0 </z> </direction>
    </moment>
    <moment name="rotor_moment_n" frame="BODY">
      <function><product><property>propulsion/rotors/moment-n-Nm</property><value>0.7375621</value></product></function>
      <direction> <x> 0 </x> <y> 0 </y> <z> 1 </z> </direction>
    </moment>

    <!-- Rotor drag (blade flapping / H-force): in-plane force against the in-plane air velocity,
         proportional to the summed rotor speed. Coefficient 1.75e-4 N/((rad/s)(m/s)) per rotor
         from [IRIS] (10-inch props); the Spiri's 8-inch props would give somewhat less (assumed
         same order). Computed in systems/quadrotor_rotors.xml. -->
    <force name="rotor_drag_x" frame="BODY">
      <function><product><property>propulsion/rotors/drag-x-N</property><value>0.2248089</value></product></function>
      <location unit="M"> <x> 0 </x> <y> 0 </y> <z> 0 </z> </location>
      <direction> <x> 1 </x> <y> 0 </y> <z> 0 </z> </direction>
    </force>
    <force name="rotor_drag_y" frame="BODY">
      <function><product><property>propulsion/rotors/drag-y-N</property><value>0.2248089</value></product></function>
      <location unit="M"> <x> 0 </x> <y> 0 </y> <z> 0 </z> </location>
      <direction> <x> 0 </x> <y> 1 </y> <z> 0 </z> </direction>
    </force>
  </external_reactions>

  <aerodynamics>
    <!-- Body drag, quasi-isotropic: D = qbar * CdA, CdA = 0.012 m^2 = 0.1292 ft^2 (assumed: ~0.06 m^2
         frontal area x Cd 0.2 for a small quad body with arms; the controller's airframe file
         assumes 0.01 m^2 — a deliberate small mismatch). Rotational damping: 2e-3 N m s/rad per
         axis (assumed: a tenth of the PX4 SIH figure KDW 0.025 [SIHp], which is for a larger
         airframe; mostly from rotor inflow changes). -->
    <axis name="DRAG">
      <function name="aero/force/body_drag">
        <product>
          <property>aero/qbar-psf</property>
          <property>params/body-cda-ft2</property>
        </product>
      </function>
    </axis>
    <axis name="ROLL">
      <function name="aero/moment/roll_damping">
        <product><value>-0.0014751</value><property>velocities/p-aero-rad_sec</property></product>
      </function>
    </axis>
    <axis name="PITCH">
      <function name="aero/moment/pitch_damping">
        <product><value>-0.0014751</value><property>velocities/q-aero-rad_sec</property></product>
      </function>
    </axis>
    <axis name="YAW">
      <function name="aero/moment/yaw_damping">
        <product><value>-0.0014751</value><property>velocities/r-aero-rad_sec</property></product>
      </function>
    </axis>
  </aerodynamics>

</fdm_config>
