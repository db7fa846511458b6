"""The control-rate CSV log of a flight (one row per control step) and its in-memory arrays."""

from __future__ import annotations

import csv
import io
from pathlib import Path

import numpy as np


def columns(output_names: tuple[str, ...]) -> list[str]:
    cols = ["t_s", "dt_s", "segment", "phase", "maneuver",
            "p_n_m", "p_e_m", "p_d_m", "v_x_m_s", "v_y_m_s", "v_z_m_s", "q0", "q1", "q2", "q3",
            "w_x_rad_s", "w_y_rad_s", "w_z_rad_s",
            "ref_p_n_m", "ref_p_e_m", "ref_p_d_m", "ref_q0", "ref_q1", "ref_q2", "ref_q3",
            "ref_v_x_m_s", "ref_v_y_m_s", "ref_v_z_m_s", "ref_w_x_rad_s", "ref_w_y_rad_s", "ref_w_z_rad_s",
            "position_control", "aug_q0", "aug_q1", "aug_q2", "aug_q3",
            "theta_x_rad", "theta_y_rad", "theta_z_rad", "e_x_rad", "e_y_rad", "e_z_rad",
            "f_c_n", "m_c_x_nm", "m_c_y_nm", "m_c_z_nm",
            "achieved_f_n", "achieved_m_x_nm", "achieved_m_y_nm", "achieved_m_z_nm", "saturated",
            "line_heading_deg", "line_cross_m", "latency_us"]
    for n in output_names:
        cols += [f"act_{n}", f"u_{n}", f"sat_{n}"]
    return cols


class FlightLog:
    """Writes the rows to a CSV file in blocks — at least once per second of flight (the first column is the
    flight time), every 200 rows, and on close, each block flushed — and keeps the numeric columns for the
    metrics and plots.

    A row is formatted as ``csv.writer`` formats it (``str`` of each value, ``,`` between, ``\\r\\n`` at the
    end); rows that would need quoting (a text field with a comma, a quote or a line break) or hold ``None`` go
    through ``csv.writer`` itself. Formatting costs ~0.4 µs per number either way; the blocks save the per-row
    calls, and the work runs after the actuator message is out."""

    FLUSH_ROWS = 200
    FLUSH_S = 1.0

    def __init__(self, path: Path | None, output_names: tuple[str, ...], units: tuple[str, ...] = ()):
        self.output_names = output_names
        self.cols = columns(output_names)
        self.rows: list[list] = []
        self.path = path
        self._file = None
        self._pending: list[str] = []
        self._flushed_t = None
        if path is not None:
            path.parent.mkdir(parents=True, exist_ok=True)
            self._file = open(path, "w", newline="", encoding="utf-8")
            self._writer = csv.writer(self._file)
            self._writer.writerow(self.cols)
            if units:
                self._file.write("# actuator units: " + ", ".join(f"{n}={u}" for n, u in zip(output_names, units)) + "\n")
            self._file.flush()
            self._buf = io.StringIO()
            self._line_writer = csv.writer(self._buf)

    def append(self, row: list) -> None:
        self.rows.append(row)
        if self._file is None:
            return
        line = ",".join(map(str, row))
        if line.count(",") != len(row) - 1 or '"' in line or "\n" in line or "\r" in line or "None" in line:
            line = self._csv_line(row)  # quoting or None: exactly what csv.writer writes
        pending = self._pending
        pending.append(line)
        t = row[0] if row and isinstance(row[0], (int, float)) else None
        if self._flushed_t is None:
            self._flushed_t = t
        if len(pending) >= self.FLUSH_ROWS or (t is not None and self._flushed_t is not None
                                               and t - self._flushed_t >= self.FLUSH_S):
            self._flushed_t = t
            self._write_pending()

    def _csv_line(self, row: list) -> str:
        self._buf.seek(0)
        self._buf.truncate()
        self._line_writer.writerow(row)
        return self._buf.getvalue()[:-2]  # without csv's "\r\n"

    def _write_pending(self) -> None:
        if self._pending:
            self._file.write("\r\n".join(self._pending) + "\r\n")
            self._pending.clear()
        self._file.flush()

    def close(self) -> None:
        if self._file is not None and not self._file.closed:
            self._write_pending()
            self._file.close()

    def arrays(self) -> dict:
        """Numeric columns as arrays, plus the grouped views the metrics use."""
        if not self.rows:
            return {}
        idx = {c: i for i, c in enumerate(self.cols)}

        def col(name, dtype=float):
            return np.array([r[idx[name]] for r in self.rows], dtype=dtype)

        def group(*names):
            return np.stack([col(n) for n in names], axis=1)

        return {
            "t": col("t_s"),
            "segment": col("segment", int),
            "phase": [r[idx["phase"]] for r in self.rows],
            "maneuver": col("maneuver", int).astype(bool),
            "p_i": group("p_n_m", "p_e_m", "p_d_m"),
            "q": group("q0", "q1", "q2", "q3"),
            "omega_b": group("w_x_rad_s", "w_y_rad_s", "w_z_rad_s"),
            "p_ref": group("ref_p_n_m", "ref_p_e_m", "ref_p_d_m"),
            "q_ref": group("ref_q0", "ref_q1", "ref_q2", "ref_q3"),
            "q_aug": group("aug_q0", "aug_q1", "aug_q2", "aug_q3"),
            "f_c": col("f_c_n"),
            "line_heading_deg": col("line_heading_deg"),
            "line_cross_m": col("line_cross_m"),
            "latency_us": col("latency_us"),
            "u": group(*[f"u_{n}" for n in self.output_names]),
            "saturated": col("saturated", int).astype(bool),
        }
