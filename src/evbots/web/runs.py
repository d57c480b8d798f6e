"""The runs and studies a server shows, and their training curves (Fig 5.2-5.5).

A :class:`Catalogue` holds the folders named on the ``evbots serve`` command line. Each is
either a **run** (a folder with ``config.json`` and ``run.sqlite``) or a **study** (a folder
with ``design.toml`` whose runs are ``runs/<condition>/seed_<k>/``). Every run gets an id:

===================  ======================================================
id                   run
===================  ======================================================
``0``                the first folder named, a run
``1/c/seed_3``       run ``runs/c/seed_3`` of the second folder, a study
===================  ======================================================

The server only ever finds a run by its id, never by a path taken from a request, so a
request cannot name a file outside the folders given. A run whose real path (symbolic
links followed) leaves its named folder is not listed. Studies are rescanned on every
listing, so runs a live study adds appear.

Databases are opened with :meth:`~evbots.evolution.rundb.RunDB.open_read_only`: nothing
is written into a run folder. A run that cannot be read (a 0-byte or corrupt
``run.sqlite``, a broken ``config.json``) is :class:`Damaged`: it is listed with its
one-line error (:func:`summarise`), asking for its curves or its network gets
409, and every other run, world and controller is served as before.
"""

from __future__ import annotations

import json
import math
import sqlite3
import threading
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from evbots.evolution.rundb import DB_NAME, RunDB, RunDBError

__all__ = ["Catalogue", "Damaged", "Listing", "NotFound", "RunEntry", "curves", "excerpt",
           "is_run_dir", "is_study_dir", "signature", "summarise"]

#: Columns of the generations table drawn in the standard panels; every other numeric
#: column (diagnostics added by later versions) gets a panel of its own.
STANDARD_COLUMNS = frozenset({
    "generation", "world", "world_index", "world_changed", "fitness_best", "fitness_mean",
    "fitness_worst", "wins", "wins_total", "wins_rolling", "mode2_share", "neurons_mean",
    "connections_mean", "neuron_age_mean", "distinct_lineages", "mutations_total",
    "mutations", "best_id", "best_lineage", "seconds",
})


class NotFound(LookupError):
    """An id, generation or file the server does not serve (HTTP 404)."""


class Damaged(RuntimeError):
    """A run the server lists but cannot read (HTTP 409; the message is one line)."""


def excerpt(value: object, n: int = 40) -> str:
    """``repr(value)`` cut to about ``n`` characters: what an error echoes of an input."""
    text = repr(value)
    return text if len(text) <= n else text[: n - 3] + "..."


def is_run_dir(path: Path) -> bool:
    return (path / "config.json").is_file() and (path / DB_NAME).is_file()


def is_study_dir(path: Path) -> bool:
    return (path / "design.toml").is_file()


def _inside(path: Path, root: Path) -> bool:
    try:
        path.resolve().relative_to(root.resolve())
    except ValueError:
        return False
    return True


def signature(path: Path) -> tuple:
    """What changes when a run is written: the inode, size and modification time of its
    ``config.json``, database and write-ahead log (a live run's new generations are in
    the log until they are checkpointed), None for a file that is not there."""
    out: list[tuple[int, int, int] | None] = []
    for name in ("config.json", DB_NAME, f"{DB_NAME}-wal"):
        try:
            st = (path / name).stat()
        except OSError:
            out.append(None)
            continue
        out.append((st.st_ino, st.st_size, st.st_mtime_ns))
    return tuple(out)


@dataclass(frozen=True)
class RunEntry:
    """One run the server shows."""

    id: str
    path: Path
    label: str
    study: str | None = None
    condition: str | None = None

    def config(self) -> dict[str, Any]:
        try:
            cfg = json.loads((self.path / "config.json").read_text())
        except (OSError, ValueError) as exc:
            raise Damaged(f"run {self.id}: unreadable config.json ({exc})") from None
        if not isinstance(cfg, dict):
            raise Damaged(f"run {self.id}: config.json is not a JSON object")
        return cfg

    def db(self) -> RunDB:
        db_path = self.path / DB_NAME
        try:
            if db_path.is_file() and db_path.stat().st_size == 0:
                raise Damaged(f"run {self.id}: {DB_NAME} is empty (0 bytes)")
            return RunDB.open_read_only(db_path)
        except (OSError, RunDBError) as exc:
            raise Damaged(f"run {self.id}: {exc}") from None

    def summary(self) -> dict[str, Any]:
        cfg = self.config()
        with self.db() as db:
            try:
                last = db.last_generation()
                row = db.conn.execute("SELECT world, fitness_best, wins_rolling FROM "
                                      "generations ORDER BY generation DESC LIMIT 1"
                                      ).fetchone()
            except sqlite3.Error as exc:
                raise Damaged(f"run {self.id}: unreadable {DB_NAME} ({exc})") from None
        # the task (docs/tasks.md) only when it is not ctf: a ctf run's summary is as it was
        task = {"task": cfg["task"]} if cfg.get("task", "ctf") != "ctf" else {}
        return {"id": self.id, "label": self.label, "study": self.study,
                "condition": self.condition, "preset": cfg.get("name"), **task,
                "generations_done": 0 if last is None else last + 1,
                "generations_target": cfg.get("generations"),
                "world": row[0] if row else None,
                "fitness_best": row[1] if row else None,
                "wins_rolling": row[2] if row else None}


class Catalogue:
    """The runs and studies named on the command line (module docstring)."""

    def __init__(self, folders: list[Path]) -> None:
        self.roots: list[tuple[str, Path]] = []
        for i, folder in enumerate(folders):
            folder = Path(folder)
            if is_run_dir(folder):
                self.roots.append(("run", folder))
            elif is_study_dir(folder):
                self.roots.append(("study", folder))
            else:
                raise ValueError(f"{folder}: neither a run (config.json and {DB_NAME}) nor a "
                                 "study (design.toml)")
            del i

    def runs(self) -> list[RunEntry]:
        out: list[RunEntry] = []
        for i, (kind, root) in enumerate(self.roots):
            if kind == "run":
                out.append(RunEntry(str(i), root, root.name or str(root)))
                continue
            runs_dir = root / "runs"
            if not runs_dir.is_dir() or not _inside(runs_dir, root):
                continue
            for cond in sorted(p for p in runs_dir.iterdir() if p.is_dir()):
                for seed in sorted(p for p in cond.iterdir() if p.is_dir()):
                    if not seed.name.startswith("seed_") or not is_run_dir(seed):
                        continue
                    if not _inside(seed, root):
                        continue
                    out.append(RunEntry(f"{i}/{cond.name}/{seed.name}", seed,
                                        f"{root.name}: {cond.name} {seed.name}",
                                        study=str(i), condition=cond.name))
        return out

    def summaries(self) -> list[dict[str, Any]]:
        """Every run's summary (:func:`summarise`), each read from its database."""
        return [summarise(entry) for entry in self.runs()]

    def studies(self) -> list[dict[str, Any]]:
        return [{"id": str(i), "label": root.name or str(root)}
                for i, (kind, root) in enumerate(self.roots) if kind == "study"]

    def run(self, run_id: str) -> RunEntry:
        for entry in self.runs():
            if entry.id == run_id:
                return entry
        raise NotFound(f"no run {excerpt(run_id)}")


def summarise(entry: RunEntry) -> dict[str, Any]:
    """A run's summary; a damaged run is ``{id, label, study, condition, error}`` with its
    one-line error."""
    try:
        return entry.summary()
    except (Damaged, sqlite3.Error, OSError) as exc:
        return {"id": entry.id, "label": entry.label, "study": entry.study,
                "condition": entry.condition, "error": " ".join(str(exc).split())[:200]}


class Listing:
    """The runs' summaries for ``/api/sources``, each read again only when its run's files
    changed (:func:`signature`): listing a study of finished runs costs a few ``stat``
    calls per run instead of a database opened per run. ``reads`` counts the summaries
    read. Safe to call from several threads."""

    def __init__(self, catalogue: Catalogue) -> None:
        self.catalogue = catalogue
        self.reads = 0
        self._known: dict[tuple[str, Path], tuple[tuple, dict[str, Any]]] = {}
        self._lock = threading.Lock()

    def summaries(self) -> list[dict[str, Any]]:
        out = []
        for entry in self.catalogue.runs():
            key, sig = (entry.id, entry.path), signature(entry.path)
            with self._lock:
                known = self._known.get(key)
            if known is None or known[0] != sig:
                known = (sig, summarise(entry))
                with self._lock:
                    self.reads += 1
                    self._known[key] = known
            out.append(known[1])
        return out


def _clean(v: Any) -> Any:
    """JSON-safe value: NaN and infinities become null."""
    if isinstance(v, float) and not math.isfinite(v):
        return None
    return v


def curves(entry: RunEntry, since: int = -1) -> dict[str, Any]:
    """The training curves of a run: every column of its generations table for the
    generations after ``since``, as ``{column: [values]}``, plus what the panels need from
    its configuration (the threshold and window of the rolling win mean, the world
    sequence, 5.3.1) and which columns are diagnostics (not among the standard ones)."""
    cfg = entry.config()
    with entry.db() as db:
        try:
            cur = db.conn.execute("SELECT * FROM generations WHERE generation > ? "
                                  "ORDER BY generation", (int(since),))
            names = [d[0] for d in cur.description]
            rows = cur.fetchall()
            ind = db.conn.execute(
                "SELECT generation, MAX(neurons), MAX(connections), MIN(neurons), "
                "MIN(connections) FROM individuals WHERE generation > ? GROUP BY generation "
                "ORDER BY generation", (int(since),)).fetchall()
        except sqlite3.Error as exc:
            raise Damaged(f"run {entry.id}: unreadable {DB_NAME} ({exc})") from None
    columns = {n: [_clean(r[k]) for r in rows] for k, n in enumerate(names)
               if n != "mutations"}
    sizes = {g: r for g, *r in ind}
    gens = columns.get("generation", [])
    for k, name in enumerate(("neurons_max", "connections_max", "neurons_min",
                              "connections_min")):
        columns[name] = [sizes[g][k] if g in sizes else None for g in gens]
    diagnostics = [n for n in names if n not in STANDARD_COLUMNS and n != "mutations"
                   and all(isinstance(v, int | float) or v is None for v in columns[n])]
    return {"id": entry.id, "label": entry.label, "columns": columns,
            "diagnostics": diagnostics,
            "threshold": cfg.get("threshold"), "rolling_window": cfg.get("rolling_window"),
            "worlds": cfg.get("worlds", []), "generations_target": cfg.get("generations"),
            "population_size": cfg.get("population_size")}
