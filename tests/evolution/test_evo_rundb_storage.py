"""run.sqlite stores a best genome that repeats the generation before only once."""

from __future__ import annotations

from evbots.evolution.rundb import GENERATION_COLUMNS, RunDB


def _row(g: int) -> dict:
    """A generation row with every column (whatever columns the schema has)."""
    row = dict.fromkeys((n for n, _ in GENERATION_COLUMNS), 0)
    row.update(generation=g, world="train1", mutations="{}")
    return row


def test_a_repeated_best_is_stored_empty_and_read_back_whole_also_after_truncation(tmp_path):
    with RunDB(tmp_path / "run.sqlite", create=True) as db:
        for g, blob in enumerate([b"A" * 50, b"A" * 50, b"B" * 50, b"B" * 50, b"B" * 50]):
            db.write_generation(_row(g), [], blob)
        stored = db.conn.execute("SELECT generation, length(genome) FROM best_genomes "
                                 "ORDER BY generation").fetchall()
        assert stored == [(0, 50), (1, 0), (2, 50), (3, 0), (4, 0)]
        assert [db.best_genome(g)[1][:1] for g in range(5)] == [b"A", b"A", b"B", b"B", b"B"]
        assert db.best_genome() == (4, b"B" * 50)
        assert db.best_genome(5) is None
        db.truncate(3)
        db.write_generation(_row(3), [], b"A" * 50)
        assert db.best_genome(3) == (3, b"A" * 50)
        assert db.best_genome() == (3, b"A" * 50)
