"""The study driver: plan the units, hand them to an executor, write the study directory.

Layout of a study directory (the driver alone writes it)::

    DIR/design.toml                         the resolved design (written once)
    DIR/runs/<condition>/seed_<k>/          an ordinary run directory (evbots runs show,
                                            play, plot, best, resume work on it)
    DIR/runs/<condition>/seed_<k>/best/best_<GGGG>.evb
                                            the best of each evaluated generation (6.1),
                                            where ``evbots best`` writes it
    DIR/study.sqlite                        evaluation, diagnostics and Fig 6.4
                                            results (:mod:`.studydb`)
    DIR/STUDY.md, DIR/figures/              the report (:mod:`.report`)

What is done is read from the directory itself: a run's progress is its checkpoint's
generation, an evaluation is done when its rows are in ``study.sqlite``. A run chunk's
files are written config first, snapshots next, ``run.sqlite`` and then ``checkpoint.bin``
(the run's own order: rows beyond the checkpoint are recomputed on resume); a best's
genome file is written before its rows (and, with the design's ``diagnostics``, its
diagnostics rows in the same transaction: an evaluation is done only when they exist
too). A Fig 6.4 unit (the final best against an
earlier best, :func:`~evbots.studies.units.final_against_earlier`) becomes ready when
both bests are evaluated and is done when its row is in ``study.sqlite``; so a study
written before Fig 6.4 was part of a study is continued by doing those units alone. A
study killed at any moment and started again redoes only the units in flight and ends
with the same files as an uninterrupted one.
"""

from __future__ import annotations

import contextlib
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from evbots.evolution.checkpoint import checkpoint_bytes
from evbots.evolution.config import load_config
from evbots.evolution.generation import genome_ops_for
from evbots.evolution.lock import write_lock
from evbots.evolution.seeds import Purpose, generator
from evbots.fileio import atomic_write, check_free_space, remove_temporaries
from evbots.limits import MAX_RUNS_PER_CALL
from evbots.progress import rich_progress
from evbots.studies.design import StudyDesign
from evbots.studies.executors import Executor, LocalExecutor
from evbots.studies.layout import (
    DESIGN_NAME,
    StudyError,
    check_study_dir,
    checkpoint_generation,
    prepare_study_dir,
    run_dir_of,
)
from evbots.studies.studydb import STUDY_DB, StudyDB
from evbots.studies.units import (
    RUN_FILES,
    evaluate_generation,
    final_against_earlier,
    read_files,
    remove_killed_units,
    run_chunks,
    write_files,
)
from evbots.tasks import DEFAULT_TASK, get_task

__all__ = ["StudyStatus", "run_study", "prepare_study_dir", "DESIGN_NAME", "run_groups"]


def _check_inputs(design: StudyDesign) -> None:
    """Opponents and worlds resolve (at run start, not at design parse time), and every
    opponent can play the study's task (its networks have the task's inputs, a named
    controller reads no more than the robots have: ``sound-homer`` plays only ``sound``)."""
    # local: it loads Numba (1 s), needed only here
    from evbots.evaluation.controller_spec import parse_controller
    from evbots.worlds import load_world

    n_inputs = get_task(design.task).n_inputs()
    for opp in design.opponents:
        parse_controller(opp).resolve(n_inputs=n_inputs)
    for w in design.worlds:
        load_world(w)


@dataclass
class _Run:
    condition: str
    seed: int
    dir: Path
    config: dict[str, Any]
    generation: int = 0
    busy: bool = False


@dataclass
class StudyStatus:
    """What a call of :func:`run_study` did and where the study stands."""

    out: Path
    runs: int
    runs_done: int
    evaluations: int
    evaluations_done: int
    units: int = 0
    generations_played: int = 0
    seconds: float = 0.0
    stopped: bool = False
    unit_seconds: list[float] = field(default_factory=list)
    fig64: int = 0
    """Fig 6.4 tournaments of the study (one per run and earlier evaluated generation)."""
    fig64_done: int = 0

    @property
    def complete(self) -> bool:
        return (self.runs_done == self.runs and self.evaluations_done == self.evaluations
                and self.fig64_done == self.fig64)


def _load_runs(design: StudyDesign, out: Path) -> list[_Run]:
    remove_temporaries(out)  # left by a study killed in the middle of a write
    runs = []
    for c, s in design.runs():
        cfg = design.run_config(c, s)
        d = run_dir_of(out, c, s)
        for sub in (d, d / "populations", d / "best"):
            if sub.is_dir():
                remove_temporaries(sub)
        if (d / "config.json").is_file():
            # a chunk's resume writes its own target as ``generations`` (so a plain
            # ``evbots resume`` continues to it); the rest must be the design's
            saved = load_config(d / "config.json")
            if saved.model_copy(update={"generations": cfg.generations}) != cfg:
                raise StudyError(_config_differs(d, c, s, saved.to_json(), cfg.to_json()))
        runs.append(_Run(c, s, d, cfg.to_json(), checkpoint_generation(d)))
    return runs


def _config_differs(d: Path, condition: str, seed: int, saved: dict[str, Any],
                    wanted: dict[str, Any]) -> str:
    """The one line refusing a run made with another configuration: the fields that
    differ, and when they are the two that the default design added (docs/evolution.md,
    "The readings chosen by experiment"), the preset that names the design before."""
    keys = [k for k in dict.fromkeys([*saved, *wanted])
            if k != "generations" and saved.get(k) != wanted.get(k)]
    hint = ""
    if {"task", "tournaments_per_generation"} & set(keys):
        hint = ("; the populationK presets play ctf-stall with three tournaments a "
                "generation since the default design changed, populationK-sees is the "
                "design before (docs/evolution.md)")
    return (f"{d}: its config.json is not the design's configuration of condition "
            f"{condition} seed {seed} (it differs in {', '.join(keys) or 'its values'}){hint}")


def _evaluation_args(design: StudyDesign) -> dict[str, Any]:
    return {"opponents": list(design.opponents), "worlds": list(design.worlds),
            "pairs": design.pairs, "max_steps": design.evaluation_max_steps,
            "best_tournaments": design.best_tournaments, "seed": design.evaluation_seed,
            "diagnostics": design.diagnostics, **_options_args(design)}


def _options_args(design: StudyDesign) -> dict[str, Any]:
    """``{"precision": ...}`` for a fast study, ``{"task": ...}`` for a task other than
    ``ctf`` (the units' game options); nothing for an exact ctf one."""
    out: dict[str, Any] = {} if design.precision == "exact" else \
        {"precision": design.precision}
    if design.task != DEFAULT_TASK:
        out["task"] = design.task
    return out


def _fig64_args(design: StudyDesign) -> dict[str, Any]:
    return {"world": design.fig64_world, "pairs": design.pairs,
            "max_steps": design.evaluation_max_steps, "seed": design.evaluation_seed,
            **_options_args(design)}


def _best_path(run: _Run, generation: int) -> Path:
    return run.dir / "best" / f"best_{generation:04d}.evb"


def _population_files(run: _Run, generation: int) -> dict[str, bytes] | None:
    """config.json and the population of ``generation`` (snapshot or checkpoint)."""
    snap = f"populations/gen_{generation:04d}.bin"
    if (run.dir / snap).is_file():
        return read_files(run.dir, ["config.json", snap])
    if run.generation == generation:
        return read_files(run.dir, ["config.json", "checkpoint.bin"])
    return None


def run_groups(idle: list[tuple[Any, int]], size: int) -> list[tuple[list[Any], int]]:
    """The run units of the runs ``idle`` (``(run, chunk end)`` pairs, in the study's
    order): runs whose chunk ends at the same generation, ``size`` at most to a unit, in
    the order of their first run."""
    by_end: dict[int, list[Any]] = {}
    for run, end in idle:
        by_end.setdefault(end, []).append(run)
    groups = [(rs[i:i + size], end) for end, rs in by_end.items()
              for i in range(0, len(rs), size)]
    first = {id(run): k for k, (run, _) in enumerate(idle)}
    return sorted(groups, key=lambda group: first[id(group[0][0])])


def _chunk(run: _Run, target: int) -> dict[str, Any]:
    """A run's part of a run unit (:func:`~evbots.studies.units.run_chunks`)."""
    files = read_files(run.dir, RUN_FILES)
    if "config.json" not in files:  # a new run
        files = {}
    return {"config": run.config, "target": target, "files": files}


class _RunLocks:
    """The write locks of a study's run directories, held by the driver from the first
    time it sees each one until it ends: ``evbots resume`` of a run of a study being
    written is refused, and so is a study whose run another process is writing."""

    def __init__(self, stack: contextlib.ExitStack) -> None:
        self.stack = stack
        self.held: set[Path] = set()

    def hold(self, run_dir: Path) -> None:
        if run_dir not in self.held and run_dir.is_dir():
            self.stack.enter_context(write_lock(run_dir, "run"))
            self.held.add(run_dir)


def _first_checkpoint_bytes(design: StudyDesign, condition: str, seed: int) -> int:
    """About how many bytes a run of ``condition`` needs for its first checkpoint and
    generation 0's snapshot (population size x genome bytes, twice)."""
    config = design.run_config(condition, seed)
    ops = genome_ops_for(config)
    genome = ops.initial(generator(config.initial_population_seed, Purpose.INITIAL, 0))
    return 2 * checkpoint_bytes(ops, genome,
                                config.population_size + config.hall_of_fame.size)


def _check_space(design: StudyDesign, out: Path) -> None:
    """Room in the study folder for the largest run's next files before anything is
    written: a run's ``run.sqlite`` and ``checkpoint.bin`` (the driver writes both anew
    after each chunk), or the first checkpoint of a run not yet started
    (:class:`evbots.fileio.NotEnoughSpace`; docs/limits.md)."""
    needed, first = 0, {}
    for c, s in design.runs():
        d = run_dir_of(out, c, s)
        if (d / "checkpoint.bin").is_file():
            needed = max(needed, sum(p.stat().st_size for p in (d / "checkpoint.bin",
                                                                 d / "run.sqlite")
                                     if p.is_file()))
        else:
            if c not in first:
                first[c] = _first_checkpoint_bytes(design, c, s)
            needed = max(needed, first[c])
    check_free_space(out / DESIGN_NAME, needed, "a run's run.sqlite and checkpoint.bin")


def _write_run_files(run_dir: Path, files: dict[str, bytes],
                     locks: _RunLocks | None = None) -> None:
    # room for every file of the chunk first: none is written, or all can be
    check_free_space(run_dir / "checkpoint.bin", sum(len(d) for d in files.values()),
                     "a chunk's run.sqlite, checkpoint.bin and snapshots")
    run_dir.mkdir(parents=True, exist_ok=True)
    if locks is not None:
        locks.hold(run_dir)
    (run_dir / "populations").mkdir(exist_ok=True)
    order = (["config.json"] + sorted(n for n in files if n.startswith("populations/"))
             + ["run.sqlite", "checkpoint.bin"])
    for name in order:
        if name not in files:
            continue
        if name == "run.sqlite":  # a stale WAL beside a replaced database would corrupt it
            for extra in ("run.sqlite-wal", "run.sqlite-shm"):
                (run_dir / extra).unlink(missing_ok=True)
        atomic_write(run_dir / name, files[name])


def run_study(design: StudyDesign, out: str | Path, executor: Executor | None = None, *,
              workers: int | None = None, progress: bool = True,
              max_units: int | None = None, report: bool = True,
              log: Callable[[str], None] | None = None,
              runs_per_call: int = 1) -> StudyStatus:
    """Run (or continue) a study into ``out``.

    Args:
        design: the study design.
        out: the study directory (new, or one holding this design).
        executor: where units run (default: a :class:`LocalExecutor` of ``workers``).
        progress: show the rich progress display.
        max_units: stop after this many units have been written (the rest is done by a
            later call; units in flight are dropped).
        report: write ``STUDY.md`` and the figures when the study is complete.
        runs_per_call: a run unit advances up to this many runs whose chunk ends at the
            same generation together, each generation of all of them in one engine call
            where their games are compatible (:func:`~evbots.studies.units.run_chunks`);
            the files are the same bytes whatever it is (docs/studies.md, "Several runs
            per call").

    The driver holds ``out``'s write lock (:mod:`evbots.evolution.lock`) for its whole
    life, and the lock of each of the study's run directories from the moment it exists.
    When it starts and when it ends it removes the temporary unit folders of this
    machine's killed workers (:func:`~evbots.studies.units.remove_killed_units`).

    Raises:
        StudyError: ``out`` holds another design or foreign files.
        evbots.evolution.lock.LockError: another process is writing the study, or one of
            its runs.
        evbots.fileio.NotEnoughSpace: the folder has no room for a run's next files
            (checked before anything is written, and before each chunk's files).
        evbots.controllers.ControllerError, evbots.worlds.WorldError: an opponent or a
            world does not resolve.
    """
    out = Path(out)
    t0 = time.perf_counter()
    if not 1 <= runs_per_call <= MAX_RUNS_PER_CALL:
        raise StudyError(f"runs_per_call must be between 1 and {MAX_RUNS_PER_CALL}, got "
                         f"{runs_per_call}")
    _check_inputs(design)
    check_study_dir(design, out)  # before the lock file is written into the folder
    _check_space(design, out)
    out.mkdir(parents=True, exist_ok=True)
    with write_lock(out, "study"), contextlib.ExitStack() as stack:
        # the unit folders of workers killed earlier (with a killed driver, say), now and
        # once this driver's own workers have stopped, however it ends
        remove_killed_units()
        stack.callback(remove_killed_units)
        # checked again under the lock: two drivers into one new folder both passed it
        prepare_study_dir(design, out)
        locks = _RunLocks(stack)
        runs = _load_runs(design, out)
        for run in runs:
            locks.hold(run.dir)
        status = _drive(design, out, runs, locks, executor, workers, progress, max_units,
                        runs_per_call)
        status.seconds = time.perf_counter() - t0
        if status.complete and report:
            # local: it loads SciPy (1.5 s), needed only here
            from evbots.studies.report import write_report

            write_report(out, log=log)
    return status


def _drive(design: StudyDesign, out: Path, runs: list[_Run], locks: _RunLocks,
           executor: Executor | None, workers: int | None, progress: bool,
           max_units: int | None, runs_per_call: int = 1) -> StudyStatus:
    """The driver's loop (:func:`run_study`, under the locks)."""
    gens = design.eval_generations
    keep = sorted(set(gens) | {0})
    ends = design.chunk_ends()
    evaluation = _evaluation_args(design)
    n_rows = len(design.worlds) * len(design.opponents)
    with StudyDB(out / STUDY_DB, create=True, diagnostics=design.diagnostics) as db:
        if design.precision != "exact":
            db.record_precision(design.precision)
        if design.task != DEFAULT_TASK:
            db.record_task(design.task)
        done_rows = db.done()
        if design.diagnostics:  # an evaluation is done with its diagnostics rows only
            done_rows &= db.diagnostics_done()
        fig64_rows = db.fig64_done()
    evals_done: set[tuple[str, int, int]] = set()
    for run in runs:
        for g in gens:
            have = sum((run.condition, run.seed, g, w, o) in done_rows
                       for w in design.worlds for o in design.opponents)
            if have == n_rows and _best_path(run, g).is_file():
                evals_done.add((run.condition, run.seed, g))
    final, fig64 = design.generations, _fig64_args(design)
    fig64_done = {(c, s, g) for c, s, f, g, w in fig64_rows
                  if f == final and w == fig64["world"] and g in design.fig64_generations}
    status = StudyStatus(out=out, runs=len(runs),
                         runs_done=sum(r.generation >= design.generations for r in runs),
                         evaluations=len(runs) * len(gens), evaluations_done=len(evals_done),
                         fig64=len(runs) * len(design.fig64_generations),
                         fig64_done=len(fig64_done))
    display = _Progress(design, status, runs, enabled=progress)
    own = executor is None
    executor = executor or LocalExecutor(workers)
    in_flight: dict[Any, tuple[str, Any, int]] = {}
    evals_busy: set[tuple[str, int, int]] = set()
    fig64_busy: set[tuple[str, int, int]] = set()
    try:
        display.start()
        while True:
            # eval units first (their populations are ready), then run chunks in order
            ready: list[tuple[str, Any, int]] = []
            for run in runs:
                for g in gens:
                    key = (run.condition, run.seed, g)
                    if key in evals_done or key in evals_busy:
                        continue
                    if run.generation > g or (run.generation == g and g > 0):
                        ready.append(("eval", run, g))
            # Fig 6.4 once the final best and the earlier one are evaluated
            for run in runs:
                if (run.condition, run.seed, final) not in evals_done:
                    continue
                for g in design.fig64_generations:
                    key = (run.condition, run.seed, g)
                    if (key not in fig64_done and key not in fig64_busy
                            and key in evals_done):
                        ready.append(("fig64", run, g))
            idle = [(run, next(e for e in ends if e > run.generation)) for run in runs
                    if not run.busy and run.generation < design.generations]
            ready += [("run", group, g) for group, g in run_groups(idle, runs_per_call)]
            while ready and len(in_flight) < executor.capacity():
                kind, run, g = ready.pop(0)
                if kind == "eval":
                    files = _population_files(run, g)
                    if files is None:
                        raise StudyError(f"{run.dir}: no population of generation {g} "
                                         "(its snapshot is missing)")
                    h = executor.submit(evaluate_generation, files, g, evaluation)
                    evals_busy.add((run.condition, run.seed, g))
                elif kind == "fig64":
                    h = executor.submit(final_against_earlier,
                                        _best_path(run, final).read_bytes(),
                                        _best_path(run, g).read_bytes(), final, g, fig64)
                    fig64_busy.add((run.condition, run.seed, g))
                else:
                    h = executor.submit(run_chunks, [_chunk(r, g) for r in run], keep)
                    for r in run:
                        r.busy = True
                in_flight[h] = (kind, run, g)
            if not in_flight:
                break
            for h in executor.wait(list(in_flight)):
                kind, run, g = in_flight.pop(h)
                result = executor.result(h)
                if kind == "eval":
                    best = _best_path(run, g)
                    write_files(run.dir, {f"best/{best.name}": result["genome"]})
                    with StudyDB(out / STUDY_DB) as db:
                        db.write_unit(run.condition, run.seed, result)
                    key = (run.condition, run.seed, g)
                    evals_busy.discard(key)
                    evals_done.add(key)
                    status.evaluations_done += 1
                elif kind == "fig64":
                    with StudyDB(out / STUDY_DB) as db:
                        db.write_fig64(run.condition, run.seed, result)
                    key = (run.condition, run.seed, g)
                    fig64_busy.discard(key)
                    fig64_done.add(key)
                    status.fig64_done += 1
                else:
                    for r, res in zip(run, result["runs"], strict=True):
                        _write_run_files(r.dir, res["files"], locks)
                        status.generations_played += g - r.generation
                        display.generations(g - r.generation)
                        r.generation, r.busy = g, False
                        if g >= design.generations:
                            status.runs_done += 1
                status.units += 1
                status.unit_seconds.append(result["seconds"])
                display.update()
                if max_units is not None and status.units >= max_units:
                    status.stopped = True
                    break
            if status.stopped:
                break
    except BaseException:
        display.stop()
        if own:
            executor.abort()  # an interrupted driver stops its workers at once
        raise
    display.stop()
    if own:
        executor.close()
    return status


class _Progress:
    """The live display over the whole study: runs and evaluations done, generations per
    second, time remaining."""

    def __init__(self, design: StudyDesign, status: StudyStatus, runs: list[_Run],
                 enabled: bool) -> None:
        self.enabled = enabled
        self.status = status
        self.total_gens = len(runs) * design.generations
        self.done_gens = sum(min(r.generation, design.generations) for r in runs)
        self.t0 = time.perf_counter()
        self.played = 0

    def start(self) -> None:
        if not self.enabled:
            return
        self.progress = rich_progress(["{task.fields[info]}"], bold=True,
                                      elapsed_label=False)
        self.progress.start()
        s = self.status
        self.gen_task = self.progress.add_task("generations", total=self.total_gens,
                                               completed=self.done_gens, info="")
        self.eval_task = self.progress.add_task("evaluations", total=s.evaluations,
                                                completed=s.evaluations_done, info="")
        self.fig64_task = self.progress.add_task("Fig 6.4", total=s.fig64,
                                                 completed=s.fig64_done, info="")
        self.update()

    def generations(self, n: int) -> None:
        self.played += n
        self.done_gens += n

    def update(self) -> None:
        if not self.enabled:
            return
        s = self.status
        rate = self.played / max(time.perf_counter() - self.t0, 1e-9)
        self.progress.update(self.gen_task, completed=self.done_gens,
                             info=f"runs {s.runs_done}/{s.runs}, {rate:.2f} gen/s")
        self.progress.update(self.eval_task, completed=s.evaluations_done, info="")
        self.progress.update(self.fig64_task, completed=s.fig64_done, info="")

    def stop(self) -> None:
        if self.enabled and hasattr(self, "progress"):
            self.progress.stop()
