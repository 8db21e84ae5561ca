"""Bad input raises ValueError with the CLI's one-line message (without `error: `)."""

from __future__ import annotations

import pytest

import hevco


def raises(fn, *args, **kwargs) -> str:
    with pytest.raises(ValueError) as info:
        fn(*args, **kwargs)
    return str(info.value)


def test_missing_config_file(cli, tmp_path):
    path = tmp_path / "nope.toml"
    assert raises(hevco.simulate, config=path) == cli.error("simulate", "--config", path)


def test_unknown_config_key(cli, tmp_path):
    path = tmp_path / "bad.toml"
    path.write_text("[body]\nmas_kg = 1200.0\n")
    expected = cli.error("simulate", "--config", path)
    assert raises(hevco.simulate, config=path) == expected
    assert raises(hevco.optimize, config=path) == cli.error("optimize", "--config", path, "--out", tmp_path / "o")


def test_invalid_config_value(cli, tmp_path):
    path = tmp_path / "bad.toml"
    path.write_text("[outer]\nmax_evaluations = 3\n")
    assert raises(hevco.optimize, config=path) == cli.error("optimize", "--config", path, "--out", tmp_path / "o")


def test_missing_cycle_file(cli, tmp_path):
    path = str(tmp_path / "nope.csv")
    assert raises(hevco.simulate, cycle=path) == cli.error("simulate", "--cycle", path)


def test_bad_cycle_csv(cli, tmp_path):
    path = tmp_path / "bad.csv"
    path.write_text("time_s,speed_mps\n0,0\n1,-3\n2,1\n")
    assert raises(hevco.simulate, cycle=str(path)) == cli.error("simulate", "--cycle", path)
    path.write_text("time_s,velocity\n0,0\n1,2\n")
    assert raises(hevco.simulate, cycle=str(path)) == cli.error("simulate", "--cycle", path)


def test_bad_engine_map(cli, data, tmp_path):
    path = tmp_path / "engine.toml"
    good = (data / "maps" / "engine_si41.toml").read_text()
    path.write_text(good.replace("[", "(", 1))
    assert raises(hevco.simulate, engine_map=path) == cli.error("simulate", "--engine-map", path)
    missing = tmp_path / "none.toml"
    assert raises(hevco.simulate, motor_map=missing) == cli.error("simulate", "--motor-map", missing)


def test_bad_design_value_names_the_key(cli):
    expected = cli.error("simulate", "--ice-kw", "-5")
    got = raises(hevco.simulate, {"ice_kw": -5})
    # same message; the key is named as in Python (`ice_kw`) rather than as the flag (`--ice-kw`)
    assert got == expected.replace("--ice-kw", "ice_kw")
    assert raises(hevco.simulate, {"tau_s": 0}) == cli.error("simulate", "--tau-s", "0").replace("--tau-s", "tau_s")
    assert "unknown key `power`" in raises(hevco.simulate, {"power": 3})


def test_budget_override(cli, tmp_path):
    expected = cli.error("optimize", "--outer-evaluations", "5", "--out", tmp_path / "o")
    got = raises(hevco.optimize, outer_evaluations=5)
    assert got == expected.replace("(from the command-line flags)", "(from the keyword arguments)")


def test_acor_errors_are_value_errors():
    assert "bounds[0] = (1, 0) is invalid" in raises(hevco.Acor, [(1.0, 0.0)])
    opt = hevco.Acor([(0.0, 1.0)], archive_size=4, max_evaluations=20)
    opt.ask()
    assert raises(opt.tell, [1.0]) == "tell() got 1 costs but the outstanding batch has 4 ants"


def test_simulate_runs_each_cycle_and_refuses_weights(cli, data):
    udds = str(data / "cycles" / "udds.csv")
    expected = cli.json("simulate", "--json", "--cycle", "nedc", "--cycle", udds)
    got = hevco.simulate(cycle=["nedc", udds]).summary
    assert got == expected
    assert [c["cycle"]["name"] for c in got["mix"]["cycles"]] == ["NEDC", udds]
    expected = cli.error("simulate", "--cycle", "nedc@0.5")
    assert raises(hevco.simulate, cycle="nedc@0.5") == expected.replace("--cycle", "cycle")


def test_simulate_refuses_arguments_of_another_controller(cli):
    expected = cli.error("simulate", "--ems", "dp", "--tau-s", "50")
    got = raises(hevco.simulate, {"tau_s": 50}, ems="dp")
    assert got == expected.replace("--tau-s", "tau_s").replace("--ems", "ems").replace(
        "`ems dp`", "`ems=\"dp\"`"
    ).replace("`ems rule`", "`ems=\"rule\"`"), (got, expected)


def test_bad_cycle_weight(cli, tmp_path):
    expected = cli.error("optimize", "--cycle", "nedc@-1", "--out", tmp_path / "o")
    assert raises(hevco.optimize, cycle="nedc@-1") == expected.replace("--cycle", "cycle")


def test_bad_controller():
    assert raises(hevco.simulate, ems="fuzzy") == "ems: got `fuzzy`; allowed: rule, ecms or dp"
