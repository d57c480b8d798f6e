"""Where a generation's time goes: one-thread CPU seconds by part (``evbots bench``).

:func:`generation_figures` measures a generation at the dissertation's settings
(population 40, ``train7``, 220 steps, 80 games) three ways, in one process:

* ``seconds``: wall-clock seconds per generation with the current Numba thread count;
* ``cpu_seconds_1_thread``: CPU seconds (``time.process_time``) per generation with Numba
  limited to one thread. CPU time of one thread is what other processes on a shared
  machine disturb least, so it is the figure to compare between runs;
* ``breakdown``: the same one-thread generations with every part timed by the CPU clock
  of the calling thread (``time.thread_time``), in seconds per generation:

  ============== ============================================================
  part           what it covers
  ============== ============================================================
  ``sense``      the video sensing kernel (every robot, every step)
  ``network``    the compiled network update of the neural robots
  ``controllers`` named controllers (``kb``, ``random``, ...), compiled
  ``motion``     the motion, collision and win-check kernel
  ``packing``    packing the population and making the histories, per batch
  ``glue``       the rest of the games: Python between the kernels
  ``GA``         ``ask`` and ``tell``: placements, fitness, ranking, breeding
  ``mutation``   the part of ``GA`` spent in mutation (included in ``GA``)
  ``probe``      the fittest network's sensor dependence, measured every
                 generation (:mod:`evbots.evolution.diagnostics`: its games
                 replayed seeing and blind); like ``writes`` not part of the
                 breakdown's total (``cpu_seconds_1_thread`` includes it)
  ``writes``     what the run's per-generation writes (the ``run.sqlite`` rows,
                 the fsync'd checkpoint, a snapshot every 50 generations) cost
                 the run's thread: handing them to the background writer
                 (:class:`~evbots.evolution.reporters.BackgroundWriter`);
                 not part of ``cpu_seconds_1_thread``
  ============== ============================================================

  ``writes_wall`` is the wall-clock time of the writes in the run's thread;
  ``writes_all`` the CPU time of all the writes, the background thread's included
  (measured by waiting for that thread; in a run it overlaps the next generation's
  games).

* ``between_generations``: the run thread's work between two generations' games, on the
  run's critical path: ``GA + packing + writes``; ``between_generations_share`` is its
  share of ``run_thread_seconds``, the run thread's one-thread CPU per generation as
  ``evolve`` spends it (the games, ``GA``, ``probe`` and ``writes``, measured in the same
  generations). The background writes (``writes_all``) are not in it: they run beside
  the next generation's games.

The parts are timed by wrapping the module-level functions the engine calls
(:data:`PATCHES`), for the duration of the measurement only; each wrapper costs about a
microsecond, a few hundred calls per generation. Games played by the fused kernel
(:mod:`evbots.game.fused`, one compiled call for all steps) are split into ``sense``,
``network``, ``controllers`` and ``motion`` (with the per-step bookkeeping) by the
kernel's own time-stamp counters (:data:`evbots.game.fused.PROFILE`): the calling
thread's CPU time of each fused call in proportion to the cycles of each part; what is
left of ``games`` (setting the batch up, the first sensing, packing apart) is ``glue``.
"""

from __future__ import annotations

import contextlib
import importlib
import os
import tempfile
import time
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

import numba
import numpy as np

__all__ = ["PARTS", "PATCHES", "generation_figures", "instrument", "load_warning",
           "one_thread"]

#: The parts of :func:`generation_figures`'s breakdown, in report order.
PARTS = ("sense", "network", "controllers", "motion", "packing", "glue", "GA", "mutation",
         "probe", "writes")

#: (module, attribute, part): the functions timed for the breakdown. Missing ones are
#: skipped (the engine's layout may move; the part then reads 0 and its time is glue).
PATCHES: tuple[tuple[str, str, str], ...] = (
    ("evbots.game.stepper", "sense_inputs_batch", "sense"),
    ("evbots.game.stepper", "sense_inputs", "sense"),
    ("evbots.game.stepper", "move_games_kernel", "motion"),
    # the step loop's compiled step (evbots.game.step_rules): motion, bookkeeping and
    # the sensing after the move in one call, so its sensing reads as motion here
    ("evbots.game.stepper", "advance_games", "motion"),
    ("evbots.game.thinking", "step_population", "network"),
    ("evbots.game.thinking", "pack_population", "packing"),
    ("evbots.game.thinking", "new_history", "packing"),
    ("evbots.controllers.registry", "NamedController.act_batch", "controllers"),
)


def _timed(fn: Callable, acc: dict[str, float], part: str) -> Callable:
    clock = time.thread_time

    def wrapper(*args: Any, **kwargs: Any) -> Any:
        t0 = clock()
        try:
            return fn(*args, **kwargs)
        finally:
            acc[part] += clock() - t0

    # a function's own attribute (inspect.unwrap follows it), unknown to the checker
    wrapper.__wrapped__ = fn  # type: ignore[attr-defined]
    return wrapper


@contextlib.contextmanager
def instrument(acc: dict[str, float]) -> Iterator[dict[str, float]]:
    """Time the :data:`PATCHES` functions into ``acc[part]`` (thread CPU seconds) while
    the context is open; the original functions are put back on exit."""
    # local: it loads the fused engine (0.2 s), needed only here
    from evbots.game import fused

    undo: list[tuple[Any, str, Any]] = []
    fused.PROFILE = acc
    try:
        for mod_name, attr, part in PATCHES:
            acc.setdefault(part, 0.0)
            try:
                owner: Any = importlib.import_module(mod_name)
            except ImportError:
                continue
            *path, name = attr.split(".")
            for p in path:
                owner = getattr(owner, p, None)
            if owner is None or not hasattr(owner, name):
                continue
            original = owner.__dict__[name] if isinstance(owner, type) else getattr(owner, name)
            undo.append((owner, name, original))
            setattr(owner, name, _timed(getattr(owner, name), acc, part))
        yield acc
    finally:
        fused.PROFILE = None
        for owner, name, original in reversed(undo):
            setattr(owner, name, original)


def load_warning(load: tuple[float, float, float] | None = None,
                 cores: int | None = None) -> str | None:
    """A warning when the 1-minute load average is above the core count (timings then
    measure the other processes too), else None."""
    load = load if load is not None else os.getloadavg()
    cores = cores or os.cpu_count() or 1
    if load[0] > cores:
        return (f"machine loaded: load average {load[0]:.2f} on {cores} cores; wall-clock "
                "figures are unreliable, compare cpu_seconds_1_thread")
    return None


@contextlib.contextmanager
def one_thread() -> Iterator[None]:
    """Numba kernels run on one thread inside the context."""
    before = numba.get_num_threads()
    numba.set_num_threads(1)
    try:
        yield
    finally:
        numba.set_num_threads(before)


class _TimedOps:
    """Genome operations whose ``mutate`` adds its thread CPU time to ``acc["mutation"]``."""

    def __init__(self, ops: Any, acc: dict[str, float]) -> None:
        self._ops = ops
        self._acc = acc

    def __getattr__(self, name: str) -> Any:
        return getattr(self._ops, name)

    def mutate(self, *args: Any, **kwargs: Any) -> Any:
        c = time.thread_time()
        try:
            return self._ops.mutate(*args, **kwargs)
        finally:
            self._acc["mutation"] += time.thread_time() - c


def _writers(run_dir: Path, evo: Any) -> tuple[Any, Any, Any]:
    """The run's database and checkpoint reporters on their shared background writer, as
    :func:`evbots.evolution.run.evolve` installs them, started on ``run_dir``."""
    # local: it loads evolution.config's models (0.8 s), needed only here
    from evbots.evolution.reporters import ReporterSet, RunContext, run_writers
    from evbots.evolution.rundb import DB_NAME, RunDB

    db = RunDB(run_dir / DB_NAME, create=True)
    writers, writer = run_writers(db)
    rs = ReporterSet(writers)
    rs.start(RunContext(run_dir=run_dir, config=evo.config, ops=evo.ops,
                        first_generation=evo.state.generation, target=1 << 30))
    return db, rs, writer


def generation_figures(repeats: int = 5, config: Any = None) -> dict[str, Any]:
    """The ``generation`` section of ``evbots bench`` (see the module docstring), for
    ``config`` (an :class:`~evbots.evolution.config.EvolutionConfig`; default the
    ``population1-sees`` preset, the dissertation's settings)."""
    # local: it loads evolution.config's models (0.8 s), needed only here; play_games and
    # play_batches are read when called, so that a test can replace them on their module
    from evbots.evolution.config import preset
    from evbots.evolution.diagnostics import (
        fittest_sensor_dependence,
        sensor_probe_for,
        with_commands,
    )
    from evbots.evolution.generation import Evolution, genome_ops_for
    from evbots.game.engine import play_games
    from evbots.game.types import play_batches

    cfg = config if config is not None else preset("population1-sees")
    ops = genome_ops_for(cfg)
    evo = Evolution(cfg, ops, Evolution.initial_state(cfg, ops))
    load_before = os.getloadavg()
    threads = numba.get_num_threads()
    t0 = time.perf_counter()
    evo.step(play_games)
    first = time.perf_counter() - t0
    seconds = [evo.step(play_games).seconds for _ in range(repeats)]

    with one_thread():
        cpu = []
        for _ in range(repeats):
            c0 = time.process_time()
            evo.step(play_games)
            cpu.append(time.process_time() - c0)

        acc = {p: 0.0 for p in PARTS}
        acc["games"] = 0.0
        acc["writes_wall"] = 0.0
        acc["writes_all"] = 0.0
        clock = time.thread_time
        with tempfile.TemporaryDirectory(prefix="evbots-bench-") as tmp:
            db, writers, writer = _writers(Path(tmp), evo)
            try:
                evo.ops = _TimedOps(ops, acc)
                with instrument(acc):
                    for _ in range(repeats):
                        probe = sensor_probe_for(play_games)
                        c0 = clock()
                        asked = evo.ask()
                        batches = with_commands(play_games, probe, list(asked))
                        c1 = clock()
                        genomes = evo.networks()
                        results = play_batches(play_games, genomes, batches)
                        c2 = clock()
                        record = evo.tell(asked, results)
                        c3 = clock()
                        acc["GA"] += (c1 - c0) + (c3 - c2)
                        acc["games"] += c2 - c1
                        if probe is not None:  # as Evolution.step does; the parts of
                            before = dict(acc)  # its games are not the generation's
                            fittest_sensor_dependence(probe, genomes, batches,
                                                      record.best_index, results)
                            acc.update(before)
                        c4 = clock()
                        acc["probe"] += c4 - c3
                        w0 = time.perf_counter()
                        p0 = time.process_time()
                        writers.generation(record, evo.state)
                        acc["writes_wall"] += time.perf_counter() - w0
                        acc["writes"] += clock() - c4
                        writer.wait()  # the background writes, waited for
                        acc["writes_all"] += time.process_time() - p0
            finally:
                evo.ops = ops
                writers.end(evo.state)
                db.close()
    timed = ("sense", "network", "controllers", "motion", "packing")
    per_gen = {p: acc[p] / repeats for p in (*PARTS, "writes_wall", "writes_all")}
    per_gen["glue"] = (acc["games"] - sum(acc[p] for p in timed)) / repeats
    total = sum(per_gen[p] for p in (*timed, "glue", "GA"))
    between = per_gen["GA"] + per_gen["packing"] + per_gen["writes"]
    run_thread = total + per_gen["probe"] + per_gen["writes"]
    load_after = os.getloadavg()
    median = float(np.median(seconds))
    out = {
        "seconds": median, "seconds_each": seconds, "first_generation_s": first,
        "threads": threads,
        "cpu_seconds_1_thread": float(np.median(cpu)), "cpu_seconds_1_thread_each": cpu,
        "load_average": [float(x) for x in load_before],
        "load_average_after": [float(x) for x in load_after],
        "cores": os.cpu_count(),
        "breakdown": per_gen,
        "breakdown_share": {p: per_gen[p] / total for p in (*timed, "glue", "GA", "mutation")},
        "breakdown_total": total,
        "between_generations": between,
        "between_generations_share": between / run_thread,
        "run_thread_seconds": run_thread,
        "population": cfg.population_size, "world": cfg.worlds[0],
        "max_steps": cfg.max_steps,
    }
    warning = load_warning(load_before) or load_warning(load_after)
    if warning:
        out["warning"] = warning
    return out
