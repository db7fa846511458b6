"""The embedded software HIL: start ``unicontrol-plant`` (software Pixhawk + JSBSim) as a child process on
loopback, lockstep by default, and stop it afterwards.

The offboard side binds its UDP port first (port 0: the OS picks a free one), then tells the plant to
send there (``--mavlink udpout:127.0.0.1:PORT``), as PX4 SITL sends to 14540. Several runs can therefore
go side by side. The plant's ground-station link is off (``--gcs none``: its streams would cost the lockstep
loop CPU time for nobody) unless ``gcs_url`` asks for one (e.g. ``udpout:127.0.0.1:14550`` for QGroundControl).
"""

from __future__ import annotations

import os
import signal
import socket
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from unicontrol_data import jsbsim_dir


MODELS_DIR = jsbsim_dir() / "aircraft"


def sil_airframes() -> tuple[str, ...]:
    """The airframes the embedded SIL can fly: those with a JSBSim model, ``airframes/jsbsim/aircraft/NAME/NAME.xml``
    (the files the plant loads; the others fly only against a real vehicle, with ``--connect``)."""
    return tuple(sorted(d.name for d in MODELS_DIR.iterdir() if (d / f"{d.name}.xml").is_file())) \
        if MODELS_DIR.is_dir() else ()


def free_udp_port(host: str = "127.0.0.1") -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.bind((host, 0))
        return s.getsockname()[1]


class SilPlant:
    def __init__(self, airframe: str, mavlink_port: int, *, seed: int, wind: str, initial: str,
                 sets: dict, lockstep: bool = True, gcs_url: str | None = None, log_path: Path | None = None,
                 physics_hz: float | None = None, sensor_noise: bool = True):
        self.cmd = [sys.executable, "-m", "plant", "--airframe", airframe, "--mode", "pixhawk",
                    "--mavlink", f"udpout:127.0.0.1:{mavlink_port}",
                    "--gcs", gcs_url or "none",
                    *(["--lockstep", "--frozen-start"] if lockstep else ["--realtime"]),
                    "--seed", str(seed), "--wind", wind, "--initial", initial]
        if physics_hz:
            self.cmd += ["--physics-hz", str(physics_hz)]
        if not sensor_noise:
            self.cmd += ["--no-noise"]
        for k, v in sets.items():
            self.cmd += ["--set", f"{k}={v}"]
        self.log_path = log_path
        self.proc: subprocess.Popen | None = None
        self._log = None

    def start(self) -> "SilPlant":
        if self.log_path is not None:
            self.log_path.parent.mkdir(parents=True, exist_ok=True)
            self._log = open(self.log_path, "w+b")  # read back by output_tail()
        else:
            self._log = tempfile.TemporaryFile()
        root = Path(__file__).resolve().parent.parent.parent
        env = dict(os.environ)
        env["PYTHONPATH"] = str(root) + os.pathsep + env.get("PYTHONPATH", "")
        self.proc = subprocess.Popen(self.cmd, stdin=subprocess.DEVNULL, stdout=self._log, stderr=subprocess.STDOUT,
                                     env=env, start_new_session=True)
        return self

    def alive(self) -> bool:
        return self.proc is not None and self.proc.poll() is None

    def output_tail(self, n: int = 2000) -> str:
        if self._log is None:
            return ""
        try:
            self._log.flush()
            self._log.seek(0, os.SEEK_END)
            size = self._log.tell()
            self._log.seek(max(0, size - n))
            return self._log.read().decode("utf-8", "replace")
        except (OSError, ValueError):
            return ""

    def stop(self, timeout_s: float = 5.0) -> int | None:
        if self.proc is None:
            return None
        if self.proc.poll() is None:
            try:
                self.proc.send_signal(signal.SIGINT)
                self.proc.wait(timeout=timeout_s)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait(timeout=timeout_s)
        rc = self.proc.returncode
        if self._log is not None and self.log_path is not None:
            self._log.close()
        return rc

    def __enter__(self):
        return self.start()

    def __exit__(self, *exc):
        self.stop()
