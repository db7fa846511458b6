"""The options ``fly`` and ``sweep`` share (cli/options.py): each bad value a UsageError naming the option."""

from __future__ import annotations

import pytest

from unicontrol_offboard.cli import UsageError
from unicontrol_offboard.cli.options import check_wind_option, load_with_gains, parse_plant_sets


def test_plant_sets_are_name_value_pairs_stripped():
    assert parse_plant_sets([" thrust_scale = 0.9", "EST_YAW_SD=0", "note=a=b"]) == {
        "thrust_scale": "0.9", "EST_YAW_SD": "0", "note": "a=b"}
    with pytest.raises(UsageError, match=r"--plant-set 'thrust_scale': expected NAME=VALUE"):
        parse_plant_sets(["thrust_scale"])


def test_wind_option_is_the_plants_grammar():
    assert check_wind_option("steady:3:0:0+turb:6") == "steady:3:0:0+turb:6"
    with pytest.raises(UsageError, match=r"--wind 'gale': unknown wind term 'gale'"):
        check_wind_option("gale")


def test_mission_with_gains_named_on_the_command_line():
    mission, airframe = load_with_gains("quad_hover", ["K_pp=0.3", "hover:K_pd=0.2"], sil=True)
    assert mission.gains["K_pp"] == 0.3 and airframe.name == "quadrotor"
    with pytest.raises(UsageError, match="--gain"):
        load_with_gains("quad_hover", ["K_zz=1"])
    with pytest.raises(UsageError, match="no such mission"):
        load_with_gains("no_such_mission", [])
