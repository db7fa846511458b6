"""Write the agile fixed-wing JSBSim files from afw_model.py (see its docstring):

    python airframes/jsbsim/tools/gen_agile_fixed_wing.py
"""

from __future__ import annotations

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from afw_model import (  # noqa: E402
    CQ_J, CT_J, N2LBF, NM2LBFFT, ROOT, SERVOS, STRIP_NOTES, STRIPS, SWIRL_EFFICIENCY, SWIRL_RADIUS_M, TAU, flap_table,
    strip_xml,
)
from xmlgen import first_order, fn, prop, val  # noqa: E402

PROP_D = 0.254          # [LG] 10-inch propeller
PROP_X = 0.25           # Table 1 r_1 = [0.25, 0, 0]
DISK_A = 3.14159265 * (PROP_D / 2) ** 2   # C: 0.05067 m^2 ([GC] uses 0.0507)
IDLE_RPM, MAX_RPM = 1716.0, 6710.0        # [GP] motor speed range
MOTOR_TAU = 0.040       # assumed: no public figure; 10-inch prop (5e-5 kg m^2 [LF]) on a small outrunner
SLEW = 50000.0          # assumed rpm/s
ROTOR_I = 5e-5          # [LF] rotor inertia kg m^2
SERVO_TAU = 0.025       # E: AIRFRAME-FACTS "use tau 20-30 ms"


def loc(r, unit="M"):
    x, y, z = r  # FRD body -> JSBSim structural (x aft, y right, z up), CG at the origin
    return f'<location unit="{unit}"> <x> {-x:g} </x> <y> {y:g} </y> <z> {-z:g} </z> </location>'


def outputs_xml() -> str:
    s = ['<?xml version="1.0"?>\n<!--\n  PX4 output channel map of the unicontrol agile fixed-wing: Motor1 (propeller), Servo1 (aileron),\n'
         '  Servo2 (elevator), Servo3 (rudder). Contract with plant/physics/model.py as in quadrotor_outputs.xml:\n'
         '  component i of channel "px4_outputs" is output i, named by its PX4 output function, reads\n'
         '  hil/control[i]. Servo sign convention (Table 1 d vectors): +aileron = right wing lift up /\n'
         '  left down (rolls left), +elevator = tail force up (pitches nose down), +rudder = tail force\n'
         '  to the right (yaws nose left).\n'
         '  Deflection limits: aileron 30, elevator 50, rudder 50 deg = what the controller assumes\n'
         '  (airframes/agile_fixed_wing.toml, [LC] optimal-control limits); the real aircraft reaches\n'
         '  52/55/40 deg [GP], so +-1 maps to the same angle on both sides of the link.\n'
         '  Servo lag 25 ms (E, AIRFRAME-FACTS); rate limits 8.6 / 6.3 / 10.6 rad/s [LM].\n'
         '  Motor: 0 = idle 1716 rpm, 1 = 6710 rpm [GP], linear in speed; disarmed = stopped.\n-->\n'
         '<system name="agile_fixed_wing_outputs">\n  <property value="0">hil/armed</property>\n']
    for i in range(4):
        s.append(f'  <property value="0">hil/control[{i}]</property>\n')
    s.append(f'  <property value="{IDLE_RPM:g}">params/idle-rpm</property>\n'
             f'  <property value="{MAX_RPM:g}">params/max-rpm</property>\n'
             f'  <property value="{MOTOR_TAU:g}">params/motor-tau-s</property>'
             f'  <!-- motor tau {MOTOR_TAU * 1000:g} ms (assumed) -->\n'
             f'  <property value="{SLEW:g}">params/slew-rpm_s</property>  <!-- assumed -->\n'
             f'  <property value="{SERVO_TAU:g}">params/servo-tau-s</property>'
             f'  <!-- servo tau {SERVO_TAU * 1000:g} ms (E) -->\n'
             '  <!-- resting pitch on main gear + tail wheel (C from the contact points below) -->\n'
             '  <property value="7.65">params/ground-pitch-deg</property>\n\n  <channel name="px4_outputs">\n')
    s.append('    <fcs_function name="Motor1">\n      <function><product>' + prop('hil/armed')
             + '<sum>' + prop('params/idle-rpm') + '<product>' + prop('hil/control[0]')
             + '<difference>' + prop('params/max-rpm') + prop('params/idle-rpm')
             + '</difference></product></sum></product></function>\n'
             '      <output>propulsion/prop/rpm-cmd</output>\n    </fcs_function>\n')
    for i, (name, func, dmax, _rate) in enumerate(SERVOS, start=1):
        s.append(f'    <fcs_function name="{func}">\n      <function><product>{prop(f"hil/control[{i}]")}'
                 f'{val(dmax)}</product></function>\n      <output>fcs/{name}-cmd-deg</output>\n    </fcs_function>\n')
    s.append('  </channel>\n\n  <channel name="actuators">\n')
    s.append(first_order("propulsion/prop/rpm", "propulsion/prop/rpm-cmd", prop("params/motor-tau-s"),
                         prop("params/slew-rpm_s"), val(0), prop("params/max-rpm"),
                         "propeller speed: first-order lag tau, slew limit, 0..max rpm"))
    s.append(fn("propulsion/prop/rpm-dot", f"<quotient><difference>{prop('propulsion/prop/rpm')}"
                f"{prop('propulsion/prop/rpm-prev')}</difference><max>{prop('simulation/dt')}{val(1e-6)}</max></quotient>",
                "d rpm / dt (rpm/s)"))
    for name, _func, dmax, rate in SERVOS:
        s.append(first_order(f"fcs/{name}-pos-deg", f"fcs/{name}-cmd-deg", prop("params/servo-tau-s"),
                             val(rate * 57.29578), val(-dmax), val(dmax),
                             f"{name} servo: lag tau, rate {rate} rad/s [LM], +-{dmax:g} deg"))
    s.append('  </channel>\n</system>\n')
    return "".join(s)


def aero_xml() -> str:
    s = ['<?xml version="1.0"?>\n<!--\n  Aerodynamics and propeller of the unicontrol agile fixed-wing, generated by\n'
         '  tools/gen_agile_fixed_wing.py (model description in tools/afw_model.py). Units: SI inside\n'
         '  (N, m, m/s, kg/m^3); the external_reactions convert to lbf and lbf ft.\n']
    for k, v in STRIP_NOTES.items():
        s.append(f"  {k}: {v}\n")
    s.append(f'  Flap effectiveness: thin-airfoil tau (C) aileron {TAU["aileron"]:.3f}, elevator'
             f' {TAU["elevator"]:.3f}, rudder {TAU["rudder"]:.3f} x viscous eta 0.582 (0 deg) -> 0.333 (70 deg) [LA].\n'
             '-->\n<system name="agile_fixed_wing_aero">\n'
             '  <property value="1.0">params/thrust-scale</property>\n'
             '  <property value="1.0">params/torque-scale</property>\n'
             '  <property value="1.0">params/control-scale</property>  <!-- surface effectiveness knob -->\n'
             '  <property value="1.0">params/aileron-scale</property>   <!-- per-surface knobs -->\n'
             '  <property value="1.0">params/elevator-scale</property>\n'
             '  <property value="1.0">params/rudder-scale</property>\n'
             '  <property value="1.0">params/slipstream-scale</property>\n'
             '  <property value="1.0">params/drag-scale</property>  <!-- gear drag knob -->\n'
             f'  <property value="{ROTOR_I:g}">params/rotor-inertia-kgm2</property>  <!-- [LF] -->\n\n'
             '  <channel name="propeller">\n')
    s.append(fn("aero/jet/rho-kgm3", f"<product>{prop('atmosphere/rho-slugs_ft3')}{val(515.3788)}</product>"))
    s.append(fn("aero/jet/u-ms", f"<product>{prop('velocities/u-aero-fps')}{val(0.3048)}</product>"))
    s.append(fn("propulsion/prop/n-rps", f"<product>{prop('propulsion/prop/rpm')}{val(1 / 60)}</product>"))
    s.append(fn("propulsion/prop/J", f"<quotient>{prop('aero/jet/u-ms')}<max><product>{prop('propulsion/prop/n-rps')}"
                f"{val(PROP_D)}</product>{val(0.05)}</max></quotient>", "advance ratio J = u / (n D)"))
    ct = "".join(f"          {0.1 * i:.1f} {c:.4f}\n" for i, c in enumerate(CT_J))
    cq = "".join(f"          {0.1 * i:.1f} {c:.4f}\n" for i, c in enumerate(CQ_J))
    n2d4 = f"{prop('aero/jet/rho-kgm3')}{prop('propulsion/prop/n-rps')}{prop('propulsion/prop/n-rps')}"
    s.append(fn("propulsion/prop/thrust-N",
                f"<product>{prop('params/thrust-scale')}<table><independentVar lookup=\"row\">propulsion/prop/J</independentVar>"
                f"<tableData>\n{ct}        </tableData></table>{n2d4}{val(PROP_D ** 4)}</product>",
                "T = CT(J) rho n^2 D^4, CT(J) axial map [LF] (clamped outside J 0..1: assumed)"))
    s.append(fn("propulsion/prop/torque-Nm",
                f"<product>{prop('params/torque-scale')}<table><independentVar lookup=\"row\">propulsion/prop/J</independentVar>"
                f"<tableData>\n{cq}        </tableData></table>{n2d4}{val(PROP_D ** 5)}</product>",
                "Q = CQ(J) rho n^2 D^5, CQ(0) from a 0.65 figure of merit, shape assumed (afw_model.py)"))
    s.append(fn("aero/jet/du-ms",
                f"<difference><sqrt><sum><product><max>{prop('aero/jet/u-ms')}{val(0)}</max><max>{prop('aero/jet/u-ms')}{val(0)}</max></product>"
                f"<quotient><product>{val(2)}<max>{prop('propulsion/prop/thrust-N')}{val(0)}</max></product>"
                f"<product>{prop('aero/jet/rho-kgm3')}{val(DISK_A)}</product></quotient></sum></sqrt>"
                f"<max>{prop('aero/jet/u-ms')}{val(0)}</max></difference>",
                "far-wake slipstream increment, momentum theory: sqrt(u+^2 + 2T/(rho A)) - u+"))
    s.append(fn("aero/jet/swirl-rad_s",
                f"<quotient><product>{val(2 * SWIRL_EFFICIENCY)}<max>{prop('propulsion/prop/torque-Nm')}{val(0)}</max></product>"
                f"<product>{val(3.14159265 * SWIRL_RADIUS_M ** 4)}{prop('aero/jet/rho-kgm3')}<max><sum>"
                f"<max>{prop('aero/jet/u-ms')}{val(0)}</max>{prop('aero/jet/du-ms')}</sum>{val(2.0)}</max></product></quotient>",
                "slipstream swirl rate eff 2 Q / (pi rho V_j R^4), V_j = u+ + du_jet >= 2 m/s, eff 0.6"))
    h = f"<product>{prop('params/rotor-inertia-kgm2')}{val(0.10471976)}{prop('propulsion/prop/rpm')}</product>"
    s.append(fn("propulsion/prop/moment-l-Nm",
                f"<product>{val(-1)}<sum>{prop('propulsion/prop/torque-Nm')}<product>{prop('params/rotor-inertia-kgm2')}"
                f"{val(0.10471976)}{prop('propulsion/prop/rpm-dot')}</product></sum></product>",
                "reaction torque -(Q + I_r domega/dt) about +x (prop turns clockwise seen from behind)"))
    s.append(fn("propulsion/prop/moment-m-Nm", f"<product>{val(-1)}{prop('velocities/r-rad_sec')}{h}</product>",
                "gyroscopic -omega x H, H = I_r omega x_b: m = -r H"))
    s.append(fn("propulsion/prop/moment-n-Nm", f"<product>{prop('velocities/q-rad_sec')}{h}</product>",
                "gyroscopic: n = q H"))
    s.append('  </channel>\n\n  <channel name="surfaces">\n')
    for surf in ("aileron", "elevator", "rudder"):
        s.append(fn(f"aero/flap/{surf}-dalpha-rad",
                    f"<table><independentVar lookup=\"row\">fcs/{surf}-pos-deg</independentVar><tableData>\n"
                    f"{flap_table(surf)}        </tableData></table>",
                    f"incidence change tau eta(delta) delta (rad) of the {surf} [LA], delta in deg"))
    for st in STRIPS:
        if st[0] == "htail":
            s.append(fn("aero/strip/wing_downwash-cl",
                        f"<product>{val(0.5)}<sum>{prop('aero/strip/wing_outer_left/cl')}"
                        f"{prop('aero/strip/wing_outer_right/cl')}</sum></product>", "mean outer-wing CL for the downwash"))
        s.append(strip_xml(*st))
    s.append('  </channel>\n</system>\n')
    return "".join(s)


def external_xml() -> str:
    s = ['  <external_reactions>\n    <!-- Propeller thrust along +x_b at Table 1 r_1. -->\n'
         f'    <force name="prop_thrust" frame="BODY">\n      <function><product>{prop("propulsion/prop/thrust-N")}'
         f'{val(N2LBF)}</product></function>\n      {loc((PROP_X, 0, 0))}\n'
         '      <direction> <x> 1 </x> <y> 0 </y> <z> 0 </z> </direction>\n    </force>\n']
    for ax, d in (("l", "1 0 0"), ("m", "0 1 0"), ("n", "0 0 1")):
        x, y, z = d.split()
        s.append(f'    <moment name="prop_moment_{ax}" frame="BODY">\n      <function><product>'
                 f'{prop(f"propulsion/prop/moment-{ax}-Nm")}{val(NM2LBFFT)}</product></function>\n'
                 f'      <direction> <x> {x} </x> <y> {y} </y> <z> {z} </z> </direction>\n    </moment>\n')
    for name, plane, r, *_rest in STRIPS:
        nd = "<x> 0 </x> <y> 0 </y> <z> 1 </z>" if plane == "h" else "<x> 0 </x> <y> 1 </y> <z> 0 </z>"
        for comp, dirn in (("x", "<x> 1 </x> <y> 0 </y> <z> 0 </z>"), ("n", nd)):
            s.append(f'    <force name="{name}_{comp}" frame="BODY">\n      <function><product>'
                     f'{prop(f"aero/strip/{name}/f{comp}-N")}{val(N2LBF)}</product></function>\n'
                     f'      {loc(r)}\n      <direction> {dirn} </direction>\n    </force>\n')
    s.append('  </external_reactions>\n')
    return "".join(s)


def contact(name, kind, r, k, c):
    extra = "      <rolling_friction> 0.05 </rolling_friction>\n" if kind == "BOGEY" else ""
    return (f'    <contact type="{kind}" name="{name}">\n      {loc(r)}\n'
            '      <static_friction> 0.8 </static_friction>\n      <dynamic_friction> 0.5 </dynamic_friction>\n'
            f'{extra}      <spring_coeff unit="N/M"> {k:g} </spring_coeff>\n'
            f'      <damping_coeff unit="N/M/SEC"> {c:g} </damping_coeff>\n    </contact>\n')


# What the software Pixhawk takes from this model for itself (plant/pixhawk/airframe.py): the vehicle type
# and, for its Hold/Land controller, which outputs are throttle and surfaces and the body axis and sign of the
# moment each surface makes for a positive command (the servo sign convention of outputs_xml: +aileron rolls
# left, +elevator pitches nose down, +rudder yaws nose left: all negative about their axes).
PIXHAWK_MAV_TYPE = 1  # MAV_TYPE_FIXED_WING
PIXHAWK_MOTORS = [0]  # Motor1
PIXHAWK_SURFACES = [(1, 0, -1), (2, 1, -1), (3, 2, -1)]  # (output, axis 0 roll / 1 pitch / 2 yaw, moment sign)


def pixhawk_xml() -> str:
    s = ['  <!-- What the software Pixhawk takes from this model for itself (plant/pixhawk/airframe.py), never from\n'
         '       the controller\'s airframes/*.toml: MAV_TYPE, and for its Hold/Land controller the throttle\n'
         '       output and, per surface, its output, the body axis it moves (0 roll, 1 pitch, 2 yaw) and the\n'
         '       sign of its moment for a positive command (servo convention of agile_fixed_wing_outputs.xml). -->\n'
         '  <system name="pixhawk_airframe">\n'
         f'    <property value="{PIXHAWK_MAV_TYPE}">pixhawk/mav-type</property>  <!-- MAV_TYPE_FIXED_WING -->\n']
    for i, out in enumerate(PIXHAWK_MOTORS):
        s.append(f'    <property value="{out}">pixhawk/motor[{i}]/output</property>\n')
    for i, (out, axis, sign) in enumerate(PIXHAWK_SURFACES):
        s.append(f'    <property value="{out}">pixhawk/surface[{i}]/output</property>'
                 f' <property value="{axis}">pixhawk/surface[{i}]/axis</property>'
                 f' <property value="{sign}">pixhawk/surface[{i}]/sign</property>\n')
    s.append('  </system>\n')
    return "".join(s)


def aircraft_xml() -> str:
    gear = "".join([
        contact("main_left", "BOGEY", (0.12, -0.09, 0.12), 1500, 20),
        contact("main_right", "BOGEY", (0.12, 0.09, 0.12), 1500, 20),
        contact("tail_wheel", "BOGEY", (-0.55, 0.0, 0.03), 1000, 12),
        contact("wingtip_left", "STRUCTURE", (0.03, -0.432, 0.0), 1500, 20),
        contact("wingtip_right", "STRUCTURE", (0.03, 0.432, 0.0), 1500, 20),
        contact("nose", "STRUCTURE", (0.27, 0.0, 0.0), 1500, 20),
        contact("fin_top", "STRUCTURE", (-0.50, 0.0, -0.22), 1500, 20),
        contact("canopy", "STRUCTURE", (0.05, 0.0, -0.08), 1500, 20),
    ])
    return f'''<?xml version="1.0"?>
<!--
  McFoamy-class agile fixed-wing for the unicontrol plant (Bulka & Nahon Sect. 4.2.2 and 5; Tables 1-2).
  Generated by tools/gen_agile_fixed_wing.py; model description and sources in tools/afw_model.py
  (keys as in ../shared/AIRFRAME-FACTS.md). Locations: JSBSim structural frame (x aft, y right,
  z up, metres, CG at the origin); force directions: body FRD.
  Aerodynamics = seven strips (wing inner/outer left/right, H-tail, V-tail, fuselage side) as
  external forces computed in systems/agile_fixed_wing_aero.xml; propeller = external force and
  moments; servos/motor in systems/agile_fixed_wing_outputs.xml (channel "px4_outputs").
-->
<fdm_config name="agile_fixed_wing" version="2.0" release="ALPHA">
  <fileheader>
    <author>unicontrol plant</author>
    <filecreationdate>2025-01-01</filecreationdate>
    <version>1.0</version>
    <description>McFoamy-class agile fixed-wing, 0.45 kg, all-attitude strip aerodynamics</description>
  </fileheader>

  <metrics>
    <wingarea unit="M2"> 0.175 </wingarea>   <!-- [LG] 0.175 m^2 (C) -->
    <wingspan unit="M"> 0.864 </wingspan>    <!-- [LG] -->
    <chord unit="M"> 0.21 </chord>           <!-- [GC] mean chord -->
    <htailarea unit="M2"> 0.047 </htailarea> <!-- [LG] -->
    <htailarm unit="M"> 0.475 </htailarm>    <!-- C -->
    <vtailarea unit="M2"> 0.038 </vtailarea> <!-- [LG] -->
    <vtailarm unit="M"> 0.50 </vtailarm>     <!-- C -->
    <location name="AERORP" unit="M"> <x> 0 </x> <y> 0 </y> <z> 0 </z> </location>
    <location name="EYEPOINT" unit="M"> <x> 0 </x> <y> 0 </y> <z> 0 </z> </location>
    <location name="VRP" unit="M"> <x> 0 </x> <y> 0 </y> <z> 0 </z> </location>
  </metrics>

  <mass_balance>
    <!-- Mass 0.45 kg: Table 2 ([LC] measured 0.484 kg: knob mass_kg=0.484). Inertia [LC] (principal
         terms; products Ixz 4.41e-4, Ixy 3.03e-4 omitted: sign convention not stated). -->
    <emptywt unit="KG"> 0.45 </emptywt>
    <ixx unit="KG*M2"> 0.003922 </ixx>
    <iyy unit="KG*M2"> 0.015940 </iyy>
    <izz unit="KG*M2"> 0.019340 </izz>
    <ixy unit="KG*M2"> 0 </ixy>
    <ixz unit="KG*M2"> 0 </ixz>
    <iyz unit="KG*M2"> 0 </iyz>
    <location name="CG" unit="M"> <x> 0 </x> <y> 0 </y> <z> 0 </z> </location>
  </mass_balance>

  <ground_reactions>
    <!-- assumed geometry: taildragger main gear 0.12 m below and ahead of the CG, tail wheel,
         plus structure points (wingtips, nose, fin top, canopy) so it rests in any attitude.
         Springs give a few mm static compression; damping ~0.5 critical. -->
{gear}  </ground_reactions>

{pixhawk_xml()}
  <system file="agile_fixed_wing_outputs"/>
  <system file="agile_fixed_wing_aero"/>

{external_xml()}
  <aerodynamics>
    <!-- Landing-gear drag 0.003 m^2 = 0.0323 ft^2 (assumed: wire gear and wheels), x drag-scale. -->
    <axis name="DRAG">
      <function name="aero/force/gear_drag">
        <product>{prop('aero/qbar-psf')}{val(0.0323)}{prop('params/drag-scale')}</product>
      </function>
    </axis>
    <!-- Small linear rotational damping, 5e-4 N m s/rad (assumed: unsteady and distributed effects
         the seven strips miss; keeps a motionless aircraft's rates finite). -->
    <axis name="ROLL">
      <function name="aero/moment/roll_damping"><product>{val(-5e-4 * NM2LBFFT)}{prop('velocities/p-aero-rad_sec')}</product></function>
    </axis>
    <axis name="PITCH">
      <function name="aero/moment/pitch_damping"><product>{val(-5e-4 * NM2LBFFT)}{prop('velocities/q-aero-rad_sec')}</product></function>
    </axis>
    <axis name="YAW">
      <function name="aero/moment/yaw_damping"><product>{val(-5e-4 * NM2LBFFT)}{prop('velocities/r-aero-rad_sec')}</product></function>
    </axis>
  </aerodynamics>
</fdm_config>
'''


def write_all(root: Path = ROOT) -> None:
    (root / "aircraft" / "agile_fixed_wing").mkdir(parents=True, exist_ok=True)
    (root / "aircraft" / "agile_fixed_wing" / "agile_fixed_wing.xml").write_text(aircraft_xml())
    (root / "systems" / "agile_fixed_wing_outputs.xml").write_text(outputs_xml())
    (root / "systems" / "agile_fixed_wing_aero.xml").write_text(aero_xml())


if __name__ == "__main__":
    write_all()
