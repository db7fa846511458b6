"""Lockstep with the offboard process: one control period per SET_ACTUATOR_CONTROL_TARGET, a fresh state
right after each period, fall back to real time when the offboard stops, the offboard-loss failsafe
within COM_OF_LOSS_T + 0.1 s of simulation time, Land and auto-disarm, and bit-identical reruns."""

from __future__ import annotations

from pymavlink.dialects.v20 import common as mavlink

from tests.plant.pixhawk_steps import CUSTOM, LAND, arm_offboard, engage, lockstep_vehicle, set_streams, tick

M = mavlink


def test_each_actuator_message_advances_one_period_and_a_fresh_state_follows():
    with lockstep_vehicle() as (c, loop, logs):
        set_streams(c, 200)
        engage(c)
        od = tick(c, [0.0] * 4)
        t = [od.time_usec]
        for _ in range(40):
            t.append(tick(c, [0.0] * 4).time_usec)
        assert all(b - a == 5000 for a, b in zip(t, t[1:])), "5 ms (SIM_LOCKSTEP_DT) per message"
        # a 100 Hz controller: SIM_LOCKSTEP_DT = 10 ms per message
        c.send(M.MAVLink_param_set_message(1, 1, b"SIM_LOCKSTEP_DT", 10.0, M.MAV_PARAM_TYPE_REAL32))
        assert c.recv("PARAM_VALUE", 5.0, cond=lambda m: m.param_id == "SIM_LOCKSTEP_DT").param_value == 10.0
        t2 = [tick(c, [0.0] * 4, 1234).time_usec for _ in range(12)]  # a repeated stamp: the parameter
        assert all(b - a == 10_000 for a, b in zip(t2[1:], t2[2:]))
        # stamps from a control clock 20 ms apart (a 50 Hz controller): the period follows them
        c.send(M.MAVLink_param_set_message(1, 1, b"SIM_LOCKSTEP_DT", 5.0, M.MAV_PARAM_TYPE_REAL32))
        c.recv("PARAM_VALUE", 5.0, cond=lambda m: m.param_id == "SIM_LOCKSTEP_DT")
        t3 = [tick(c, [0.0] * 4, 2_000_000 + 20_000 * k).time_usec for k in range(12)]
        assert all(b - a == 20_000 for a, b in zip(t3[1:], t3[2:]))
        assert loop.engaged and any("lockstep: engaged" in line for line in logs)


def test_offboard_loss_in_lockstep_falls_back_to_real_time_and_fails_safe_within_the_timeout():
    with lockstep_vehicle(params={"MPC_LAND_SPEED": 1.5}) as (c, loop, logs):
        arm_offboard(c, 250)
        z0 = tick(c, [0.0] * 4).z
        for _ in range(300):  # 1.5 s of simulation at 50 % throttle (hover is ~42 %), answering every state
            c.actuators([0.5] * 4)
            att = c.recv("ATTITUDE", 10.0)  # sent at the period's end, just before its ODOMETRY
            od = c.recv("ODOMETRY", 10.0)
        assert z0 - od.z > 1.0, "the quad climbs"
        # the world waits at att's time for the next actuator message: the last one, handled at that time;
        # then the offboard goes silent
        c.actuators([0.5] * 4)
        t_last_ms = att.time_boot_ms
        before = None
        while True:
            m = c.recv(["ATTITUDE", "STATUSTEXT"], 10.0)
            assert m is not None, "no failsafe"
            if m.get_type() == "STATUSTEXT" and "Failsafe" in m.text:
                break
            if m.get_type() == "ATTITUDE":
                before = m.time_boot_ms
        after = c.recv("ATTITUDE", 5.0).time_boot_ms
        assert "Land" in m.text
        assert before - t_last_ms <= 1000 + 1, "no failsafe before COM_OF_LOSS_T"
        assert after - t_last_ms <= 1100, "failsafe within COM_OF_LOSS_T + 0.1 s (simulation time)"
        assert 1.0 < loop.px.stats.last_offboard_gap_s <= 1.1
        assert c.recv("HEARTBEAT", 5.0, cond=lambda h: h.custom_mode == LAND) is not None
        assert loop.fallbacks >= 1 and any("real time" in line for line in logs)
        assert loop.px.commander.offboard_selected  # PX4: the failsafe flies Land; OFFBOARD stays the selected mode
        # the Pixhawk now lands by itself. To drive the clock without feeding the offboard signal, the
        # actuator messages are no longer forwarded (MAV_FWDEXTSP = 0: dropped, but they still advance
        # lockstep time); forwarded again, they would hand the vehicle back to OFFBOARD (next test)
        c.send(M.MAVLink_param_set_message(1, 1, b"MAV_FWDEXTSP", 0, M.MAV_PARAM_TYPE_INT32))
        assert c.recv("PARAM_VALUE", 5.0, cond=lambda m: m.param_id == "MAV_FWDEXTSP") is not None
        alt = []
        for k in range(4000):
            od = tick(c, [0.0] * 4)
            alt.append(-od.z)
            if not loop.px.armed:
                break
        assert not loop.px.armed, f"landed and disarmed (COM_DISARM_LAND); altitudes {alt[::200]}"
        assert max(alt) > 1.0 and alt[-1] < 0.8
        assert loop.px.stats.refused_not_forwarded > 0 and loop.px.stats.failsafes == 1


def _scripted_run():
    """A fixed message sequence against a frozen-start lockstep vehicle; returns the states seen."""
    out = []
    with lockstep_vehicle(frozen_start=True, wait_s=10.0, seed=5) as (c, loop, logs):
        set_streams(c, 200)
        assert c.command(M.MAV_CMD_COMPONENT_ARM_DISARM, 1).result == M.MAV_RESULT_ACCEPTED
        engage(c)
        assert c.command(M.MAV_CMD_DO_SET_MODE, CUSTOM, 6, 0).result == M.MAV_RESULT_ACCEPTED
        for k in range(200):
            u = 0.9 if k < 120 else 0.3
            od = tick(c, [u, u, u * 0.98, u], 0)
            out.append((od.time_usec, od.x, od.y, od.z, tuple(od.q), od.vx, od.vy, od.vz, od.rollspeed))
        assert loop.fallbacks == 0
    return out


def test_lockstep_runs_are_identical_for_the_same_seed_and_messages():
    a = _scripted_run()
    b = _scripted_run()
    assert len(a) == len(b) == 200
    assert a == b
    assert a[-1][3] < a[0][3] - 0.5  # it did fly (so equality is not trivial)


def test_a_hanging_fixed_wing_is_held_until_offboard_and_let_go_after_0_2_s():
    # no autopilot mode holds a hang: the plant holds it (JSBSim hold-down) through the prelude, whatever Hold
    # commands, and lets go 0.2 s (40 periods) into OFFBOARD
    with lockstep_vehicle(airframe="agile_fixed_wing", initial="air:30:0", frozen_start=True,
                          params={"EST_ERR_EN": 0}) as (c, loop, logs):
        assert loop.plant.hanging and loop.plant.held
        set_streams(c, 200)
        engage(c)
        first = tick(c, [1.0, 1.0, 1.0, 1.0])
        for _ in range(100):  # 0.5 s in Hold, the setpoints ignored (not OFFBOARD): still hanging, still
            od = tick(c, [1.0, 1.0, 1.0, 1.0])
        assert (od.x, od.y, od.z, od.vx, od.vy, od.vz) == (first.x, first.y, first.z, 0.0, 0.0, 0.0)
        dot = abs(sum(a * b for a, b in zip(od.q, first.q)))  # the same attitude (q or -q)
        assert dot > 1.0 - 1e-6 and abs(abs(od.q[0]) - abs(od.q[2])) < 1e-5  # pitch 90 deg: q = ±(c, 0, c, 0)
        assert c.command(M.MAV_CMD_COMPONENT_ARM_DISARM, 1).result == M.MAV_RESULT_ACCEPTED
        assert c.command(M.MAV_CMD_DO_SET_MODE, CUSTOM, 6, 0).result == M.MAV_RESULT_ACCEPTED
        t_offboard = od.time_usec
        z = []
        for _ in range(80):  # motor off, surfaces neutral: it stays put until it is let go, then falls
            od = tick(c, [0.0, 0.0, 0.0, 0.0])
            z.append((od.time_usec - t_offboard, od.z))
        held = [dz for t, dz in z if t <= 190_000]
        falling = [dz for t, dz in z if t >= 300_000]
        assert all(v == first.z for v in held)
        assert falling and falling[-1] > first.z + 0.05, "released: it drops with the motor off"
        assert not loop.plant.held and any("released from the hang" in line for line in logs)
