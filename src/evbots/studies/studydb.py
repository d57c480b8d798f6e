"""The study database ``DIR/study.sqlite``: evaluation results, written by the driver only.

``evaluations`` - one row per (condition, seed, generation, world, opponent): the record
of the best individual of that generation (selected by ``best_tournaments``
intra-population tournaments, 6.1) against the opponent in the world: ``wins, losses,
draws, games`` from the evolved side, ``best_index`` (its index in the population) and
``best_wins`` (its wins in the selection tournaments). A unit's rows are written in one
transaction, so a killed study never leaves half a unit.
"""

from __future__ import annotations

import sqlite3
from pathlib import Path
from typing import Any

__all__ = ["StudyDB", "STUDY_DB"]

STUDY_DB = "study.sqlite"
_COLUMNS = ("condition", "seed", "generation", "world", "opponent", "wins", "losses",
            "draws", "games", "best_index", "best_wins")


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

    def __enter__(self) -> StudyDB:
        return self

    def __exit__(self, *exc: object) -> None:
        self.conn.close()

    def write_unit(self, condition: str, seed: int, result: dict[str, Any]) -> None:
        """The rows of one evaluated generation, in one transaction (replacing any)."""
        rows = [(condition, seed, result["generation"], w, opp, r["wins"], r["losses"],
                 r["draws"], r["games"], result["best_index"], result["best_wins"])
                for w, by_opp in result["records"].items() for opp, r in by_opp.items()]
        self.conn.execute("BEGIN IMMEDIATE")
        try:
            self.conn.executemany(f"INSERT OR REPLACE INTO evaluations VALUES "
                                  f"({', '.join('?' * len(_COLUMNS))})", rows)
        except BaseException:
            self.conn.execute("ROLLBACK")
            raise
        self.conn.execute("COMMIT")

    def done(self) -> set[tuple[str, int, int, str, str]]:
        """Every (condition, seed, generation, world, opponent) with a row."""
        return {tuple(r) for r in self.conn.execute(
            "SELECT condition, seed, generation, world, opponent FROM evaluations")}

    def rows(self) -> list[dict[str, Any]]:
        """Every row, sorted by its key."""
        cur = self.conn.execute(f"SELECT {', '.join(_COLUMNS)} FROM evaluations ORDER BY "
                                "condition, seed, generation, world, opponent")
        return [dict(zip(_COLUMNS, r, strict=True)) for r in cur]
