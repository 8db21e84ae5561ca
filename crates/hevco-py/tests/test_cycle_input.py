"""Cycle input from Python (issue 25 case 8): a dict takes every unit a CSV takes, extra columns are
ignored with a warning, implausible values are refused with the likely unit, and a mix's weights sum
to 1 or are all omitted: the same rules and messages as the CLI's."""

from __future__ import annotations

import warnings

import pytest

import hevco

# 0 → 36 km/h in 10 s, 20 s at 36 km/h, 36 → 0 in 10 s (1 s steps).
KMH = [min(3.6 * t, 36.0, 3.6 * (40 - t)) for t in range(41)]
TIMES = [float(t) for t in range(41)]


def fuel(cycle) -> float:
    return hevco.simulate(cycle=cycle).summary["fuel_l_per_100km"]


def message(fn, **kwargs) -> str:
    with pytest.raises(ValueError) as err:
        fn(**kwargs)
    return str(err.value)


def test_a_dict_takes_every_unit_a_csv_takes(tmp_path):
    mps = fuel({"time_s": TIMES, "speed_mps": [v / 3.6 for v in KMH]})
    assert fuel({"time_s": TIMES, "speed_kmh": KMH}) == pytest.approx(mps, rel=1e-12)
    mph = [v / 1.609344 for v in KMH]
    assert fuel({"time_s": TIMES, "speed_mph": mph}) == pytest.approx(mps, rel=1e-12)
    assert fuel({"time_ms": [t * 1000 for t in TIMES], "Speed (km/h)": KMH}) == pytest.approx(mps, rel=1e-12)
    # The dict and the CSV of the same columns give the same cycle.
    path = tmp_path / "mph.csv"
    path.write_text("time_s,speed_mph\n" + "".join(f"{t},{v!r}\n" for t, v in zip(TIMES, mph)))
    assert fuel({"time_s": TIMES, "speed_mph": mph}) == fuel(str(path))


def test_extra_columns_are_ignored_with_a_warning(tmp_path):
    base = fuel({"time_s": TIMES, "speed_kmh": KMH})
    cycle = {"time_s": TIMES, "speed_kmh": KMH, "road_type": ["urban"] * 41, "gear": [2] * 41}
    with pytest.warns(UserWarning, match=r"ignored column\(s\) `road_type` \(column 3\), `gear` \(column 4\)"):
        assert fuel(cycle) == base
    path = tmp_path / "semi.csv"
    path.write_text("time_s;speed_kmh;cycRoadType\n" + "".join(f"{t};{v!r};0\n" for t, v in zip(TIMES, KMH)))
    with pytest.warns(UserWarning, match=r"semi.csv: note: ignored column\(s\) `cycRoadType`"):
        assert fuel(str(path)) == base
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        fuel({"time_s": TIMES, "speed_kmh": KMH})  # every column read: no warning


def test_implausible_values_are_refused_with_the_likely_unit(cli, tmp_path):
    fast = {"time_s": TIMES, "speed_mps": [v * 3 for v in KMH]}  # km/h-like values, 389 km/h
    err = message(hevco.simulate, cycle=fast)
    assert "custom, row 7, column `speed_mps`: got 75.6 m/s" in err and "name the column speed_kmh" in err, err
    err = message(hevco.simulate, cycle={"time_s": [t * 1000 for t in TIMES], "speed_kmh": KMH})
    assert "column `time_s`: got 1000 after 0" in err and "time_ms" in err, err
    # A CSV file: the CLI's message, word for word.
    path = tmp_path / "ms.csv"
    path.write_text("time_s,speed_mps\n0,0\n1000,1\n2000,2\n")
    assert message(hevco.simulate, cycle=str(path)) == cli.error("simulate", "--cycle", path)


def test_mix_weights_sum_to_one_or_are_all_omitted(cli, tmp_path):
    expected = cli.error("optimize", "--cycle", "nedc@0.5", "--cycle", "udds@0.3", "--out", tmp_path / "o")
    got = message(hevco.Study, cycle=["nedc@0.5", "udds@0.3"])
    assert got == expected.replace("--cycle", "cycle")
    err = message(hevco.Study, cycle=[("nedc", 0.5), {"time_s": TIMES, "speed_kmh": KMH}])
    assert "0.5 (nedc) + 1 (" in err and "= 1.5" in err, err
    hevco.Study(cycle=[("nedc", 0.6), ("udds", 0.4)])
    hevco.Study(cycle=["nedc", "udds"])
