"""The flight CSV (runner/csvlog.py): byte for byte what ``csv.writer`` writes row by row, written in blocks
that reach the file at least once per second of flight."""

from __future__ import annotations

import csv
import math

import numpy as np

from unicontrol_offboard.runner.csvlog import FlightLog


def _rows(n):
    texts = ["hover", "flip", "a,b", 'say "x"', "two\nlines", "", "None of it"]
    for i in range(n):
        yield ([round(i * 0.005, 6), 0.005, 1, texts[i % len(texts)], i % 2]
               + [math.sin(i + k) * 10 ** (k % 7 - 3) for k in range(40)]
               + [float("nan"), math.inf, -0.0, 1e-300, 1.5e20, True, None, np.float64(0.1), np.int64(3), 7])


def test_rows_are_what_csv_writer_writes(tmp_path):
    rows = list(_rows(700))
    log = FlightLog(tmp_path / "a.csv", ("Motor1", "Motor2"), ("rad/s", "rad/s"))
    for r in rows:
        log.append(r)
    log.close()
    with open(tmp_path / "b.csv", "w", newline="", encoding="utf-8") as f:
        w = csv.writer(f)
        w.writerow(log.cols)
        f.write("# actuator units: Motor1=rad/s, Motor2=rad/s\n")
        for r in rows:
            w.writerow(r)
    assert (tmp_path / "a.csv").read_bytes() == (tmp_path / "b.csv").read_bytes()
    assert len(log.rows) == 700 and log.rows[-1] is rows[-1]  # kept for the metrics and plots


def test_a_second_of_flight_reaches_the_file_before_close(tmp_path):
    log = FlightLog(tmp_path / "f.csv", ("Motor1",))
    rows = list(_rows(150))
    for k, r in enumerate(rows):
        r[0] = k * 0.01  # 100 Hz: 150 rows are 1.5 s, fewer than the 200-row block
        log.append(r)
    with open(tmp_path / "f.csv", newline="", encoding="utf-8") as f:
        on_disk = list(csv.reader(f))
    assert len(on_disk) - 1 >= 100  # the first second is there while the flight goes on
    log.close()
    with open(tmp_path / "f.csv", newline="", encoding="utf-8") as f:
        assert len(list(csv.reader(f))) - 1 == 150
