"""A study on one page (issue 26): the conditions side by side, read only.

:func:`study_view` gives the page's JSON for one study of the catalogue:

=============  ==========================================================================
key            what
=============  ==========================================================================
``stats``      :func:`evbots.studies.report.study_statistics`: per condition its factors
               (Table 5.3), the final win share against each opponent in each world with
               its 95 % interval and every seed's (Fig 6.2-6.3), the sweep over evaluated
               generations, Fig 6.4, the factor tests and the claims with their verdicts
               (6.2-6.3); ``null`` with ``error`` when the study has no readable design
``seeds``      per condition, every seed's training curves (wins and the rolling mean of
               wins per generation, best fitness) from its run database
``league``     the table of the study's league (``STUDY/league``, ``evbots study
               league``): OpenSkill ratings and the Bradley-Terry check; ``null``
               without one
``bests``      every evaluated best (condition, seed, generation, world, opponent, its
               record), with the replay it stands for: ``red`` = ``run:ID@GEN`` (the run's
               training-fittest network at that generation, as the page plays it)
=============  ==========================================================================

Everything is read with read-only connections (``StudyDB(read_only=True)``,
``RunDB.open_read_only``): the page writes nothing into the study.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from evbots.web.runs import Catalogue, Damaged, NotFound, curves, excerpt

__all__ = ["study_view"]


def _seed_curves(entry: Any) -> dict[str, Any]:
    try:
        c = curves(entry)["columns"]
    except Damaged as exc:
        return {"run": entry.id, "error": str(exc)}
    return {
        "run": entry.id,
        "generation": c["generation"],
        "wins": c.get("wins", []),
        "wins_rolling": c.get("wins_rolling", []),
        "fitness_best": c.get("fitness_best", []),
    }


def _bests(root: Path, ids: dict[tuple[str, int], str]) -> list[dict[str, Any]]:
    # local: it loads studies.design's models (0.2 s), needed only here
    from evbots.studies.studydb import STUDY_DB, StudyDB

    if not (root / STUDY_DB).is_file():
        return []
    with StudyDB(root / STUDY_DB, read_only=True) as db:
        rows = db.rows()
    out = []
    for r in sorted(
        rows, key=lambda r: (r["condition"], r["seed"], r["generation"], r["world"], r["opponent"])
    ):
        run = ids.get((r["condition"], r["seed"]))
        out.append(
            {
                **{
                    k: r[k]
                    for k in (
                        "condition",
                        "seed",
                        "generation",
                        "world",
                        "opponent",
                        "wins",
                        "losses",
                        "draws",
                        "games",
                    )
                },
                "red": None if run is None else f"run:{run}@{r['generation']}",
            }
        )
    return out


def _league(root: Path, view: dict[str, Any]) -> dict[str, Any] | None:
    # local: it loads SciPy (1.5 s), needed only here
    from evbots.league.db import is_league
    from evbots.league.table import league_table

    folder = root / "league"
    if not is_league(folder):
        return None
    try:
        return league_table(folder, read_only=True)
    except Exception as exc:  # noqa: BLE001 - a damaged league is the user's to see
        view.setdefault("error", " ".join(f"league: {exc}".split())[:300])
        return None


def study_view(catalogue: Catalogue, study_id: str) -> dict[str, Any]:
    """The page's JSON of the study ``study_id`` (module docstring)."""
    # local: it loads studies.design's models (0.2 s), needed only here
    from evbots.studies.report import study_statistics

    roots = [(str(i), root) for i, (kind, root) in enumerate(catalogue.roots) if kind == "study"]
    root = next((r for i, r in roots if i == study_id), None)
    if root is None:
        raise NotFound(f"no study {excerpt(study_id)}")
    entries = [e for e in catalogue.runs() if e.study == study_id]
    seeds: dict[str, list[dict[str, Any]]] = {}
    ids: dict[tuple[str, int], str] = {}
    for e in entries:
        seed = e.id.rsplit("seed_", 1)[-1]
        curve = {"seed": seed, **_seed_curves(e)}
        seeds.setdefault(e.condition or "", []).append(curve)
        if seed.isdigit():
            ids[(e.condition or "", int(seed))] = e.id
    view: dict[str, Any] = {
        "id": study_id,
        "label": root.name or str(root),
        "seeds": seeds,
        "stats": None,
    }
    try:
        view["stats"] = study_statistics(root)
    except Exception as exc:  # noqa: BLE001 - a damaged study is the user's to see
        view["error"] = " ".join(f"{type(exc).__name__}: {exc}".split())[:300]
    view["league"] = _league(root, view)
    try:
        view["bests"] = _bests(root, ids)
    except Exception as exc:  # noqa: BLE001
        view["bests"] = []
        view.setdefault("error", " ".join(str(exc).split())[:300])
    return view
