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
"""

from __future__ import annotations

import sqlite3
from pathlib import Path
from typing import Any

__all__ = ["StudyDB", "STUDY_DB", "FIG64_COLUMNS"]

STUDY_DB = "study.sqlite"
_COLUMNS = ("condition", "seed", "generation", "world", "opponent", "wins", "losses",
            "draws", "games", "best_index", "best_wins")
FIG64_COLUMNS = ("condition", "seed", "final_generation", "generation", "world",
                 "final_wins", "earlier_wins", "draws", "games")


class StudyDB:
    """A connection to ``study.sqlite`` (a context manager)."""

    def __init__(self, path: str | Path, create: bool = False) -> None:
        path = Path(path)
        if not create and not path.is_file():
            raise FileNotFoundError(f"{path}: no study database")
        self.conn = sqlite3.connect(path, isolation_level=None)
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

    def __enter__(self) -> StudyDB:
        return self

    def __exit__(self, *exc: object) -> None:
        self.conn.close()

    def _insert(self, table: str, n_columns: int, rows: list[tuple]) -> None:
        self.conn.execute("BEGIN IMMEDIATE")
        try:
            self.conn.executemany(f"INSERT OR REPLACE INTO {table} VALUES "
                                  f"({', '.join('?' * n_columns)})", rows)
        except BaseException:
            self.conn.execute("ROLLBACK")
            raise
        self.conn.execute("COMMIT")

    def write_unit(self, condition: str, seed: int, result: dict[str, Any]) -> None:
        """The rows of one evaluated generation, in one transaction (replacing any)."""
        rows = [(condition, seed, result["generation"], w, opp, r["wins"], r["losses"],
                 r["draws"], r["games"], result["best_index"], result["best_wins"])
                for w, by_opp in result["records"].items() for opp, r in by_opp.items()]
        self._insert("evaluations", len(_COLUMNS), rows)

    def write_fig64(self, condition: str, seed: int, result: dict[str, Any]) -> None:
        """The row of one Fig 6.4 tournament (a result of
        :func:`evbots.studies.units.final_against_earlier`), replacing any."""
        r = result["record"]
        self._insert("fig64", len(FIG64_COLUMNS), [
            (condition, seed, result["final_generation"], result["generation"],
             result["world"], r["wins"], r["losses"], r["draws"], r["games"])])

    def has_fig64(self) -> bool:
        """Whether the database has the ``fig64`` table (older ones do not)."""
        return self.conn.execute("SELECT 1 FROM sqlite_master WHERE type = 'table' AND "
                                 "name = 'fig64'").fetchone() is not None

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
