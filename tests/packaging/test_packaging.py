"""unicontrol installs as a wheel and runs from any folder (issue 12 §5).

``test_every_package_is_listed`` is fast: pyproject.toml lists its packages by hand (the data folders are mapped
sub-packages), so a new package folder that is not listed would be missing from the wheel. The wheel test builds
the wheel, installs it in a fresh virtual environment and flies a short mission from a temporary folder, where no
source tree is in reach."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import tomllib
import venv
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
CODE = ("unicontrol_offboard", "plant", "mavio", "px4dds", "simspec", "unicontrol_data")


def _listed() -> set[str]:
    return set(tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]["packages"])


def test_every_package_is_listed():
    found = set()
    for top in CODE:
        base = ROOT / top
        if not base.is_dir():
            continue
        for d in [base, *[p for p in base.rglob("*") if p.is_dir()]]:
            if "__pycache__" in d.parts or not any(d.glob("*.py")):
                continue
            found.add(".".join(d.relative_to(ROOT).parts))
    missing = found - _listed()
    assert not missing, f"packages with modules that pyproject.toml does not list: {sorted(missing)}"
    assert {"unicontrol_data.airframes", "unicontrol_data.missions"} <= _listed()


def test_the_data_resolves_to_this_checkout():
    import unicontrol_data

    assert unicontrol_data.airframes_dir() == ROOT / "airframes"
    assert (unicontrol_data.jsbsim_dir() / "aircraft" / "quadrotor" / "quadrotor.xml").is_file()
    assert (unicontrol_data.missions_dir() / "quad_hover.toml").is_file()


def _run(cmd, **kw) -> subprocess.CompletedProcess:
    return subprocess.run(cmd, capture_output=True, text=True, timeout=600, **kw)


@pytest.mark.slow
def test_the_wheel_flies_a_mission_from_another_folder(tmp_path):
    wheels = tmp_path / "wheels"
    built = _run([sys.executable, "-m", "pip", "wheel", "--no-deps", "-q", "-w", str(wheels), str(ROOT)])
    assert built.returncode == 0, built.stderr[-2000:]
    wheel = next(wheels.glob("unicontrol-*.whl"))
    env_dir = tmp_path / "venv"
    # the dependencies come from this interpreter's site-packages (no download); unicontrol itself from the wheel
    venv.EnvBuilder(system_site_packages=True, with_pip=True).create(env_dir)
    py = env_dir / "bin" / "python"
    inst = _run([str(py), "-m", "pip", "install", "--no-deps", "--no-index", "-q", str(wheel)])
    assert inst.returncode == 0, inst.stderr[-2000:]
    work = tmp_path / "elsewhere"
    work.mkdir()
    clean = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    where = _run([str(py), "-c", "import unicontrol_offboard, plant, unicontrol_data as d; "
                  "print(unicontrol_offboard.__file__); print(plant.__file__); print(d.missions_dir())"],
                 cwd=work, env=clean)
    assert where.returncode == 0, where.stderr
    for line in where.stdout.split():
        assert str(env_dir) in line, f"not from the wheel: {line}"  # the checkout's editable install is not used
    listing = _run([str(env_dir / "bin" / "unicontrol"), "missions", "--json"], cwd=work, env=clean)
    assert listing.returncode == 0, listing.stderr
    names = {m["name"] for m in json.loads(listing.stdout)["missions"]}
    assert {"quad_hover", "quad_rolling_flip_case1", "fw_aggressive_turnaround"} <= names
    mine = work / "my_hover.toml"  # a user's own mission, in the current folder, flown by name
    text = (ROOT / "missions" / "quad_hover.toml").read_text().replace('name = "quad_hover"', 'name = "my_hover"')
    mine.write_text(text)
    fly = _run([str(env_dir / "bin" / "unicontrol"), "fly", "my_hover", "--log-dir", str(work / "run")],
               cwd=work, env=clean)
    report = json.loads((work / "run" / "report.json").read_text())
    assert report["mission"] == "my_hover" and report["completed"], fly.stderr[-2000:]
    assert fly.returncode == 0, fly.stdout[-2000:] + fly.stderr[-2000:]
