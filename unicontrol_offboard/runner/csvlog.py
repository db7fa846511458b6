"""The control-rate CSV log of a flight (one row per control step) and its in-memory arrays. The columns and how
a step's record fills them are ``record.py``'s."""

from __future__ import annotations

import csv
import io
import math
from pathlib import Path

import numpy as np

from .record import StepRecord, columns, row_of

__all__ = ["FlightLog", "LogFormatError", "arrays_from_rows", "columns", "read_log"]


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

    def write(self, record: StepRecord) -> None:
        """One control step's record, written by name (:func:`record.row_of`)."""
        self.append(row_of(record))

    def append(self, row: list) -> None:
        """One row of values in :attr:`cols` order."""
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
        return arrays_from_rows(self.cols, self.rows, self.output_names)


def arrays_from_rows(cols: list[str], rows: list[list], output_names: tuple[str, ...]) -> dict:
    """The metrics' and plots' view of a log (``FlightLog.arrays``), from its column names and rows."""
    if not rows:
        return {}
    idx = {c: i for i, c in enumerate(cols)}

    def col(name, dtype=float):
        return np.array([r[idx[name]] for r in rows], dtype=dtype)

    def group(*names):
        return np.stack([col(n) for n in names], axis=1)

    return {
        "t": col("t_s"),
        "segment": col("segment", int),
        "phase": [r[idx["phase"]] for r in rows],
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
        "u": group(*[f"u_{n}" for n in output_names]),
        "saturated": col("saturated", int).astype(bool),
    }


class LogFormatError(ValueError):
    """A flight.csv that is not one of ours (message names the file, and the line or column)."""


def read_log(path: Path) -> tuple[tuple[str, ...], dict]:
    """A flight.csv written by :class:`FlightLog`, read back: (actuator output names, ``arrays_from_rows``).
    Comment lines (``#``) are skipped; the text columns (``phase``) stay text, the rest become numbers
    (``True``/``False`` as 1/0). Raises :class:`LogFormatError` naming the file and the line or column."""
    path = Path(path)
    try:
        with open(path, newline="", encoding="utf-8") as f:
            lines = [ln for ln in f if not ln.startswith("#")]
    except (OSError, UnicodeDecodeError) as exc:
        raise LogFormatError(f"{path}: cannot read ({exc})") from None
    reader = csv.reader(lines)
    header = next(reader, None)
    if not header:
        raise LogFormatError(f"{path}: empty, no header line")
    outputs = tuple(c[2:] for c in header if c.startswith("u_"))
    missing = [c for c in columns(outputs) if c not in header]
    if missing:
        raise LogFormatError(f"{path}: not a unicontrol flight log: no column {missing[0]!r}")
    text = {header.index("phase")}
    rows = []
    for n, r in enumerate(reader, start=2):
        if len(r) != len(header):
            if not r:
                continue
            raise LogFormatError(f"{path}: data row {n}: {len(r)} fields, the header has {len(header)}")
        try:
            rows.append([v if i in text else _number(v) for i, v in enumerate(r)])
        except ValueError:
            bad = next(header[i] for i, v in enumerate(r) if i not in text and not _parses(v))
            raise LogFormatError(f"{path}: data row {n}: column {bad!r} is not a number") from None
    return outputs, arrays_from_rows(header, rows, outputs)


def _number(v: str) -> float:
    """A CSV field as written by ``str`` / ``csv.writer``: a float, ``True``/``False``, or empty (None)."""
    if v == "True":
        return 1.0
    if v == "False":
        return 0.0
    return math.nan if v == "" else float(v)


def _parses(v: str) -> bool:
    try:
        _number(v)
    except ValueError:
        return False
    return True
