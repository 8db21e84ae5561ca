"""`hevco.optimize` / `hevco.sweep` / the `Study` ask/tell loop against `hevco optimize` and
`hevco sweep` with the same seed and config."""

from __future__ import annotations

import csv

import pytest

import hevco


def without_elapsed(result: dict) -> dict:
    return {k: v for k, v in result.items() if k != "elapsed_s"}


@pytest.fixture(scope="module")
def cli_result(cli, small_config, tmp_path_factory):
    out = tmp_path_factory.mktemp("cli") / "results"
    return cli.json("optimize", "--config", small_config, "--seed", "3", "--out", out, "-q", "--json")


def test_optimize_equals_cli(cli_result, small_config):
    got = hevco.optimize(config=small_config, seed=3)
    assert "history" not in got
    assert got["after"]["design"] == cli_result["after"]["design"]
    assert got["after"]["objective"] == cli_result["after"]["objective"]
    assert without_elapsed(got) == without_elapsed(cli_result)


def test_thread_count_does_not_matter(small_config):
    one = hevco.optimize(config=small_config, seed=3, threads=1)
    two = hevco.optimize(config=small_config, seed=3, threads=2)
    assert without_elapsed(one) == without_elapsed(two)


def test_python_ask_tell_loop_equals_cli(cli_result, small_config):
    study = hevco.Study(small_config, seed=3)
    state = study.start()
    seen = []
    while not study.is_done(state):
        first, xs = study.ask(state)
        assert len(xs) <= max(study.outer_n_ants, 6)
        # evaluate in reverse order, one at a time: the order must not matter
        evaluations = [study.evaluate(first + j, x) for j, x in reversed(list(enumerate(xs)))]
        progress = study.tell(state, evaluations)
        seen.append(progress["evaluations"])
    assert seen[-1] == 14
    result = study.finish(state)
    assert len(result["history"]) == 14
    assert without_elapsed(hevco.result_without_history(result)) == without_elapsed(cli_result)


def test_checkpoint_resume_is_exact(cli_result, small_config):
    study = hevco.Study(small_config, seed=3)
    state = study.start()
    first, xs = study.ask(state)
    study.tell(state, study.evaluate_batch(first, xs))
    saved = state.to_json()
    restored = hevco.StudyState.from_json(saved)
    result = study.run(restored)
    assert without_elapsed(hevco.result_without_history(result)) == without_elapsed(cli_result)


def test_run_with_an_evaluator_and_a_checkpoint_equals_cli(cli_result, small_config, cli, tmp_path):
    # Study.run is the executor of `hevco optimize`; here each batch comes back reversed, as
    # workers may return it, and every checkpoint is kept
    study = hevco.Study(small_config, seed=3)
    firsts, saved = [], []

    def evaluate(first, xs):
        firsts.append(first)
        return study.evaluate_batch(first, xs, threads=1)[::-1]

    result = study.run(evaluate=evaluate, checkpoint=saved.append)
    assert firsts == [0, 6, 8, 10, 12]
    assert without_elapsed(hevco.result_without_history(result)) == without_elapsed(cli_result)
    # one checkpoint per outer iteration, the last one the finished state, in the CLI's format
    assert [hevco.StudyState.from_json(text).evaluations for text in saved] == [6, 8, 10, 12, 14]
    cli.run("optimize", "--config", small_config, "--seed", "3", "--checkpoint", tmp_path / "ck",
            "--out", tmp_path / "o", "-q")
    cli_state = hevco.StudyState.from_json((tmp_path / "ck" / "state.json").read_text())
    assert [e.to_dict() for e in cli_state.history] == [
        e.to_dict() for e in hevco.StudyState.from_json(saved[-1]).history
    ]


def test_run_checks_what_the_evaluator_returns(small_config):
    study = hevco.Study(small_config, seed=3)
    with pytest.raises(ValueError, match="the candidate asked for"):
        study.run(evaluate=lambda first, xs: [study.evaluate(first + j, [50.0, 5.0, 60.0]) for j in range(len(xs))])
    with pytest.raises(ValueError, match="one per candidate"):
        study.run(evaluate=lambda first, xs: [])

    class Lost(Exception):
        pass

    def lost(first, xs):
        raise Lost("worker gone")

    state = study.start()
    with pytest.raises(Lost, match="worker gone"):
        study.run(state, evaluate=lost)
    assert state.evaluations == 0


def test_tell_checks_the_batch(small_config):
    study = hevco.Study(small_config, seed=3)
    state = study.start()
    first, xs = study.ask(state)
    with pytest.raises(ValueError, match="one per candidate"):
        study.tell(state, [study.evaluate(first, xs[0])])
    with pytest.raises(ValueError, match="the candidate asked for"):
        study.tell(state, [study.evaluate(first + j, [50.0, 5.0, 60.0]) for j in range(len(xs))])
    with pytest.raises(ValueError, match="outstanding"):
        state.to_json()


def test_progress_callback(small_config):
    seen = []
    hevco.optimize(config=small_config, seed=3, progress=seen.append)
    assert [p["evaluations"] for p in seen] == [6, 8, 10, 12, 14]
    assert all(p["budget"] == 14 for p in seen)


def test_sweep_equals_cli(cli, small_config, tmp_path):
    out = tmp_path / "sweep"
    ranges = {"ice_kw": "40:80:20", "batt_kwh": "4:8:4", "em_kw": "60:90:30"}
    run = cli.run(
        "sweep", "--config", small_config, "--out", out, "-q",
        "--ice-kw", ranges["ice_kw"], "--batt-kwh", ranges["batt_kwh"], "--em-kw", ranges["em_kw"],
    )
    assert run.returncode in (0, 1), run.stderr
    with open(out / "sweep.csv") as f:
        rows = list(csv.DictReader(f))
    points = hevco.sweep(config=small_config, **ranges)
    assert len(points) == len(rows) == 3 * 2 * 2
    decimals = {"cost_eur": 2, "objective": 2}
    exact = ["ice_kw", "batt_kwh", "em_kw", "tau_s", "fuel_l_per_100km", "fuel_l_per_100km_corrected"]
    # every rule parameter of the point's control (the columns between τ and the fuel), in full
    # precision: a row replays exactly
    header = list(rows[0])
    control = header[header.index("tau_s") + 1 : header.index("fuel_l_per_100km")]
    assert "engine_on_fraction" in control and "brake_charge_fraction" in control
    exact += control
    for row, point in zip(rows, points):
        assert list(point) == list(row)
        for key in exact:
            assert float(row[key]) == point[key], key
        for key, places in decimals.items():
            assert row[key] == f"{point[key]:.{places}f}", key
        assert row["feasible"] == str(point["feasible"]).lower()
    # a tuple range is the same grid
    assert hevco.sweep((40, 80, 20), (4, 8, 4), (60, 90, 30), config=small_config) == points


def test_study_pickles():
    import pickle

    study = hevco.Study(seed=5, cycle="nedc")
    copy = pickle.loads(pickle.dumps(study))
    assert copy.portable() == study.portable()
    x = [60.0, 6.0, 70.0]
    assert copy.evaluate(7, x) == study.evaluate(7, x)
    evaluation = study.evaluate(7, x)
    assert pickle.loads(pickle.dumps(evaluation)) == evaluation
    assert evaluation.to_dict()["design"]["ice_kw"] == 60.0


def test_reads_a_cli_checkpoint(cli, cli_result, small_config, tmp_path):
    folder = tmp_path / "ckpt"
    cli.run("optimize", "--config", small_config, "--seed", "3", "--out", tmp_path / "o", "-q",
            "--checkpoint", folder)
    state = hevco.StudyState.from_json((folder / "state.json").read_text())
    assert state.evaluations == 14
    study = hevco.Study(small_config, seed=3)
    study.check_state(state)
    result = study.finish(state)
    assert without_elapsed(hevco.result_without_history(result)) == without_elapsed(cli_result)


def test_cycle_mix_equals_cli(cli, data, small_config, tmp_path):
    udds = str(data / "cycles" / "udds.csv")
    expected = cli.json("optimize", "--config", small_config, "--seed", "2", "--cycle", "nedc@0.6",
                        "--cycle", f"{udds}@0.4", "--out", tmp_path / "o", "-q", "--json")
    got = hevco.optimize(small_config, seed=2, cycle=["nedc@0.6", f"{udds}@0.4"])
    assert without_elapsed(got) == without_elapsed(expected)
    assert without_elapsed(hevco.optimize(small_config, seed=2, cycle=[("nedc", 0.6), (udds, 0.4)])) == \
        without_elapsed(expected)


def test_config_cycles_relative_to_the_config_file(cli, data, tmp_path):
    import shutil

    shutil.copy(data / "cycles" / "hwfet.csv", tmp_path / "hwfet.csv")
    config = tmp_path / "mix.toml"
    config.write_text(small_config_text() + '[[cycles]]\npath = "hwfet.csv"\nweight = 0.25\n'
                      '[[cycles]]\npath = "nedc"\nweight = 0.75\n')
    expected = cli.json("optimize", "--config", config, "--out", tmp_path / "o", "-q", "--json")
    assert without_elapsed(hevco.optimize(config)) == without_elapsed(expected)


def small_config_text() -> str:
    from conftest import SMALL_TOML

    return SMALL_TOML
