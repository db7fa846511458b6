"""The log record of one control step, and the flight CSV's columns, defined once: each column group names the
record field it is read from (``FIELDS``), so a row is written by name (:func:`row_of`), never by a position
that must match a column list somewhere else.

A record holds what the step computed (Sect. 3–4, Fig. 2): the state estimate, the reference, the controller's
output (augmented reference q̄_ref, Eq. 8; Θ, Eq. 6; e_b, Eq. 13; f_c, Eq. 11; m_c, Eq. 14) and the allocation's
(achieved wrench, per-actuator physical and normalised signal, saturation), plus the segment, its phase and the
line's cross-track error; the flight loop adds the latency once the actuator message is out.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from operator import attrgetter

from ..allocation import AllocationResult
from ..control import ControlOutput, Reference, State
from ..missions.segments import LineRef


@dataclass(slots=True)
class StepRecord:
    t_s: float  # vehicle time since the flight's first state
    dt_s: float  # since the previous state acted on
    segment: int  # index into the mission's segments
    phase: str  # the segment's phase (e.g. "flip", "recover", "capture"), else its kind
    maneuver: bool  # the segment is in the metrics window
    state: State
    reference: Reference
    control: ControlOutput
    allocation: AllocationResult
    line_heading_deg: float  # the latest line's heading (0 before any line segment)
    line: LineRef | None  # the active segment's line, if it flies one
    latency_us: float = math.nan  # state arrival → actuator message sent, set by the flight loop

    @property
    def line_cross_m(self) -> float:
        """Signed cross-track distance from the active segment's line (NaN without one), from the line itself
        whatever p_ref is (capture.py). Computed when asked: after the actuator message is out."""
        line = self.line
        return math.nan if line is None else line.project(self.state.p_i)[2]


# (record field, its CSV columns): scalars have one column, vectors one per component
FIELDS: tuple[tuple[str, tuple[str, ...]], ...] = (
    ("t_s", ("t_s",)),
    ("dt_s", ("dt_s",)),
    ("segment", ("segment",)),
    ("phase", ("phase",)),
    ("maneuver", ("maneuver",)),
    ("state.p_i", ("p_n_m", "p_e_m", "p_d_m")),
    ("state.v_b", ("v_x_m_s", "v_y_m_s", "v_z_m_s")),
    ("state.q", ("q0", "q1", "q2", "q3")),
    ("state.omega_b", ("w_x_rad_s", "w_y_rad_s", "w_z_rad_s")),
    ("reference.p_i", ("ref_p_n_m", "ref_p_e_m", "ref_p_d_m")),
    ("reference.q", ("ref_q0", "ref_q1", "ref_q2", "ref_q3")),
    ("reference.v_r", ("ref_v_x_m_s", "ref_v_y_m_s", "ref_v_z_m_s")),
    ("reference.omega_r", ("ref_w_x_rad_s", "ref_w_y_rad_s", "ref_w_z_rad_s")),
    ("reference.position_control", ("position_control",)),
    ("control.q_ref_aug", ("aug_q0", "aug_q1", "aug_q2", "aug_q3")),
    ("control.theta", ("theta_x_rad", "theta_y_rad", "theta_z_rad")),
    ("control.e_b", ("e_x_rad", "e_y_rad", "e_z_rad")),
    ("control.f_c", ("f_c_n",)),
    ("control.m_c", ("m_c_x_nm", "m_c_y_nm", "m_c_z_nm")),
    ("allocation.achieved_force", ("achieved_f_n",)),
    ("allocation.achieved_moment", ("achieved_m_x_nm", "achieved_m_y_nm", "achieved_m_z_nm")),
    ("allocation.saturated", ("saturated",)),
    ("line_heading_deg", ("line_heading_deg",)),
    ("line_cross_m", ("line_cross_m",)),
    ("latency_us", ("latency_us",)),
)
# then, per actuator in the airframe's output order: (allocation field, column prefix)
ACTUATOR_FIELDS = (("allocation.signals", "act_"), ("allocation.normalized", "u_"),
                   ("allocation.saturated_flags", "sat_"))
ROUNDED = {"t_s": 6, "latency_us": 1}  # decimals kept in the CSV (µs; 0.1 µs)
FLAGS = {"maneuver", "reference.position_control", "allocation.saturated"}  # written as 0/1


def columns(output_names: tuple[str, ...]) -> list[str]:
    """The CSV header for an airframe with these outputs."""
    cols = [c for _, names in FIELDS for c in names]
    for n in output_names:
        cols += [prefix + n for _, prefix in ACTUATOR_FIELDS]
    return cols


_values = attrgetter(*(path for path, _ in FIELDS))
_actuator_values = attrgetter(*(path for path, _ in ACTUATOR_FIELDS))
_vector = tuple(len(names) > 1 for _, names in FIELDS)
_first_column = [sum(len(names) for _, names in FIELDS[:k]) for k in range(len(FIELDS))]
_flag_columns = tuple(_first_column[k] for k, (path, _) in enumerate(FIELDS) if path in FLAGS)
_rounding = tuple((_first_column[k], ROUNDED[path]) for k, (path, _) in enumerate(FIELDS) if path in ROUNDED)


def row_of(record: StepRecord) -> list:
    """The record's CSV row, in :func:`columns` order: each field's value (a vector's components), booleans as
    0/1, the rounded fields rounded; then physical signal, normalised signal and saturation per actuator."""
    row: list = []
    append = row.append
    for value, vector in zip(_values(record), _vector):
        if vector:
            row += value
        else:
            append(value)
    for i in _flag_columns:
        row[i] = int(row[i])
    for i, digits in _rounding:
        row[i] = round(row[i], digits)
    for signal, normalized, saturated in zip(*_actuator_values(record)):
        row += (signal, normalized, int(saturated))
    return row
