"""`battery_map=`: the shared battery cell tables loaded as `--battery-map` and `[maps] battery` load
them (issue 14), in simulate, tune, optimize and `Study`, with the CLI's numbers and messages."""

from __future__ import annotations

import shutil

import pytest

import hevco


def without_elapsed(result: dict) -> dict:
    return {k: v for k, v in result.items() if k != "elapsed_s"}


def test_simulate_equals_cli(cli, data):
    table = data / "maps" / "battery_li_nmc_1rc_scaled14ah_293K.csv"
    expected = cli.json("simulate", "--json", "--battery-map", table)
    got = hevco.simulate(battery_map=table).summary
    assert got == expected
    assert got["fuel_l_per_100km"] != hevco.simulate().summary["fuel_l_per_100km"]
    # ADVISOR's Rint table: its 25 °C capacity, 7.035 Ah → 9 kWh / (3.6 V · 7.035 Ah) = 355 cells
    rint = hevco.simulate(battery_map=data / "maps" / "battery_saft_li7_rint.csv").summary
    assert rint["design"]["n_cells"] == 355


def test_the_config_key_is_relative_to_the_config_file(data, tmp_path):
    table = data / "maps" / "battery_li_nmc_1rc_scaled14ah_293K.csv"
    sub = tmp_path / "sub"
    sub.mkdir()
    shutil.copy(table, sub / "cell.csv")
    (sub / "c.toml").write_text('[maps]\nbattery = "cell.csv"\n')
    by_key = hevco.simulate(config=sub / "c.toml").summary
    assert by_key == hevco.simulate(battery_map=table).summary
    # the argument wins over the key, as the flag does
    rint = data / "maps" / "battery_saft_li7_rint.csv"
    assert hevco.simulate(config=sub / "c.toml", battery_map=rint).summary == hevco.simulate(
        battery_map=rint
    ).summary


def test_tune_and_optimize_equal_cli(cli, data, small_config, tmp_path):
    table = data / "maps" / "battery_li_nmc_1rc_scaled14ah_293K.csv"
    sizes = ["--ice-kw", "60", "--batt-kwh", "15", "--em-kw", "70"]
    expected = cli.json("tune", "--json", "--config", small_config, *sizes, "--battery-map", table)
    got = hevco.tune({"ice_kw": 60, "batt_kwh": 15, "em_kw": 70}, config=small_config, battery_map=table)
    assert got == expected
    expected = cli.json(
        "optimize", "--config", small_config, "--seed", "3", "--battery-map", table,
        "--out", tmp_path / "o", "-q", "--json",
    )
    got = hevco.optimize(small_config, seed=3, battery_map=table)
    assert without_elapsed(got) == without_elapsed(expected)
    assert hevco.Study(small_config, battery_map=table).config["maps"]["battery"] == str(table)


def test_a_broken_table_is_refused_with_the_clis_message(cli, tmp_path):
    bad = tmp_path / "bad.csv"
    bad.write_text("soc_frac,ocv_V,r0_ohm,r1_ohm,c1_F\n0,3.5,0.01,0.005,6000\n1,abc,0.01,0.003,9000\n")
    with pytest.raises(ValueError) as err:
        hevco.simulate(battery_map=bad)
    assert str(err.value) == cli.error("simulate", "--battery-map", bad)
    assert "line 3, column `ocv_V`" in str(err.value)
    with pytest.raises(ValueError, match="cannot read the battery map"):
        hevco.Study(battery_map=tmp_path / "missing.csv")
