"""`hevco.tune` against `hevco tune --json`: the same tuned control and figures."""

from __future__ import annotations

import pytest

import hevco


def test_tune_equals_cli_and_is_within_five_percent_of_dp(cli):
    expected = cli.json("tune", "--json", "--ice-kw", "60", "--batt-kwh", "15", "--em-kw", "70")
    got = hevco.tune({"ice_kw": 60, "batt_kwh": 15, "em_kw": 70})
    assert got == expected
    assert got["all_ok"]
    assert got["dp_reference"]["gap_pct"] <= 5.0
    assert set(got["control"]) == {
        "tau_s", "engine_on_fraction", "engine_min_load_fraction", "engine_max_load_fraction",
        "charge_trigger_soc", "charge_c_rate", "engine_off_ratio", "brake_charge_fraction",
    }


def test_tune_rejects_an_unknown_key():
    with pytest.raises(ValueError, match="unknown key `tau_s`"):
        hevco.tune({"tau_s": 3})
