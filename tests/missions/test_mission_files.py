"""Where mission and airframe files come from: bundled by name, the current folder's by name, or any by path."""

from __future__ import annotations

from pathlib import Path

import pytest

from unicontrol_offboard.airframe import AirframeError, load_airframe
from unicontrol_offboard.missions.loader import (MAX_MISSION_BYTES, MISSIONS_DIR, MissionError, find_mission,
                                                 load_mission, local_missions)

ROOT = Path(__file__).resolve().parents[2]


def test_a_name_is_a_bundled_mission(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert find_mission("quad_hover") == MISSIONS_DIR / "quad_hover.toml"
    assert load_mission("quad_hover").name == "quad_hover"


def test_a_mission_in_the_current_folder_shadows_the_bundled_one(tmp_path, monkeypatch):
    text = (MISSIONS_DIR / "quad_hover.toml").read_text()
    (tmp_path / "quad_hover.toml").write_text(text.replace('name = "quad_hover"', 'name = "mine"'))
    (tmp_path / "pyproject.toml").write_text("[project]\nname = 'x'\n")  # not a mission: not listed
    monkeypatch.chdir(tmp_path)
    assert find_mission("quad_hover") == tmp_path / "quad_hover.toml"
    assert load_mission("quad_hover").name == "mine"
    assert local_missions() == [tmp_path / "quad_hover.toml"]


def test_unknown_names_and_paths_are_named(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    with pytest.raises(MissionError, match="no such mission .*quad_hover"):
        find_mission("no_such_mission")
    with pytest.raises(MissionError, match="nowhere.toml: <file>: no such mission file"):
        find_mission("nowhere.toml")


def test_a_mission_may_name_its_airframe_by_a_path_relative_to_itself(tmp_path, monkeypatch):
    (tmp_path / "frames").mkdir()
    (tmp_path / "frames" / "my_quad.toml").write_text((ROOT / "airframes" / "quadrotor.toml").read_text())
    text = (MISSIONS_DIR / "quad_hover.toml").read_text().replace('airframe = "quadrotor"',
                                                                   'airframe = "frames/my_quad.toml"')
    assert 'frames/my_quad.toml' in text
    (tmp_path / "m.toml").write_text(text)
    monkeypatch.chdir(ROOT)  # resolved against the mission file, not the current folder
    m = load_mission(tmp_path / "m.toml")
    assert m.airframe == "quadrotor" and m.airframe_file == str((tmp_path / "frames" / "my_quad.toml").resolve())
    assert load_airframe(m.airframe_file).mass_kg == load_airframe("quadrotor").mass_kg


def test_a_huge_mission_file_is_refused_before_it_is_parsed(tmp_path):
    p = tmp_path / "huge.toml"
    p.write_text("[mission]\n" + "# padding\n" * (MAX_MISSION_BYTES // 10 + 1))
    with pytest.raises(MissionError, match="larger than a mission file can be"):
        load_mission(p)


def test_an_airframe_file_that_is_not_utf8_is_named(tmp_path):
    p = tmp_path / "bad.toml"
    p.write_bytes(b"[airframe]\nname = \"\xff\xfe\"\n")
    with pytest.raises(AirframeError, match=r"bad.toml: <file>: not UTF-8"):
        load_airframe(p)
