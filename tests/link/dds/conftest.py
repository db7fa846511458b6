"""Fixtures: a scripted PX4 peer (tests/link/dds/px4_peer.py) in its own process on a free DDS domain, and a
DdsLink to it. Every participant stays on 127.0.0.1 (px4dds.config's loopback configuration)."""

from __future__ import annotations

import contextlib
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from px4dds.config import loopback_uri, pick_free_domain

os.environ["CYCLONEDDS_URI"] = loopback_uri()
ROOT = Path(__file__).resolve().parents[3]
_USED: set[int] = set()


def free_domain() -> int:
    d = pick_free_domain(start=120, exclude=frozenset(_USED))
    _USED.add(d)
    return d


class PeerProcess:
    def __init__(self, domain: int, set_name: str, *options: str):
        self.domain = domain
        env = dict(os.environ, PYTHONPATH=str(ROOT))
        self.proc = subprocess.Popen([sys.executable, "-m", "tests.link.dds.px4_peer", str(domain), set_name, *options],
                                     cwd=ROOT, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        line = self.proc.stdout.readline()
        assert line.strip() == "READY", line + self.proc.stderr.read()

    def stop(self) -> dict:
        if self.proc.poll() is None:
            self.proc.terminate()
        out, err = self.proc.communicate(timeout=10)
        rows = [l for l in out.splitlines() if l.startswith("STATS ")]
        assert rows, err
        return json.loads(rows[-1][6:])


@contextlib.contextmanager
def peer(set_name: str = "1.16", *options: str, domain: int | None = None):
    p = PeerProcess(domain if domain is not None else free_domain(), set_name, *options)
    try:
        yield p
    finally:
        if p.proc.poll() is None:
            p.proc.kill()
            p.proc.wait()


@pytest.fixture
def quad():
    from unicontrol_offboard.airframe import load_airframe

    return load_airframe("quadrotor")
