"""Distributed co-design studies and sweeps on a Ray cluster (Ray Core, the PyPI package ``ray``).

The outer loop runs in the driver (this process) on the executor ``hevco optimize`` runs
(:meth:`hevco.Study.run` with an ``evaluate`` callable); each outer candidate — a whole inner
τ search, hevco's natural unit of work — is a Ray task running the Rust code on one CPU of any node.

**Synchronous mode** (the only mode): each outer iteration asks for ``[outer] n_ants`` candidates,
runs them as parallel tasks, waits for all of them and tells the archive. Candidate ``i``'s inner
search is seeded from the study seed and its sizes alone, so the result is *identical* to
``hevco optimize`` with the same seed and config, whatever the cluster size, the scheduling, the
retries or the order in which tasks finish. To keep a cluster busy, set ``[outer] n_ants`` to its
number of CPUs (or pass ``n_ants="cluster"``, which does that and records it in the result's
config — the CLI then reproduces the run with the same ``n_ants``). The archive size ``k`` and the
budget stay as configured.

An asynchronous mode (refill the archive whenever one task finishes) is not provided: it would
make the result depend on task timing, i.e. not reproducible from the seed.

**Faults**: each task is retried by Ray (``max_retries``, also on Python exceptions); a task that
still fails is resubmitted by the driver (``resubmits``) while the finished tasks of the iteration
are kept. With ``checkpoint=path`` the study state is saved (atomically) after every iteration and
a later call with the same path and inputs continues from it, so a lost driver loses at most one
iteration. The checkpoint path follows the CLI's rules: a symlink is followed (the link stays), a
FIFO or device is written in place, ``-`` is standard output.

Multi-node: start a head (``ray start --head``), join workers (``ray start --address=HEAD:6379``),
install hevco on every node, and run the same script with ``ray.init(address="auto")`` (or
``RAY_ADDRESS``). Inputs travel with the study (config, cycle samples and map text), so workers need
no copies of the files.
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import math
import os
import re
import stat
import sys
import tempfile
from typing import Any, Callable, Optional, Union

import ray

import hevco

__all__ = ["optimize", "sweep"]

# Per-worker-process cache of studies, keyed by the hash of their portable inputs.
_STUDIES: dict = {}


def _study(key: str, portable_box: list) -> "hevco._hevco.Study":
    study = _STUDIES.get(key)
    if study is None:
        portable = portable_box[0]
        if isinstance(portable, ray.ObjectRef):
            portable = ray.get(portable)
        study = hevco._hevco.Study.from_portable(portable)
        if len(_STUDIES) > 8:
            _STUDIES.clear()
        _STUDIES[key] = study
    return study


def _maybe_crash(fault: Optional[dict], indices: list) -> None:
    """Test hook: kills this worker process once for a chosen candidate index."""
    if not fault or fault["index"] not in indices:
        return
    marker = os.path.join(fault["dir"], f"crashed-{fault['index']}")
    if not os.path.exists(marker):
        with open(marker, "w") as f:
            f.write("crashed once\n")
        os._exit(1)


@ray.remote(num_cpus=1)
def _evaluate_chunk(key: str, portable_box: list, first_index: int, xs: list, fault: Optional[dict] = None):
    _maybe_crash(fault, list(range(first_index, first_index + len(xs))))
    return _study(key, portable_box).evaluate_batch(first_index, xs, 1)


def _ensure_ray() -> None:
    if not ray.is_initialized():
        ray.init()


def _cluster_cpus() -> int:
    return max(1, int(ray.cluster_resources().get("CPU", 1)))


def _submit(key, portable_box, first, xs, options, fault):
    return _evaluate_chunk.options(**options).remote(key, portable_box, first, xs, fault)


def _run_chunks(key, portable_box, chunks, options, resubmits, fault) -> list:
    """Runs chunks ``[(first_index, xs), ...]`` as tasks; returns their evaluations in chunk order.
    A task that fails after Ray's own retries is resubmitted; finished chunks are kept."""
    results: dict = {}
    attempts: dict = {}
    pending = {}
    for c, (first, xs) in enumerate(chunks):
        pending[_submit(key, portable_box, first, xs, options, fault)] = c
    while pending:
        done, _ = ray.wait(list(pending), num_returns=1)
        for ref in done:
            c = pending.pop(ref)
            try:
                results[c] = ray.get(ref)
            except (ray.exceptions.RayTaskError, ray.exceptions.WorkerCrashedError,
                    ray.exceptions.ObjectLostError, ray.exceptions.NodeDiedError) as err:
                attempts[c] = attempts.get(c, 0) + 1
                if attempts[c] > resubmits:
                    raise RuntimeError(
                        f"hevco.ray: candidates {chunks[c][0]}..{chunks[c][0] + len(chunks[c][1]) - 1} "
                        f"failed {attempts[c]} times: {err}"
                    ) from err
                first, xs = chunks[c]
                pending[_submit(key, portable_box, first, xs, options, fault)] = c
    out = []
    for c in range(len(chunks)):
        out.extend(results[c])
    return out


def _split(first: int, xs: list, chunk_size: int) -> list:
    return [(first + j, xs[j:j + chunk_size]) for j in range(0, len(xs), chunk_size)]


def _put_study(study: "hevco.Study"):
    portable = study.portable()
    key = hashlib.sha256(portable.encode()).hexdigest()[:24]
    # A list keeps Ray from fetching the object for every task: workers fetch it once per process.
    return key, [ray.put(portable)]


# Paths that name one of this process's file descriptors: written in place, never resolved.
_FD_PATH = re.compile(r"^/dev/(stdout|stderr|fd/\d+)$|^/proc/(self|thread-self)/fd/\d+$")


def _write_output(path: str, text: str) -> None:
    """Writes ``text`` to ``path`` by the rules of the ``hevco`` CLI, never replacing what is not a
    regular file: a regular (or new) file is written beside and renamed into place (atomic, keeping an
    existing file's permissions); a symlink is followed and its target written so; a FIFO, a
    character device or ``/dev/fd/N`` is written in place; ``-`` is standard output."""
    if path == "-":
        sys.stdout.write(text)
        sys.stdout.flush()
        return
    if _FD_PATH.match(path):
        with open(path, "a") as f:
            f.write(text)
        return
    real = os.path.realpath(path)
    try:
        mode = os.stat(real).st_mode
    except FileNotFoundError:
        mode = None
    if mode is not None and not stat.S_ISREG(mode):
        if not (stat.S_ISFIFO(mode) or stat.S_ISCHR(mode)):
            raise ValueError(
                f"checkpoint: {path} is not a file; allowed: the path of a file to write, a FIFO, "
                "a character device or -"
            )
        with open(real, "a") as f:
            f.write(text)
        return
    folder = os.path.dirname(real)
    os.makedirs(folder, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=folder, prefix=f".{os.path.basename(real)}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "w") as f:
            f.write(text)
        if mode is not None:
            os.chmod(tmp, stat.S_IMODE(mode))
        os.replace(tmp, real)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise


def optimize(
    config: hevco.ConfigLike = None,
    seed: Optional[int] = None,
    cycle: hevco.CycleLike = None,
    engine_map: Optional[hevco.PathLike] = None,
    motor_map: Optional[hevco.PathLike] = None,
    outer_evaluations: Optional[int] = None,
    inner_evaluations: Optional[int] = None,
    *,
    battery_map: Optional[hevco.PathLike] = None,
    mode: str = "sync",
    n_ants: Union[None, int, str] = None,
    chunk_size: int = 1,
    max_retries: int = 3,
    resubmits: int = 2,
    checkpoint: Optional[hevco.PathLike] = None,
    progress: Optional[Callable[[dict], Any]] = None,
    with_history: bool = False,
    cycle_name: str = "custom",
    _fault: Optional[dict] = None,
) -> dict:
    """Runs the co-design on Ray and returns ``result.json`` of ``hevco optimize`` as a dict.

    The arguments are those of :func:`hevco.optimize`, plus:

    - ``mode``: ``"sync"`` (the only mode; results equal ``hevco optimize`` with the same seed);
    - ``n_ants``: outer candidates per iteration — ``None`` keeps ``[outer] n_ants``, an int sets
      it, ``"cluster"`` sets it to the cluster's CPU count;
    - ``chunk_size``: candidates per Ray task (raise it when one inner search is very short);
    - ``max_retries``: Ray's retries per task (worker crash or Python exception);
    - ``resubmits``: further submissions by the driver of a task that still failed;
    - ``checkpoint``: a JSON file holding the study state after each iteration; an existing one of
      the same study is continued.

    Connects to Ray with ``ray.init()`` unless already connected (``RAY_ADDRESS`` or
    ``ray.init(address=...)`` choose a cluster).
    """
    if mode != "sync":
        raise ValueError(f"mode: got `{mode}`; allowed: sync (results reproducible from the seed)")
    if chunk_size < 1:
        raise ValueError(f"chunk_size: got {chunk_size}; allowed: at least 1 candidate per task")
    _ensure_ray()
    if n_ants == "cluster":
        n_ants = _cluster_cpus()
    elif n_ants is not None and not isinstance(n_ants, int):
        raise ValueError(f"n_ants: got {n_ants!r}; allowed: None, an int >= 1 or 'cluster'")
    study = hevco.Study(
        config,
        cycle=cycle,
        engine_map=engine_map,
        motor_map=motor_map,
        battery_map=battery_map,
        seed=seed,
        outer_evaluations=outer_evaluations,
        inner_evaluations=inner_evaluations,
        outer_n_ants=n_ants,
        cycle_name=cycle_name,
    )
    state = None
    # Only a regular file (or a link to one) is read back: a FIFO or `-` is write-only here.
    if checkpoint is not None and os.path.isfile(checkpoint):
        with open(checkpoint) as f:
            state = hevco.StudyState.from_json(f.read())
        study.check_state(state)
    if state is None:
        state = study.start()
    key, box = _put_study(study)
    options = {"max_retries": max_retries, "retry_exceptions": True}

    def evaluate(first: int, xs: list) -> list:
        return _run_chunks(key, box, _split(first, xs, chunk_size), options, resubmits, _fault)

    def save(text: str) -> None:
        _write_output(os.fspath(checkpoint), text)

    # The executor of `hevco optimize` runs the loop; the batches go to the cluster.
    result = study.run(
        state, progress=progress, evaluate=evaluate, checkpoint=save if checkpoint is not None else None
    )
    return result if with_history else hevco.result_without_history(result)


def sweep(
    ice_kw: hevco.RangeLike = "30:120:10",
    batt_kwh: hevco.RangeLike = "3:20:1",
    em_kw: hevco.RangeLike = "50:120:10",
    config: hevco.ConfigLike = None,
    cycle: hevco.CycleLike = None,
    engine_map: Optional[hevco.PathLike] = None,
    motor_map: Optional[hevco.PathLike] = None,
    inner_evaluations: Optional[int] = None,
    *,
    battery_map: Optional[hevco.PathLike] = None,
    chunk_size: Optional[int] = None,
    max_retries: int = 3,
    resubmits: int = 2,
    cycle_name: str = "custom",
) -> list:
    """Spreads a sweep over Ray: same arguments and result as :func:`hevco.sweep` (points in grid
    order, identical numbers). ``chunk_size`` grid points per task (default: about four tasks
    per cluster CPU)."""
    _ensure_ray()
    study = hevco.Study(
        config,
        cycle=cycle,
        engine_map=engine_map,
        motor_map=motor_map,
        battery_map=battery_map,
        inner_evaluations=inner_evaluations,
        cycle_name=cycle_name,
    )
    grid = study.grid(ice_kw, batt_kwh, em_kw)
    if chunk_size is None:
        chunk_size = max(1, math.ceil(len(grid) / (4 * _cluster_cpus())))
    if chunk_size < 1:
        raise ValueError(f"chunk_size: got {chunk_size}; allowed: at least 1 point per task")
    key, box = _put_study(study)
    options = {"max_retries": max_retries, "retry_exceptions": True}
    evaluations = _run_chunks(key, box, _split(0, grid, chunk_size), options, resubmits, None)
    # the broken constraints and margins: one more run per point, here (as hevco.sweep does)
    return [json.loads(study._core.sweep_point(list(x), e)) for x, e in zip(grid, evaluations)]
