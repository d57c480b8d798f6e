"""The study database ``DIR/study.sqlite``: evaluation results, written by the driver only.

``evaluations`` - one row per (condition, seed, generation, world, opponent): the record
of the best individual of that generation (selected by ``best_tournaments``
intra-population tournaments, 6.1) against the opponent in the world: ``wins, losses,
draws, games`` from the evolved side, ``best_index`` (its index in the population) and
``best_wins`` (its wins in the selection tournaments). A unit's rows are written in one
transaction, so a killed study never leaves half a unit.

``fig64`` - one row per (condition, seed, final_generation, generation, world): the
tournament of Fig 6.4 (6.3) between the best of the final generation and the best of the
earlier ``generation`` in ``world`` (the design's hardest): ``final_wins`` (the final
best's wins), ``earlier_wins`` (the earlier best's), ``draws``, ``games``. A database
written before this table existed reads as holding no such rows; running the study
creates the table and adds them.

``diagnostics`` - only in a study whose design has ``diagnostics = true``: one row per
(condition, seed, generation, world, opponent), beside the ``evaluations`` row of the same
key and written in the same transaction: what :func:`evbots.evaluation.diagnose.diagnose`
gives for the evaluation's games (docs/diagnostics.md, 7.3.1): ``games``,
``out_of_range_share``, ``max_abs_command``, ``blocked_share``, ``sensor_dependence``,
the sighted record ``sighted_wins, sighted_losses, sighted_draws`` (equal to the
evaluation's) and the blind copy's ``blind_wins, blind_losses, blind_draws``; then the
search measures of both teams (:mod:`evbots.evaluation.search`): ``homing_steps``,
``coverage_100`` (the best's), ``opponent_blocked_share``, ``opponent_homing_steps``,
``opponent_coverage_100`` (NULL where there is none: homing without a won game, and in
rows written before these columns existed; opening such a table to write adds them). A
database without the table reads as holding no such rows.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from evbots.sqlitedb import columns, connect, has_table, immediate

__all__ = ["StudyDB", "STUDY_DB", "FIG64_COLUMNS", "DIAGNOSTIC_COLUMNS", "SEARCH_COLUMNS"]

STUDY_DB = "study.sqlite"
_COLUMNS = ("condition", "seed", "generation", "world", "opponent", "wins", "losses",
            "draws", "games", "best_index", "best_wins")
#: The ``diagnostics`` table: the key, then diagnose's numbers for the evaluation's games.
DIAGNOSTIC_COLUMNS = ("condition", "seed", "generation", "world", "opponent", "games",
                      "out_of_range_share", "max_abs_command", "blocked_share",
                      "sensor_dependence", "sighted_wins", "sighted_losses", "sighted_draws",
                      "blind_wins", "blind_losses", "blind_draws", "homing_steps",
                      "coverage_100", "opponent_blocked_share", "opponent_homing_steps",
                      "opponent_coverage_100")
#: Columns added after the first diagnostics tables: nullable (older rows hold NULL).
SEARCH_COLUMNS = DIAGNOSTIC_COLUMNS[-5:]
_REAL = {"out_of_range_share", "max_abs_command", "blocked_share", "sensor_dependence",
         *SEARCH_COLUMNS}


def _sql_type(column: str) -> str:
    if column in ("condition", "world", "opponent"):
        return "TEXT"
    return "REAL" if column in _REAL else "INTEGER"


FIG64_COLUMNS = ("condition", "seed", "final_generation", "generation", "world",
                 "final_wins", "earlier_wins", "draws", "games")


class StudyDB:
    """A connection to ``study.sqlite`` (a context manager)."""

    def __init__(self, path: str | Path, create: bool = False,
                 diagnostics: bool = False, read_only: bool = False) -> None:
        """Open ``path``; ``create`` makes the tables (``diagnostics`` too only when
        ``diagnostics``: a study without them writes the database it wrote before);
        ``read_only`` opens it SQLite ``mode=ro`` (for the report and ``evbots serve``:
        the database is never written, and a rollback-journal database gets nothing
        created beside it)."""
        path = Path(path)
        if not create and not path.is_file():
            raise FileNotFoundError(f"{path}: no study database")
        self.conn = connect(path, "mode=ro" if read_only and not create else None)
        if create:
            self.conn.execute(
                "CREATE TABLE IF NOT EXISTS evaluations (condition TEXT NOT NULL, "
                "seed INTEGER NOT NULL, generation INTEGER NOT NULL, world TEXT NOT NULL, "
                "opponent TEXT NOT NULL, wins INTEGER NOT NULL, losses INTEGER NOT NULL, "
                "draws INTEGER NOT NULL, games INTEGER NOT NULL, best_index INTEGER NOT NULL, "
                "best_wins INTEGER NOT NULL, "
                "PRIMARY KEY (condition, seed, generation, world, opponent))")
            self.conn.execute(
                "CREATE TABLE IF NOT EXISTS fig64 (condition TEXT NOT NULL, "
                "seed INTEGER NOT NULL, final_generation INTEGER NOT NULL, "
                "generation INTEGER NOT NULL, world TEXT NOT NULL, "
                "final_wins INTEGER NOT NULL, earlier_wins INTEGER NOT NULL, "
                "draws INTEGER NOT NULL, games INTEGER NOT NULL, "
                "PRIMARY KEY (condition, seed, final_generation, generation, world))")
            if diagnostics:
                cols = ", ".join(f"{c} {_sql_type(c)}"
                                 + ("" if c in SEARCH_COLUMNS else " NOT NULL")
                                 for c in DIAGNOSTIC_COLUMNS)
                self.conn.execute(f"CREATE TABLE IF NOT EXISTS diagnostics ({cols}, "
                                  "PRIMARY KEY (condition, seed, generation, world, opponent))")
                have = self._columns("diagnostics")
                for c in SEARCH_COLUMNS:
                    if c not in have:
                        self.conn.execute(f"ALTER TABLE diagnostics ADD COLUMN {c} "
                                          f"{_sql_type(c)}")

    def record_precision(self, precision: str) -> None:
        """Record the study's precision in a ``settings`` table (written for fast studies
        only: an exact study's database is what it was before; no table reads as exact)."""
        self._record_setting("precision", precision)

    def precision(self) -> str:
        """The study's precision (:meth:`record_precision`)."""
        return self._setting("precision", "exact")

    def record_task(self, task: str) -> None:
        """Record the study's task (docs/tasks.md) in the ``settings`` table (written for
        tasks other than ``ctf`` only: no row reads as ``ctf``)."""
        self._record_setting("task", task)

    def task(self) -> str:
        """The study's task (:meth:`record_task`)."""
        return self._setting("task", "ctf")

    def _record_setting(self, key: str, value: str) -> None:
        with immediate(self.conn):
            self.conn.execute("CREATE TABLE IF NOT EXISTS settings (key TEXT PRIMARY KEY, "
                              "value TEXT NOT NULL)")
            self.conn.execute("INSERT OR REPLACE INTO settings VALUES (?, ?)",
                              (key, value))

    def _setting(self, key: str, default: str) -> str:
        if not self._has("settings"):
            return default
        row = self.conn.execute("SELECT value FROM settings WHERE key = ?",
                                (key,)).fetchone()
        return default if row is None else str(row[0])

    def __enter__(self) -> StudyDB:
        return self

    def __exit__(self, *exc: object) -> None:
        self.conn.close()

    def _insert(self, table: str, n_columns: int, rows: list[tuple],
                more: tuple[str, int, list[tuple]] | None = None) -> None:
        """``rows`` into ``table`` (and ``more``: another table's rows) in one
        transaction."""
        with immediate(self.conn):
            for t, n, r in ((table, n_columns, rows), *(() if more is None else (more,))):
                self.conn.executemany(f"INSERT OR REPLACE INTO {t} VALUES "
                                      f"({', '.join('?' * n)})", r)

    def write_unit(self, condition: str, seed: int, result: dict[str, Any]) -> None:
        """The rows of one evaluated generation (a result of
        :func:`evbots.studies.units.evaluate_generation`): its evaluations and, when it has
        them, its diagnostics, in one transaction (replacing any)."""
        g = result["generation"]
        rows = [(condition, seed, g, w, opp, r["wins"], r["losses"],
                 r["draws"], r["games"], result["best_index"], result["best_wins"])
                for w, by_opp in result["records"].items() for opp, r in by_opp.items()]
        more = None
        if result.get("diagnostics") is not None:
            diag = [(condition, seed, g, w, opp, d["games"], d["out_of_range_share"],
                     d["max_abs_command"], d["blocked_share"], d["sensor_dependence"],
                     d["sighted"]["wins"], d["sighted"]["losses"], d["sighted"]["draws"],
                     d["blind"]["wins"], d["blind"]["losses"], d["blind"]["draws"],
                     d.get("homing_steps"), d.get("coverage_100"),
                     *((d.get("opponent") or {}).get(k) for k in
                       ("blocked_share", "homing_steps", "coverage_100")))
                    for w, by_opp in result["diagnostics"].items()
                    for opp, d in by_opp.items()]
            more = ("diagnostics", len(DIAGNOSTIC_COLUMNS), diag)
        self._insert("evaluations", len(_COLUMNS), rows, more)

    def write_fig64(self, condition: str, seed: int, result: dict[str, Any]) -> None:
        """The row of one Fig 6.4 tournament (a result of
        :func:`evbots.studies.units.final_against_earlier`), replacing any."""
        r = result["record"]
        self._insert("fig64", len(FIG64_COLUMNS), [
            (condition, seed, result["final_generation"], result["generation"],
             result["world"], r["wins"], r["losses"], r["draws"], r["games"])])

    def _columns(self, table: str) -> set[str]:
        return columns(self.conn, table)

    def _has(self, table: str) -> bool:
        return has_table(self.conn, table)

    def has_fig64(self) -> bool:
        """Whether the database has the ``fig64`` table (older ones do not)."""
        return self._has("fig64")

    def diagnostics_done(self) -> set[tuple[str, int, int, str, str]]:
        """Every (condition, seed, generation, world, opponent) with a diagnostics row."""
        if not self._has("diagnostics"):
            return set()
        return {tuple(r) for r in self.conn.execute(
            "SELECT condition, seed, generation, world, opponent FROM diagnostics")}

    def diagnostics_rows(self) -> list[dict[str, Any]]:
        """Every diagnostics row, sorted by its key (none without the table)."""
        if not self._has("diagnostics"):
            return []
        have = self._columns("diagnostics")
        cols = [c for c in DIAGNOSTIC_COLUMNS if c in have]  # older tables lack the search
        cur = self.conn.execute(f"SELECT {', '.join(cols)} FROM diagnostics "
                                "ORDER BY condition, seed, generation, world, opponent")
        return [{**dict.fromkeys(DIAGNOSTIC_COLUMNS), **dict(zip(cols, r, strict=True))}
                for r in cur]

    def fig64_done(self) -> set[tuple[str, int, int, int, str]]:
        """Every (condition, seed, final_generation, generation, world) with a row."""
        if not self.has_fig64():
            return set()
        return {tuple(r) for r in self.conn.execute(
            "SELECT condition, seed, final_generation, generation, world FROM fig64")}

    def fig64_rows(self) -> list[dict[str, Any]]:
        """Every Fig 6.4 row, sorted by its key (none in an older database)."""
        if not self.has_fig64():
            return []
        cur = self.conn.execute(f"SELECT {', '.join(FIG64_COLUMNS)} FROM fig64 ORDER BY "
                                "condition, seed, final_generation, generation, world")
        return [dict(zip(FIG64_COLUMNS, r, strict=True)) for r in cur]

    def done(self) -> set[tuple[str, int, int, str, str]]:
        """Every (condition, seed, generation, world, opponent) with a row."""
        return {tuple(r) for r in self.conn.execute(
            "SELECT condition, seed, generation, world, opponent FROM evaluations")}

    def rows(self) -> list[dict[str, Any]]:
        """Every row, sorted by its key."""
        cur = self.conn.execute(f"SELECT {', '.join(_COLUMNS)} FROM evaluations ORDER BY "
                                "condition, seed, generation, world, opponent")
        return [dict(zip(_COLUMNS, r, strict=True)) for r in cur]
