"""``unicontrol px4-mixer``: the PX4 <= v1.13 passthrough mixer carries each normalised signal to its output
as our signals mean it (motor 0 -> PWM_MIN, 1 -> PWM_MAX; servo -1..1 unchanged), in the airframe's order."""

from __future__ import annotations

import pytest

from unicontrol_offboard.airframe import load_airframe
from unicontrol_offboard.cli import main

from ..allocation.conftest import KINDS


def parse_mixers(text: str) -> list[list[tuple[int, ...]]]:
    """PX4's simple-mixer reading of the text: a ``M:`` line opens a mixer, ``S:`` lines are its scalers
    (group, index, -scale, +scale, offset, min, max); every other line is ignored, as PX4's parser does."""
    mixers: list[list[tuple[int, ...]]] = []
    for line in text.splitlines():
        if len(line) > 1 and line[0].isupper() and line[1] == ":":
            tag, args = line[0], [int(v) for v in line[2:].split()]
            if tag == "M":
                mixers.append([])
            elif tag == "S":
                mixers[-1].append(tuple(args))
            else:
                raise AssertionError(f"unexpected mixer tag {line!r}")
    return mixers


def evaluate(scaler: tuple[int, ...], u: float) -> float:
    """One PX4 scaler: (u × -scale or +scale) + offset, clamped to [min, max], all /10000."""
    _, _, neg, pos, offset, lo, hi = (v / 10000.0 for v in scaler)
    y = u * (neg if u < 0 else pos) + offset
    return min(hi, max(lo, y))


@pytest.mark.parametrize("kind", [k for k in KINDS if len(load_airframe(k).outputs) <= 8])
def test_each_output_passes_its_signal_scaled_as_our_normalisation_means_it(capsys, kind):
    af = load_airframe(kind)
    assert main(["px4-mixer", kind]) == 0
    mixers = parse_mixers(capsys.readouterr().out)
    assert len(mixers) == len(af.outputs)
    for i, (name, scalers) in enumerate(zip(af.outputs, mixers)):
        (s,) = scalers
        assert s[:2] == (0, i), f"output {i} ({name}) must read control group 0, index {i}"
        if af.output_function(name).startswith("Motor"):
            assert evaluate(s, 0.0) == -1.0 and evaluate(s, 1.0) == 1.0 and evaluate(s, 0.5) == 0.0
        else:
            for u in (-1.0, -0.3, 0.0, 0.7, 1.0):
                assert evaluate(s, u) == pytest.approx(u)


def test_written_to_a_file_and_bad_airframe_exits_2(tmp_path, capsys):
    out = tmp_path / "mixers" / "unicontrol.main.mix"
    assert main(["px4-mixer", "agile_fixed_wing", "--out", str(out)]) == 0
    assert len(parse_mixers(out.read_text())) == len(load_airframe("agile_fixed_wing").outputs)
    assert main(["px4-mixer", "no_such_airframe"]) == 2
    assert "no_such_airframe" in capsys.readouterr().err


def test_more_outputs_than_one_control_group_carries_is_refused_by_mixer_and_fly(capsys, tmp_path):
    """The tilt-wing has 10 outputs; one SET_ACTUATOR_CONTROL_TARGET carries 8 (several groups: not done)."""
    assert len(load_airframe("tilt_wing").outputs) > 8
    assert main(["px4-mixer", "tilt_wing"]) == 2
    assert "10 outputs" in capsys.readouterr().err
    from unicontrol_offboard.missions.loader import MISSIONS_DIR

    mission = tmp_path / "tw.toml"
    mission.write_text((MISSIONS_DIR / "quad_hover.toml").read_text().replace('airframe = "quadrotor"',
                                                                             'airframe = "tilt_wing"'))
    assert main(["fly", str(mission), "--connect", "udpin:127.0.0.1:0", "--yes", "--log-dir", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert "tilt_wing" in err and "10 outputs" in err and not (tmp_path / "o").exists()
