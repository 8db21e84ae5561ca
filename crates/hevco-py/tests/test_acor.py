"""ACO_R from Python: ask/tell and `minimize(fn)` reproduce the Rust `acor::minimize` run."""

from __future__ import annotations

import pickle

import pytest

import hevco

PARAMS = dict(archive_size=10, n_ants=3, q=0.1, xi=0.85, max_evaluations=600)
BOUNDS = [(-3.0, 7.0)] * 4


def sphere(x):
    return sum(v * v for v in x)


def test_minimize_python_sphere_equals_rust():
    rust = hevco.acor_minimize("sphere", BOUNDS, seed=42, **PARAMS)
    python = hevco.Acor(BOUNDS, seed=42, **PARAMS).minimize(sphere)
    assert python == rust
    assert rust["evaluations"] == 600
    assert rust["termination"] == "max_evaluations"
    assert rust["f"] < 1e-2


def test_ask_tell_loop_equals_rust():
    rust = hevco.acor_minimize("rosenbrock", [(-5.0, 10.0)] * 2, seed=7, **PARAMS)
    opt = hevco.Acor([(-5.0, 10.0)] * 2, seed=7, **PARAMS)
    while opt.termination is None:
        xs = opt.ask()
        opt.tell([100.0 * (x[1] - x[0] * x[0]) ** 2 + (x[0] - 1.0) ** 2 for x in xs])
    x, f = opt.best
    assert (x, f) == (rust["x"], rust["f"])
    assert opt.evaluations == rust["evaluations"]


def test_batch_objective_and_numpy_costs():
    np = pytest.importorskip("numpy")
    rust = hevco.acor_minimize("sphere", BOUNDS, seed=3, **PARAMS)
    opt = hevco.Acor(BOUNDS, seed=3, **PARAMS)
    solution = opt.minimize(lambda xs: (np.asarray(xs) ** 2).sum(axis=1), batch=True)
    assert solution["x"] == pytest.approx(rust["x"], rel=1e-12)
    assert solution["evaluations"] == rust["evaluations"]


def test_checkpoint_resume_is_exact():
    rust = hevco.acor_minimize("sphere", BOUNDS, seed=11, **PARAMS)
    opt = hevco.Acor(BOUNDS, seed=11, **PARAMS)
    for _ in range(5):
        xs = opt.ask()
        opt.tell([sphere(x) for x in xs])
    xs = opt.ask()  # an outstanding batch is part of the state
    restored = pickle.loads(pickle.dumps(opt))
    restored.tell([sphere(x) for x in xs])
    assert restored.minimize(sphere) == rust


def test_target_and_termination():
    opt = hevco.Acor(BOUNDS, seed=1, target_cost=1e-3)
    solution = opt.minimize(sphere)
    assert solution["termination"] == "target_reached"
    assert solution["f"] <= 1e-3
    assert opt.record()["best_cost"] == solution["f"]
    xs, fs = opt.archive
    assert len(xs) == len(fs) == 50 and fs == sorted(fs)


def test_objective_errors_propagate():
    def broken(x):
        raise RuntimeError("boom")

    with pytest.raises(RuntimeError, match="boom"):
        hevco.Acor(BOUNDS, seed=1).minimize(broken)


def test_nan_objective_is_refused():
    import hevco as h

    opt = h.Acor([(-1.0, 1.0)], seed=1)
    with pytest.raises(ValueError, match="nan"):
        opt.minimize(lambda x: float("nan"))
