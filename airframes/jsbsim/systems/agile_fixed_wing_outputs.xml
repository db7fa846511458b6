<?xml version="1.0"?>
<!--
  PX4 output channel map of the unicontrol agile fixed-wing: Motor1 (propeller), Servo1 (aileron),
  Servo2 (elevator), Servo3 (rudder). Contract with plant/physics.py as in quadrotor_outputs.xml:
  component i of channel "px4_outputs" is output i, named by its PX4 output function, reads
  hil/control[i]. Servo sign convention (Table 1 d vectors): +aileron = right wing lift up /
  left down (rolls left), +elevator = tail force up (pitches nose down), +rudder = tail force
  to the right (yaws nose left).
  Deflection limits: aileron 30, elevator 50, rudder 50 deg = what the controller assumes
  (airframes/agile_fixed_wing.toml, [LC] optimal-control limits); the real aircraft reaches
  52/55/40 deg [GP], so +-1 maps to the same angle on both sides of the link.
  Servo lag 25 ms (E, AIRFRAME-FACTS); rate limits 8.6 / 6.3 / 10.6 rad/s [LM].
  Motor: 0 = idle 1716 rpm, 1 = 6710 rpm [GP], linear in speed; disarmed = stopped.
-->
<system name="agile_fixed_wing_outputs">
  <property value="0">hil/armed</property>
  <property value="0">hil/control[0]</property>
  <property value="0">hil/control[1]</property>
  <property value="0">hil/control[2]</property>
  <property value="0">hil/control[3]</property>
  <property value="1716">params/idle-rpm</property>
  <property value="6710">params/max-rpm</property>
  <property value="0.04">params/motor-tau-s</property>  <!-- motor tau 40 ms (assumed) -->
  <property value="50000">params/slew-rpm_s</property>  <!-- assumed -->
  <property value="0.025">params/servo-tau-s</property>  <!-- servo tau 25 ms (E) -->
  <!-- resting pitch on main gear + tail wheel (C from the contact points below) -->
  <property value="7.65">params/ground-pitch-deg</property>

  <channel name="px4_outputs">
    <fcs_function name="Motor1">
      <function><product><property>hil/armed</property><sum><property>params/idle-rpm</property><product><property>hil/control[0]</property><difference><property>params/max-rpm</property><property>params/idle-rpm</property></difference></product></sum></product></function>
      <output>propulsion/prop/rpm-cmd</output>
    </fcs_function>
    <fcs_function name="Servo1">
      <function><product><property>hil/control[1]</property><value>30</value></product></function>
      <output>fcs/aileron-cmd-deg</output>
    </fcs_function>
    <fcs_function name="Servo2">
      <function><product><property>hil/control[2]</property><value>50</value></product></function>
      <output>fcs/elevator-cmd-deg</output>
    </fcs_function>
    <fcs_function name="Servo3">
      <function><product><property>hil/control[3]</property><value>50</value></product></function>
      <output>fcs/rudder-cmd-deg</output>
    </fcs_function>
  </channel>

  <channel name="actuators">
    <!-- propeller speed: first-order lag tau, slew limit, 0..max rpm -->
    <fcs_function name="propulsion/prop/rpm-prev">
      <function><property>propulsion/prop/rpm</property></function>
    </fcs_function>
    <fcs_function name="propulsion/prop/rpm">
      <function><min><max><sum><property>propulsion/prop/rpm-prev</property><max><min><product><difference><value>1</value><exp><quotient><product><value>-1</value><property>simulation/dt</property></product><max><property>params/motor-tau-s</property><value>0.0001</value></max></quotient></exp></difference><difference><property>propulsion/prop/rpm-cmd</property><property>propulsion/prop/rpm-prev</property></difference></product><product><property>params/slew-rpm_s</property><property>simulation/dt</property></product></min><product><value>-1</value><property>params/slew-rpm_s</property><property>simulation/dt</property></product></max></sum><value>0</value></max><property>params/max-rpm</property></min></function>
    </fcs_function>
    <!-- d rpm / dt (rpm/s) -->
    <fcs_function name="propulsion/prop/rpm-dot">
      <function><quotient><difference><property>propulsion/prop/rpm</property><property>propulsion/prop/rpm-prev</property></difference><max><property>simulation/dt</property><value>1e-06</value></max></quotient></function>
    </fcs_function>
    <!-- aileron servo: lag tau, rate 8.6 rad/s [LM], +-30 deg -->
    <fcs_function name="fcs/aileron-pos-deg-prev">
      <function><property>fcs/aileron-pos-deg</property></function>
    </fcs_function>
    <fcs_function name="fcs/aileron-pos-deg">
      <function><min><max><sum><property>fcs/aileron-pos-deg-prev</property><max><min><product><difference><value>1</value><exp><quotient><product><value>-1</value><property>simulation/dt</property></product><max><property>params/servo-tau-s</property><value>0.0001</value></max></quotient></exp></difference><difference><property>fcs/aileron-cmd-deg</property><property>fcs/aileron-pos-deg-prev</property></difference></product><product><value>492.743708</value><property>simulation/dt</property></product></min><product><value>-1</value><value>492.743708</value><property>simulation/dt</property></product></max></sum><value>-30</value></max><value>30</value></min></function>
    </fcs_function>
    <!-- elevator servo: lag tau, rate 6.3 rad/s [LM], +-50 deg -->
    <fcs_function name="fcs/elevator-pos-deg-prev">
      <function><property>fcs/elevator-pos-deg</property></function>
    </fcs_function>
    <fcs_function name="fcs/elevator-pos-deg">
      <function><min><max><sum><property>fcs/elevator-pos-deg-prev</property><max><min><product><difference><value>1</value><exp><quotient><product><value>-1</value><property>simulation/dt</property></product><max><property>params/servo-tau-s</property><value>0.0001</value></max></quotient></exp></difference><difference><property>fcs/elevator-cmd-deg</property><property>fcs/elevator-pos-deg-prev</property></difference></product><product><value>360.963414</value><property>simulation/dt</property></product></min><product><value>-1</value><value>360.963414</value><property>simulation/dt</property></product></max></sum><value>-50</value></max><value>50</value></min></function>
    </fcs_function>
    <!-- rudder servo: lag tau, rate 10.6 rad/s [LM], +-50 deg -->
    <fcs_function name="fcs/rudder-pos-deg-prev">
      <function><property>fcs/rudder-pos-deg</property></function>
    </fcs_function>
    <fcs_function name="fcs/rudder-pos-deg">
      <function><min><max><sum><property>fcs/rudder-pos-deg-prev</property><max><min><product><difference><value>1</value><exp><quotient><product><value>-1</value><property>simulation/dt</property></product><max><property>params/servo-tau-s</property><value>0.0001</value></max></quotient></exp></difference><difference><property>fcs/rudder-cmd-deg</property><property>fcs/rudder-pos-deg-prev</property></difference></product><product><value>607.335268</value><property>simulation/dt</property></product></min><product><value>-1</value><value>607.335268</value><property>simulation/dt</property></product></max></sum><value>-50</value></max><value>50</value></min></function>
    </fcs_function>
  </channel>
</system>
