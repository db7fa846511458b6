"""A step's log record and the flight CSV's columns (runner/record.py): one column per component of each named
field, every column holding the value of the field it names, and the header the format has always had (plots,
``read_log`` and older logs depend on it)."""

from __future__ import annotations

import csv
import math
from operator import attrgetter

import pytest

from unicontrol_offboard import frames as fr
from unicontrol_offboard.airframe import KINDS, load_airframe
from unicontrol_offboard.control import State
from unicontrol_offboard.missions.loader import load_mission
from unicontrol_offboard.runner.csvlog import FlightLog, read_log
from unicontrol_offboard.runner.record import ACTUATOR_FIELDS, FIELDS, columns, row_of
from unicontrol_offboard.runner.step import ControlStep

HEADER_BEFORE_THE_RECORD = (  # the CSV header as the positional row wrote it (commit a9b049d), quadrotor
    "t_s,dt_s,segment,phase,maneuver,p_n_m,p_e_m,p_d_m,v_x_m_s,v_y_m_s,v_z_m_s,q0,q1,q2,q3,w_x_rad_s,w_y_rad_s,"
    "w_z_rad_s,ref_p_n_m,ref_p_e_m,ref_p_d_m,ref_q0,ref_q1,ref_q2,ref_q3,ref_v_x_m_s,ref_v_y_m_s,ref_v_z_m_s,"
    "ref_w_x_rad_s,ref_w_y_rad_s,ref_w_z_rad_s,position_control,aug_q0,aug_q1,aug_q2,aug_q3,theta_x_rad,"
    "theta_y_rad,theta_z_rad,e_x_rad,e_y_rad,e_z_rad,f_c_n,m_c_x_nm,m_c_y_nm,m_c_z_nm,achieved_f_n,achieved_m_x_nm,"
    "achieved_m_y_nm,achieved_m_z_nm,saturated,line_heading_deg,line_cross_m,latency_us,act_motor1,u_motor1,"
    "sat_motor1,act_motor2,u_motor2,sat_motor2,act_motor3,u_motor3,sat_motor3,act_motor4,u_motor4,sat_motor4")


def a_record(kind: str, mission: str = "quad_hover"):
    """A real record: one step of ``kind`` away from its reference (every field a different number)."""
    airframe = load_airframe(kind)
    step = ControlStep(load_mission(mission), airframe)
    state = State(p_i=(0.31, -0.27, -9.4), v_b=(0.52, 0.13, -0.21), q=fr.q_from_euler(0.11, -0.07, 0.23),
                  omega_b=(0.05, -0.04, 0.03), time_s=4.25)
    record = step.update(state.time_s, state).record
    record.latency_us = 123.456
    return airframe, record


def test_the_header_is_the_one_flight_logs_have_always_had():
    assert ",".join(columns(load_airframe("quadrotor").outputs)) == HEADER_BEFORE_THE_RECORD


@pytest.mark.parametrize("kind", KINDS)
def test_every_column_holds_the_field_it_names(kind):
    airframe, record = a_record(kind)
    cols, row = columns(airframe.outputs), row_of(record)
    assert len(row) == len(cols) == len(set(cols))
    by_name = dict(zip(cols, row))
    for path, names in FIELDS:
        value = attrgetter(path)(record)
        values = value if len(names) > 1 else (value,)
        assert len(values) == len(names), path
        for name, v in zip(names, values):
            if path == "t_s":
                assert by_name[name] == round(v, 6)
            elif path == "latency_us":
                assert by_name[name] == 123.5
            elif isinstance(v, bool):
                assert by_name[name] == int(v) and type(by_name[name]) is int  # 0/1, not True/False
            else:
                assert by_name[name] == v or (math.isnan(v) and math.isnan(by_name[name])), name
    for i, n in enumerate(airframe.outputs):
        for path, prefix in ACTUATOR_FIELDS:
            assert by_name[prefix + n] == attrgetter(path)(record)[i]
    assert by_name["theta_y_rad"] == record.control.theta[1] and by_name["ref_q2"] == record.reference.q[2]


def test_a_written_record_is_the_csv_writer_line_and_reads_back(tmp_path):
    airframe, record = a_record("agile_fixed_wing", "fw_level_flight")
    log = FlightLog(tmp_path / "flight.csv", airframe.outputs)
    log.write(record)
    log.close()
    with open(tmp_path / "flight.csv", newline="", encoding="utf-8") as f:
        header, line = list(csv.reader(f))
    assert header == columns(airframe.outputs)
    assert line == [str(v) for v in row_of(record)]
    outputs, arrays = read_log(tmp_path / "flight.csv")
    assert outputs == airframe.outputs
    assert tuple(arrays["q_aug"][0]) == record.control.q_ref_aug and arrays["phase"] == [record.phase]
    assert tuple(arrays["u"][0]) == record.allocation.normalized
    assert arrays["line_cross_m"][0] == record.line_cross_m  # a line segment: a number, not NaN
