"""Tiny study designs for the studies tests: a whole study in a few seconds."""

from __future__ import annotations

from pathlib import Path
from typing import Any


def tiny_design_dict(**over: Any) -> dict[str, Any]:
    data: dict[str, Any] = {
        "name": "tiny",
        "conditions": {"single": {"preset": "population1-sees"},
                       "incremental": {"preset": "population3-sees"}},
        "common": {"population_size": 4, "max_steps": 15, "worlds": ["train1"],
                   "network": {"n_internal": 4}},
        "seeds": 2, "generations": 3, "evaluate_generations": [2],
        "opponents": ["idle"], "worlds": ["test1"], "pairs": 1, "best_tournaments": 1,
        "evaluation_max_steps": 15, "chunk_generations": 2,
    }
    data.update(over)
    return data


def run_dir_files(out: Path) -> dict[str, bytes]:
    """Every file of a study directory but the databases, by relative path."""
    return {str(p.relative_to(out)): p.read_bytes() for p in sorted(out.rglob("*"))
            if p.is_file() and not p.name.endswith((".sqlite", "-wal", "-shm"))
            and p.name != ".evbots.lock"}  # the lock file holds the writer's process id


def run_db_rows(out: Path) -> dict[str, list]:
    """Every row of every run database of a study, the wall-clock column left out."""
    from evbots.evolution.rundb import RunDB

    rows = {}
    for db_path in sorted(out.glob("runs/*/*/run.sqlite")):
        with RunDB(db_path) as db:
            rows[str(db_path.relative_to(out))] = [
                db.generations(include_timing=False), db.individuals(),
                db.conn.execute("SELECT generation, genome FROM best_genomes "
                                "ORDER BY generation").fetchall()]
    return rows


def study_rows(out: Path) -> list[dict]:
    from evbots.studies.studydb import StudyDB

    with StudyDB(out / "study.sqlite") as db:
        return db.rows()


def fig64_rows(out: Path) -> list[dict]:
    from evbots.studies.studydb import StudyDB

    with StudyDB(out / "study.sqlite") as db:
        return db.fig64_rows()


#: Design files written by the hand-made TOML writer of evbots before tomli-w
#: (``old_writer_nelson2003_5seeds.toml`` is the design.toml of a real 5-seed study).
OLD_WRITER = Path(__file__).parent / "data"


def make_old_study(out: Path) -> None:
    """Turn a complete study directory into one written before Fig 6.4 was part of a
    study: the old writer's design.toml and a study.sqlite without the ``fig64`` table."""
    import sqlite3

    (out / "design.toml").write_text((OLD_WRITER / "old_writer_tiny.toml").read_text())
    con = sqlite3.connect(out / "study.sqlite")
    con.execute("DROP TABLE fig64")
    con.commit()
    con.execute("VACUUM")
    con.close()


def clock_free_db_bytes(db_path: Path, scratch: Path) -> bytes:
    """The bytes of a copy of a run database with the wall-clock column zeroed and the
    file vacuumed: equal for runs that differ only in timing."""
    import shutil
    import sqlite3

    scratch.parent.mkdir(parents=True, exist_ok=True)
    shutil.copyfile(db_path, scratch)
    con = sqlite3.connect(scratch)
    con.execute("UPDATE generations SET seconds = 0")
    con.commit()
    con.execute("VACUUM")
    con.close()
    return scratch.read_bytes()


#: Per condition and seed: wins vs kb, (wins, losses) vs kb-table, homing, kb's homing,
#: coverage, kb's coverage, blocked share, sensor dependence.
GOOD = {1: (110, (90, 60), 20.0, 11.0, 38.0, 40.0, 0.05, 0.4),
        2: (104, (80, 70), 22.0, 12.0, 37.0, 41.0, 0.04, 0.5),
        3: (100, (70, 75), 24.0, 12.0, 36.0, 40.0, 0.03, 0.3)}
POOR = {1: (50, (40, 90), 30.0, 12.0, 25.0, 40.0, 0.20, 0.5),
        2: (40, (30, 95), 60.0, 12.0, 24.0, 42.0, 0.15, 0.2),
        3: (45, (50, 60), 45.0, 11.0, 30.0, 40.0, 0.10, 0.1)}


def search_study(out, final=4):
    """A two-condition study against kb and kb-table whose final bests pass (good) or fail
    (poor) every search criterion (tests/studies/test_search_criteria.py)."""
    from evbots.studies.design import design_from_dict, design_toml
    from evbots.studies.studydb import StudyDB

    design = design_from_dict(tiny_design_dict(
        conditions={"good": {"preset": "population4-sees"}, "poor": {"preset": "population4-sees"}},
        common={}, seeds=[1, 2, 3], generations=final, evaluate_generations=[final],
        opponents=["kb", "kb-table"], worlds=["test3"], pairs=120, diagnostics=True,
        initial_seed_offset=0))
    out.mkdir()
    (out / "design.toml").write_text(design_toml(design))
    with StudyDB(out / "study.sqlite", create=True, diagnostics=True) as db:
        for name, values in (("good", GOOD), ("poor", POOR)):
            for seed, (w, (tw, tl), hom, kb_hom, cov, kb_cov, blk, dep) in values.items():
                kb = {"wins": w, "losses": 100, "draws": 140 - w, "games": 240}
                table = {"wins": tw, "losses": tl, "draws": 240 - tw - tl, "games": 240}

                def diag(rec, blk=blk, dep=dep, hom=hom, cov=cov, kb_hom=kb_hom,
                         kb_cov=kb_cov):
                    return {"games": 240, "out_of_range_share": 0.0, "max_abs_command": 1.0,
                            "blocked_share": blk, "sensor_dependence": dep,
                            "homing_steps": hom, "coverage_100": cov,
                            "opponent": {"blocked_share": 0.03, "homing_steps": kb_hom,
                                         "coverage_100": kb_cov},
                            "sighted": rec, "blind": rec}
                db.write_unit(name, seed, {
                    "generation": final, "best_index": 0, "best_wins": 1,
                    "records": {"test3": {"kb": kb, "kb-table": table}},
                    "diagnostics": {"test3": {"kb": diag(kb), "kb-table": diag(table)}}})
