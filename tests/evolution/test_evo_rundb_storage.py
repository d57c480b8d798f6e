"""run.sqlite stores a best genome that was the best of an earlier generation only once."""

from __future__ import annotations

import struct

from evbots.evolution.rundb import GENERATION_COLUMNS, SAME_AS, RunDB


def _row(g: int, best_id: int) -> dict:
    """A generation row with every column (whatever columns the schema has)."""
    row = dict.fromkeys((n for n, _ in GENERATION_COLUMNS), 0)
    row.update(generation=g, world="train1", mutations="{}", best_id=best_id)
    return row


def test_a_repeated_best_is_stored_as_a_reference_and_read_back_whole(tmp_path):
    a, b, c = b"A" * 50, b"B" * 50, b"C" * 50
    bests = [(7, a), (7, a), (9, b), (7, a), (9, b), (11, c), (12, c)]
    with RunDB(tmp_path / "run.sqlite", create=True) as db:
        for g, (best_id, blob) in enumerate(bests):
            db.write_generation(_row(g, best_id), [], blob)
        stored = [bytes(r[0]) for r in db.conn.execute(
            "SELECT genome FROM best_genomes ORDER BY generation")]
        ref = [SAME_AS + struct.pack("<I", k) for k in (0, 2)]
        # the same id and bytes: a reference to the first row; other ids: stored whole
        assert stored == [a, ref[0], b, ref[0], ref[1], c, c]
        assert [db.best_genome(g)[1] for g in range(7)] == [blob for _, blob in bests]
        assert db.best_genome() == (6, c) and db.best_genome(7) is None
        # rewriting the end (a resumed run) keeps every earlier reference valid
        db.truncate(3)
        db.write_generation(_row(3, 9), [], b)
        assert db.best_genome(3) == (3, b) and db.best_genome(1) == (1, a)
        assert bytes(db.conn.execute("SELECT genome FROM best_genomes WHERE generation = 3"
                                     ).fetchone()[0]) == ref[1]


def test_an_empty_best_row_of_an_earlier_evbots_reads_as_the_generation_before(tmp_path):
    a = b"A" * 50
    with RunDB(tmp_path / "run.sqlite", create=True) as db:
        db.write_generation(_row(0, 1), [], a)
        db.write_generation(_row(1, 2), [], b"B" * 50)
        db.write_generation(_row(2, 2), [], b"B" * 50)  # a reference to generation 1
        db.conn.execute("INSERT INTO generations (generation, world, world_index, "
                        "world_changed, fitness_best, fitness_mean, fitness_worst, wins, "
                        "wins_total, wins_rolling, mode2_share, neurons_mean, "
                        "connections_mean, neuron_age_mean, distinct_lineages, "
                        "mutations_total, mutations, best_id, best_lineage, seconds) VALUES "
                        "(3, 'train1', 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, '{}', 2, 0, 0)")
        db.conn.execute("INSERT INTO best_genomes VALUES (3, ?)", (b"",))
        assert db.best_genome(3) == (3, b"B" * 50)
