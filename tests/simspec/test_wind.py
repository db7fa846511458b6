"""The wind spec grammar (simspec/wind.py), as the offboard check and the plant both read it: the spellings a
user may write, the terms it refuses and how, and the values a spec stands for."""

from __future__ import annotations

import pytest

from simspec.wind import WindSpec, WindSpecError, default_severity, parse_wind


@pytest.mark.parametrize("text", ["none", "", None, "  Calm ", "NONE"])
def test_calm_spellings_are_no_wind(text):
    assert parse_wind(text) == WindSpec() and not parse_wind(text).has_turbulence


def test_terms_in_any_order_and_case_with_blanks():
    w = parse_wind(" Gust:2:5:1.5 + TURB:6:4 + steady: 0 : 4 : 0 ")
    assert w.steady_ned_m_s == (0.0, 4.0, 0.0)
    assert (w.turb_w20_m_s, w.turb_severity, w.turb_type) == (6.0, 4, 3)
    assert (w.gust_m_s, w.gust_period_s, w.gust_duration_s) == (2.0, 5.0, 1.5)
    assert parse_wind(w) is w  # a parsed spec passes through


@pytest.mark.parametrize("w20_m_s, severity", [(0.0, 3), (7.62, 3), (7.7, 4), (15.24, 4), (15.3, 6)])
def test_default_severity_follows_the_mil_spec_bands(w20_m_s, severity):
    # 25 fps (7.62 m/s) and 50 fps (15.24 m/s): light, moderate, severe
    assert default_severity(w20_m_s) == severity == parse_wind(f"turb:{w20_m_s}").turb_severity


@pytest.mark.parametrize("text, words", [
    ("gale", "unknown wind term 'gale'"), ("steady:1:2", "expected 3..3 numbers, got 2"),
    ("turb:x", "not a number"), ("turb:inf", "finite"), ("turb:3:2.5", "severity must be an integer"),
    ("turb:3:3:5", "type must be 3"), ("gust:2:0", "period and duration > 0"),
    ("turb:3+turb:4", "given twice"), ("steady:1:0:0+steady:2:0:0", "given twice"),
])
def test_bad_specs_name_the_term(text, words):
    with pytest.raises(WindSpecError, match=words.replace("(", r"\(").replace(".", r"\.")):
        parse_wind(text)
