"""The units of work of a study: pure functions from data to data.

A unit never touches the study directory: it gets what it needs as bytes, works in a
private temporary directory and returns bytes and numbers, which the driver
(:mod:`evbots.studies.run`) writes. So a unit gives the same result in any process on
any machine (no shared file system), and a study killed at any moment loses only the
units in flight.

* :func:`run_chunk`: advance one run (an ordinary run directory) to a target generation
  with :func:`evbots.evolution.run.evolve` / :func:`~evbots.evolution.run.resume`; gets
  the run's ``config.json``, ``run.sqlite`` and ``checkpoint.bin``, returns them and the
  new population snapshots the study keeps.
* :func:`evaluate_generation`: the best individual of one generation's population by
  intra-population tournaments (6.1, :func:`evbots.evaluation.best.select_best`) and its
  evaluation tournaments against every opponent in every world
  (:func:`evbots.evaluation.tournament.evaluate`); with the design's ``diagnostics``
  also :func:`evbots.evaluation.diagnose.diagnose` of the same best in the same games
  (7.3.1).
* :func:`final_against_earlier`: Fig 6.4 (6.3): the best of the final generation against
  the best of one earlier generation, ``pairs`` positions in one world, through the same
  :func:`~evbots.evaluation.tournament.evaluate` as the games against ``kb``.
"""

from __future__ import annotations

import contextlib
import os
import shutil
import tempfile
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

from evbots.evaluation.diagnose import diagnose
from evbots.evaluation.tournament import evaluate
from evbots.evolution.config import config_from_dict
from evbots.evolution.run import RunTarget, advance_runs
from evbots.fileio import atomic_write
from evbots.game.types import GameOptions
from evbots.networks.files import load_networks, save_networks
from evbots.tasks import DEFAULT_TASK

__all__ = ["run_chunk", "run_chunks", "evaluate_generation", "final_against_earlier", "RUN_FILES",
           "read_files", "write_files", "chunk_folder", "remove_killed_units"]

#: The kinds of unit folder in the temporary directory: ``evbots-KIND-PID-XXXX``.
UNIT_KINDS = ("chunk", "eval", "fig64")

#: The files of a run directory a chunk needs to continue it.
RUN_FILES = ("config.json", "run.sqlite", "checkpoint.bin")


def read_files(directory: Path, names: list[str] | tuple[str, ...]) -> dict[str, bytes]:
    """``{name: bytes}`` of those of ``names`` that exist under ``directory``."""
    return {n: (directory / n).read_bytes() for n in names if (directory / n).is_file()}


def _process_alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # another user's process
        return True
    except OverflowError:  # no process id: not judged, so kept
        return True
    return True


def _owner_pid(path: Path) -> int | None:
    """The process id in a unit folder's name ``evbots-KIND-PID-XXXX``, or None."""
    for kind in UNIT_KINDS:
        prefix = f"evbots-{kind}-"
        if path.name.startswith(prefix):
            pid = path.name[len(prefix):].split("-", 1)[0]
            return int(pid) if pid.isdigit() and len(pid) <= 10 else None
    return None


def remove_killed_units(folder: Path | None = None) -> list[Path]:
    """Remove the unit folders under ``folder`` (default: the temporary directory,
    ``TMPDIR``) whose process is gone: a worker killed (``kill -9``, by Ray, or with a
    killed driver) before its ``TemporaryDirectory`` could clean up. A folder is kept if
    its process is alive (``os.kill(pid, 0)``), is this process, or the folder is another
    user's; the removed folders are returned.

    A process id reused by a new process keeps its folder until that process ends too
    (never a live unit's folder removed); a unit folder of another machine sharing the
    folder (a network ``TMPDIR``) is seen as dead: give each machine its own ``TMPDIR``."""
    folder = Path(tempfile.gettempdir()) if folder is None else Path(folder)
    removed = []
    for path in sorted(folder.glob("evbots-*-*-*")):
        pid = _owner_pid(path)
        if pid is None or pid == os.getpid() or _process_alive(pid):
            continue
        try:
            if not path.is_dir() or path.is_symlink() or path.stat().st_uid != os.getuid():
                continue
        except OSError:
            continue
        shutil.rmtree(path, ignore_errors=True)
        removed.append(path)
    return removed


@contextlib.contextmanager
def chunk_folder(kind: str = "chunk") -> Iterator[Path]:
    """A private temporary folder ``evbots-KIND-PID-XXXX`` for one unit, removed after.
    First the unit folders of this machine's killed workers are removed
    (:func:`remove_killed_units`), so a killed worker leaves its folder only until the next
    unit starts, or the study driver starts or ends."""
    parent = Path(tempfile.gettempdir())
    remove_killed_units(parent)
    with tempfile.TemporaryDirectory(prefix=f"evbots-{kind}-{os.getpid()}-",
                                     dir=parent) as tmp:
        yield Path(tmp)


def write_files(directory: Path, files: dict[str, bytes]) -> None:
    """Write ``files`` under ``directory`` (creating folders), atomically each."""
    for name, data in files.items():
        path = directory / name
        path.parent.mkdir(parents=True, exist_ok=True)
        atomic_write(path, data)


def run_chunk(config: dict[str, Any], target: int, files: dict[str, bytes],
              keep_snapshots: list[int]) -> dict[str, Any]:
    """Advance a run to ``target`` generations.

    Args:
        config: the run's configuration (JSON form); used when ``files`` is empty.
        target: generations played in total at the end of the chunk.
        files: the run's :data:`RUN_FILES` (empty for a new run).
        keep_snapshots: generations whose population snapshot is returned (the others
            written by the run are dropped: the study needs only these).

    Returns:
        ``{"files": {relative path: bytes}, "generation": target, "seconds": wall}``;
        ``run.sqlite`` and ``checkpoint.bin`` are written last by the driver, in that order.
    """
    chunk = {"config": config, "target": target, "files": files}
    return run_chunks([chunk], keep_snapshots)["runs"][0]


def run_chunks(chunks: list[dict[str, Any]], keep_snapshots: list[int]) -> dict[str, Any]:
    """Advance several runs together, each generation of all of them in one engine call
    where their games are compatible (:func:`evbots.evolution.run.advance_runs`; the
    study's ``--runs-per-call``, docs/studies.md); every run's files are the bytes
    :func:`run_chunk` of it alone returns.

    Args:
        chunks: per run ``{"config", "target", "files"}``, :func:`run_chunk`'s arguments.
        keep_snapshots: as :func:`run_chunk`'s, for every run.

    Returns:
        ``{"runs": [per run, what run_chunk returns], "seconds": wall}`` (each run's
        ``seconds``: the unit's wall clock).
    """
    # local: it loads Numba (1 s), needed only here
    from evbots.game.engine import play_games

    t0 = time.perf_counter()
    with chunk_folder() as tmp:
        targets = []
        for k, chunk in enumerate(chunks):
            run_dir = tmp / str(k) / "run"
            if chunk["files"]:
                write_files(run_dir, chunk["files"])
                targets.append(RunTarget(run_dir, chunk["target"]))
            else:
                targets.append(RunTarget(run_dir, chunk["target"],
                                         config_from_dict(chunk["config"])))
        advance_runs(targets, play_games)
        outs = [_chunk_files(t.run_dir, set(keep_snapshots)) for t in targets]
    seconds = time.perf_counter() - t0
    return {"runs": [{"files": out, "generation": chunk["target"], "seconds": seconds}
                     for out, chunk in zip(outs, chunks, strict=True)],
            "seconds": seconds}


def _chunk_files(run_dir: Path, keep: set[int]) -> dict[str, bytes]:
    """A run's :data:`RUN_FILES` and those of its snapshots whose generation is kept."""
    out = read_files(run_dir, RUN_FILES)
    for snap in sorted((run_dir / "populations").glob("gen_*.bin")):
        if int(snap.stem.split("_")[1]) in keep:
            out[f"populations/{snap.name}"] = snap.read_bytes()
    return out


def evaluate_generation(files: dict[str, bytes], generation: int,
                        evaluation: dict[str, Any]) -> dict[str, Any]:
    """Select the best of ``generation`` and evaluate it.

    Args:
        files: ``config.json`` and the population of ``generation``: its snapshot
            ``populations/gen_GGGG.bin`` or a ``checkpoint.bin`` at that generation.
        evaluation: ``opponents``, ``worlds``, ``pairs``, ``max_steps``,
            ``best_tournaments``, ``seed`` (the design's evaluation fields) and
            ``diagnostics`` (bool, default false).

    Returns:
        ``{"generation", "best_index", "best_wins", "best_games", "genome"`` (the bytes of
        the best's population file, as ``evbots best`` writes it), ``"records":
        {world: {opponent: outcome record}}, "diagnostics", "seconds"}``. ``diagnostics``
        is None unless asked for, else ``{world: {opponent: {"games",
        "out_of_range_share", "max_abs_command", "blocked_share", "sensor_dependence",
        "homing_steps", "coverage_100", "opponent", "sighted", "blind"}}}``
        (``opponent``: the opponent's search measures in the same games):
        :func:`~evbots.evaluation.diagnose.diagnose` of the best with ``games = 2 * pairs``
        and the evaluation's seed and time limit, whose
        sighted games are the evaluation's games (same positions, game seeds and
        colours; its sighted record is checked to equal the evaluation's).

    Raises:
        RuntimeError: diagnose's sighted record differs from the evaluation's (the two
            would not be the same games: a bug, never a result to store).
    """
    # local: it loads Numba (1 s), needed only here
    from evbots.evaluation.best import best_of_run

    t0 = time.perf_counter()
    with chunk_folder("eval") as tmp:
        run_dir = tmp / "run"
        write_files(run_dir, files)
        gen, genome, sel = best_of_run(run_dir, generation,
                                       tournaments=evaluation["best_tournaments"],
                                       max_steps=evaluation["max_steps"],
                                       options=_options(evaluation))
        path = Path(tmp) / "best.evb"
        save_networks(path, [genome])
        genome_bytes = path.read_bytes()
    records: dict[str, dict[str, Any]] = {w: {} for w in evaluation["worlds"]}
    for opponent in evaluation["opponents"]:
        rep = evaluate(genome, against=opponent, worlds=evaluation["worlds"],
                       pairs=evaluation["pairs"], seed=evaluation["seed"],
                       max_steps=evaluation["max_steps"], options=_options(evaluation))
        for w in evaluation["worlds"]:
            records[w][opponent] = rep["worlds"][w]
    diagnostics = _diagnostics(genome, records, evaluation) \
        if evaluation.get("diagnostics") else None
    return {"generation": gen, "best_index": sel.index,
            "best_wins": int(sel.wins[sel.index]), "best_games": sel.games_per_individual,
            "genome": genome_bytes, "records": records, "diagnostics": diagnostics,
            "seconds": time.perf_counter() - t0}


#: What a study keeps of :func:`evbots.evaluation.diagnose.diagnose`'s result.
DIAGNOSE_KEYS = ("games", "out_of_range_share", "max_abs_command", "blocked_share",
                 "sensor_dependence", "homing_steps", "coverage_100", "opponent", "sighted",
                 "blind")


def _options(args: dict[str, Any]) -> Any:
    """The games' options of a unit's arguments: the study's precision (exact when the
    arguments name none, as every exact study's do) and task (``ctf`` when they name
    none, as every Capture the Flag study's do; docs/tasks.md)."""
    return GameOptions(precision=args.get("precision", "exact"),
                       task=args.get("task", DEFAULT_TASK))


def _diagnostics(genome: Any, records: dict[str, dict[str, Any]],
                 evaluation: dict[str, Any]) -> dict[str, dict[str, Any]]:
    """:func:`~evbots.evaluation.diagnose.diagnose` of ``genome`` in every world against
    every opponent: the evaluation's ``2 * pairs`` games (:func:`evaluate_generation`)."""
    out: dict[str, dict[str, Any]] = {w: {} for w in evaluation["worlds"]}
    for opponent in evaluation["opponents"]:
        for w in evaluation["worlds"]:
            d = diagnose(genome, against=opponent, world=w, games=2 * evaluation["pairs"],
                         seed=evaluation["seed"], max_steps=evaluation["max_steps"],
                         options=_options(evaluation))
            rec = records[w][opponent]
            if any(d["sighted"][k] != rec[k] for k in ("wins", "losses", "draws", "games")):
                raise RuntimeError(f"diagnose's sighted games in {w} against {opponent} are "
                                   "not the evaluation's games")
            out[w][opponent] = {k: d[k] for k in DIAGNOSE_KEYS}
    return out


def final_against_earlier(final_genome: bytes, earlier_genome: bytes, final_generation: int,
                          generation: int, fig64: dict[str, Any]) -> dict[str, Any]:
    """One tournament of Fig 6.4 (6.3): the final generation's best against an earlier best.

    The final best is the evaluated side of
    :func:`evbots.evaluation.tournament.evaluate` (red in game ``2i``, green in game
    ``2i + 1``, from position ``i``), the earlier best its opponent: the tournament of
    docs/evaluation.md, with the kb games' positions and game seeds.

    Args:
        final_genome, earlier_genome: the two bests' network files (``best_GGGG.evb``).
        final_generation, generation: their generations (returned, not used in the games).
        fig64: ``world``, ``pairs``, ``max_steps``, ``seed`` (the design's hardest world
            and evaluation fields).

    Returns:
        ``{"final_generation", "generation", "world", "record"`` (from the final best's
        side: ``wins`` are its wins, ``losses`` the earlier best's wins), ``"seconds"}``.
    """
    t0 = time.perf_counter()
    with chunk_folder("fig64") as tmp:
        nets = []
        for label, data in (("final", final_genome), ("earlier", earlier_genome)):
            path = tmp / f"{label}.evb"
            path.write_bytes(data)
            (net,) = load_networks(path)
            nets.append(net)
    rep = evaluate(nets[0], against=nets[1], worlds=[fig64["world"]], pairs=fig64["pairs"],
                   seed=fig64["seed"], max_steps=fig64["max_steps"], options=_options(fig64))
    rec = rep["worlds"][fig64["world"]]
    return {"final_generation": final_generation, "generation": generation,
            "world": fig64["world"],
            "record": {k: rec[k] for k in ("wins", "losses", "draws", "games")},
            "seconds": time.perf_counter() - t0}
