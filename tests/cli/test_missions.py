"""``unicontrol missions``: the listing matches the files, a bad file is named and the rest still listed; a
mission whose airframe has no SIL plant model is refused by ``fly``/``sweep`` before any plant starts."""

from __future__ import annotations

import json

import pytest

from unicontrol_offboard.cli import main
from unicontrol_offboard.missions.loader import MISSIONS_DIR, MissionError, load_mission, shipped_missions
from unicontrol_offboard.runner.sil import MODELS_DIR, sil_airframes


def listing(capsys, *argv):
    rc = main(["missions", *argv, "--json"])
    return rc, json.loads(capsys.readouterr().out)


def test_lists_every_shipped_mission_as_loaded(capsys):
    rc, obj = listing(capsys)
    assert rc == 0
    names = [e["name"] for e in obj["missions"]]
    assert names == [load_mission(p).name for p in sorted(MISSIONS_DIR.glob("*.toml"))]
    for e in obj["missions"]:
        m = load_mission(e["path"])
        assert e["airframe"] == m.airframe and e["start"] == m.sil.initial
        assert [s["kind"] for s in e["segments"]] == [s.kind for s in m.segments]
        assert [s["maneuver"] for s in e["segments"]] == [s.maneuver for s in m.segments]
        assert [(c["metric"], c["limit"]) for c in e["criteria"]] == [(c.metric, c.limit) for c in m.criteria]
        assert e["sil"] is (m.airframe in sil_airframes())


def test_sil_airframes_are_the_jsbsim_models():
    sil = sil_airframes()
    assert "quadrotor" in sil and "agile_fixed_wing" in sil
    for name in sil:
        assert (MODELS_DIR / name / f"{name}.xml").is_file()
    assert "tailsitter" not in sil  # an airframe of the library without a plant model (fly --connect only)


def test_bad_file_is_named_and_the_others_still_listed(tmp_path, capsys):
    (tmp_path / "a_bad.toml").write_text('[mission]\nname = "x"\n')
    good = (MISSIONS_DIR / "quad_hover.toml").read_text()
    (tmp_path / "b_good.toml").write_text(good)
    rc, obj = listing(capsys, str(tmp_path))
    assert rc == 2
    bad, ok = obj["missions"]
    assert "a_bad.toml" in bad["error"] and "mission.airframe" in bad["error"]
    assert ok["name"] == "quad_hover" and "error" not in ok
    rc = main(["missions", str(tmp_path)])  # the table names the file too
    out = capsys.readouterr().out
    assert rc == 2 and "a_bad.toml: mission.airframe" in out and "quad_hover" in out


def test_missing_path_exits_2(tmp_path, capsys):
    assert main(["missions", str(tmp_path / "nope")]) == 2
    assert "nope: no such mission file or directory" in capsys.readouterr().err


def test_unknown_mission_name_lists_the_missions():
    with pytest.raises(MissionError) as exc:
        load_mission("no_such_mission")
    for p in shipped_missions():
        assert p.stem in str(exc.value)


@pytest.mark.parametrize("command", [["fly"], ["sweep", "--seeds", "1"]])
def test_sil_refuses_an_airframe_without_a_plant_model(tmp_path, capsys, command):
    text = (MISSIONS_DIR / "quad_hover.toml").read_text().replace('airframe = "quadrotor"', 'airframe = "tailsitter"')
    assert 'airframe = "tailsitter"' in text
    path = tmp_path / "tailsitter_hover.toml"
    path.write_text(text)
    rc = main([command[0], str(path), *command[1:], "--log-dir", str(tmp_path / "runs")])
    err = capsys.readouterr().err
    assert rc == 2
    assert "mission.airframe" in err and "'tailsitter'" in err and "--connect" in err
    assert not (tmp_path / "runs").exists()  # refused before anything flew or was written
