"""Runs: the run directory, determinism, resume equality, refusal, corruption (docs/limits.md)."""

from __future__ import annotations

import json
import shutil
import time

import numpy as np
import pytest
from evo_fakes import FakeOps, fake_play, small_config

from evbots.evolution import (
    Asked,
    AskTellError,
    Evolution,
    RunError,
    best_genome,
    evolve,
    load_run_config,
    load_snapshot,
    resume,
)
from evbots.evolution.checkpoint import CHECKPOINT_NAME, read_checkpoint
from evbots.evolution.reporters import RecordingReporter, Reporter
from evbots.evolution.rundb import GENERATION_COLUMNS, TIMING_COLUMNS, RunDB

OPS = FakeOps()


def rows(run_dir, include_timing=False):
    with RunDB(run_dir / "run.sqlite") as db:
        return db.generations(include_timing=include_timing), db.individuals()


def run(config, out, generations=None, **kw):
    return evolve(config, out, fake_play, generations, quiet=True, genome_ops=OPS, **kw)


def test_a_run_directory_holds_config_database_checkpoint_and_snapshots(tmp_path, config):
    run(config, tmp_path / "r", generations=11)
    d = tmp_path / "r"
    assert json.loads((d / "config.json").read_text()) == {**config.to_json(),
                                                           "generations": 11}
    assert load_run_config(d) == config.model_copy(update={"generations": 11})
    gens, inds = rows(d, include_timing=True)
    assert [g["generation"] for g in gens] == list(range(11))
    assert set(gens[0]) == {n for n, _ in GENERATION_COLUMNS}
    assert len(inds) == 11 * config.population_size
    assert sorted(p.name for p in (d / "populations").iterdir()) == \
        ["gen_0000.bin", "gen_0005.bin", "gen_0010.bin"]
    state = read_checkpoint(d, OPS)
    assert state is not None and state.generation == 11
    assert not list(d.glob(".*.tmp-*"))


def test_generation_rows_are_consistent_with_the_individuals(tmp_path, config):
    run(config, tmp_path / "r", generations=6)
    gens, inds = rows(tmp_path / "r")
    for g in gens:
        mine = [i for i in inds if i["generation"] == g["generation"]]
        fit = [i["fitness"] for i in mine]
        assert g["fitness_best"] == max(fit) and g["fitness_worst"] == min(fit)
        assert g["fitness_mean"] == pytest.approx(np.mean(fit))
        assert g["wins_total"] == sum(i["wins"] for i in mine) <= 2 * len(mine)
        assert g["mode2_share"] == pytest.approx(np.mean([i["mode2_fraction"] for i in mine]))
        assert g["distinct_lineages"] == len({i["lineage"] for i in mine})
        assert g["mutations_total"] == sum(g["mutations"].values())
        # mode 2 exactly for the individuals with a win (one tournament per generation)
        assert all((i["mode2_fraction"] == 1.0) == (i["wins"] > 0) for i in mine)


def test_same_seed_and_config_give_identical_databases(tmp_path, config):
    run(config, tmp_path / "a")
    run(config, tmp_path / "b")
    assert rows(tmp_path / "a") == rows(tmp_path / "b")


def test_a_different_seed_gives_a_different_history(tmp_path, config):
    run(config, tmp_path / "a", generations=5)
    run(config.model_copy(update={"seed": 99}), tmp_path / "b", generations=5)
    assert rows(tmp_path / "a")[0] != rows(tmp_path / "b")[0]


def test_evolve_to_20_equals_evolve_to_10_then_resume_to_20(tmp_path, config):
    run(config, tmp_path / "full", generations=20)
    run(config, tmp_path / "split", generations=10)
    assert len(rows(tmp_path / "split")[0]) == 10
    resume(tmp_path / "split", fake_play, 20, quiet=True, genome_ops=OPS)
    assert rows(tmp_path / "full") == rows(tmp_path / "split")
    assert (tmp_path / "full" / CHECKPOINT_NAME).read_bytes() == \
        (tmp_path / "split" / CHECKPOINT_NAME).read_bytes()


def test_generations_given_to_evolve_and_resume_become_the_runs_length(tmp_path, config):
    run(config, tmp_path / "r", generations=3)
    assert load_run_config(tmp_path / "r").generations == 3
    resume(tmp_path / "r", fake_play, quiet=True, genome_ops=OPS)
    assert len(rows(tmp_path / "r")[0]) == 3  # not the preset's length
    resume(tmp_path / "r", fake_play, 5, quiet=True, genome_ops=OPS)
    assert load_run_config(tmp_path / "r").generations == 5
    resume(tmp_path / "r", fake_play, quiet=True, genome_ops=OPS)
    assert len(rows(tmp_path / "r")[0]) == 5


class CopyCheckpointAt(Reporter):
    def __init__(self, generation, dest):
        self.at, self.dest = generation, dest

    def generation(self, record, state):  # type: ignore[override]
        if record.generation == self.at:
            # the checkpoint past this generation is written on a background thread
            # (the next one cannot start before this reporter returns): wait for it
            src = self.dest.parent / "r" / CHECKPOINT_NAME
            deadline = time.monotonic() + 60
            while read_checkpoint(src.parent, OPS).generation != record.generation + 1:
                assert time.monotonic() < deadline, "checkpoint never written"
                time.sleep(0.01)
            shutil.copy(src, self.dest)


def test_rows_beyond_the_checkpoint_are_replayed_only_with_discard_later(tmp_path, config):
    saved = tmp_path / "ckpt-after-3.bin"
    run(config, tmp_path / "r", generations=8, reporters=[CopyCheckpointAt(3, saved)])
    expected = rows(tmp_path / "r")
    # as if killed after writing rows 4..7 but before their checkpoints
    shutil.copy(saved, tmp_path / "r" / CHECKPOINT_NAME)
    with pytest.raises(RunError, match="refusing to delete generations 4-7"):
        resume(tmp_path / "r", fake_play, 8, quiet=True, genome_ops=OPS)
    assert rows(tmp_path / "r") == expected
    rec = RecordingReporter()
    resume(tmp_path / "r", fake_play, 8, [rec], quiet=True, genome_ops=OPS,
           discard_later=True)
    assert [r.generation for r in rec.records] == [4, 5, 6, 7]
    assert rows(tmp_path / "r") == expected


def test_killed_before_the_first_checkpoint_resumes_from_scratch(tmp_path, config):
    run(config, tmp_path / "full", generations=4)
    run(config, tmp_path / "r", generations=1)  # killed after generation 0's rows
    (tmp_path / "r" / CHECKPOINT_NAME).unlink()
    resume(tmp_path / "r", fake_play, 4, quiet=True, genome_ops=OPS)
    assert rows(tmp_path / "r") == rows(tmp_path / "full")


def test_evolve_refuses_a_non_empty_directory(tmp_path, config):
    run(config, tmp_path / "r", generations=2)
    before = rows(tmp_path / "r")
    with pytest.raises(RunError, match="not empty; refusing"):
        run(config, tmp_path / "r", generations=4)
    assert rows(tmp_path / "r") == before
    (tmp_path / "other").mkdir()
    (tmp_path / "other" / "notes.txt").write_text("mine")
    with pytest.raises(RunError, match="refusing"):
        run(config, tmp_path / "other")
    assert (tmp_path / "other" / "notes.txt").read_text() == "mine"


def test_evolve_accepts_an_existing_empty_directory(tmp_path, config):
    (tmp_path / "r").mkdir()
    run(config, tmp_path / "r", generations=1)
    assert len(rows(tmp_path / "r")[0]) == 1


def test_resume_of_something_that_is_not_a_run_is_a_clear_error(tmp_path):
    with pytest.raises(RunError, match="no such run directory"):
        resume(tmp_path / "missing", fake_play, genome_ops=OPS)
    (tmp_path / "plain").mkdir()
    with pytest.raises(RunError, match="not an evbots run directory"):
        resume(tmp_path / "plain", fake_play, genome_ops=OPS)


@pytest.mark.parametrize("damage", ["flip", "truncate", "garbage"])
def test_resume_with_a_corrupt_checkpoint_is_a_clear_error(tmp_path, config, damage):
    run(config, tmp_path / "r", generations=3)
    path = tmp_path / "r" / CHECKPOINT_NAME
    data = bytearray(path.read_bytes())
    if damage == "flip":
        data[len(data) // 2] ^= 0xFF
    elif damage == "truncate":
        data = data[: len(data) // 2]
    else:
        data = bytearray(b"hello world")
    path.write_bytes(bytes(data))
    with pytest.raises(RunError, match="corrupt checkpoint"):
        resume(tmp_path / "r", fake_play, 5, quiet=True, genome_ops=OPS)
    assert len(rows(tmp_path / "r")[0]) == 3  # nothing was deleted


def test_resume_with_a_bad_config_json_is_a_clear_error(tmp_path, config):
    run(config, tmp_path / "r", generations=1)
    (tmp_path / "r" / "config.json").write_text('{"population_size": "many"}')
    with pytest.raises(RunError, match="config.json: population_size"):
        resume(tmp_path / "r", fake_play, genome_ops=OPS)


def test_evolve_with_an_unknown_world_writes_nothing(tmp_path):
    bad = small_config(worlds=["train1", "atlantis"])
    with pytest.raises(RunError, match="atlantis"):
        run(bad, tmp_path / "r")
    assert not (tmp_path / "r").exists()


def test_all_four_presets_start_from_one_identical_initial_population():
    states = [Evolution.initial_state(small_config(n, seed=s), OPS)
              for s, n in enumerate(["population1-sees", "population2-sees", "population3-sees",
                                     "population4-sees"])]
    first = states[0].population
    for st in states[1:]:
        assert all(a.equals(b) for a, b in zip(first.genomes, st.population.genomes,
                                                strict=True))
    other = Evolution.initial_state(small_config(initial_population_seed=5), OPS)
    assert not other.population.genomes[0].equals(first.genomes[0])


def test_ask_builds_one_shared_placement_per_tournament(config):
    cfg = config.model_copy(update={"tournaments_per_generation": 3})
    evo = Evolution(cfg, OPS, Evolution.initial_state(cfg, OPS))
    batches = evo.ask()
    assert len(batches) == 3
    assert all(b.n_games == 2 * cfg.population_size for b in batches)
    assert all(b.max_steps == 220 and b.world.name == "train1" for b in batches)
    assert batches[0].placement != batches[1].placement
    assert len({int(s) for b in batches for s in b.seeds}) == 3 * 2 * cfg.population_size
    again = Evolution(cfg, OPS, Evolution.initial_state(cfg, OPS)).ask()
    assert again[2].placement == batches[2].placement
    assert again[2].seeds.tolist() == batches[2].seeds.tolist()


def test_ask_returns_the_generation_its_tournaments_and_their_batches(config):
    evo = Evolution(config, OPS, Evolution.initial_state(config, OPS))
    asked = evo.ask()
    assert isinstance(asked, Asked) and asked.generation == 0
    assert len(asked.tournaments) == len(asked.batches) == len(asked) == 1
    assert asked[0] is asked.batches[0] and list(asked) == list(asked.batches)
    assert asked.batches[0].red_net.tolist() == asked.tournaments[0].red_net.tolist()


def _results(evo, asked):
    return [fake_play(evo.networks(), b.world, b.placement, b.red_net, b.green_net, b.max_steps,
                      b.seeds) for b in asked]


def test_tell_refuses_a_generation_already_told(config):
    evo = Evolution(config, OPS, Evolution.initial_state(config, OPS))
    asked = evo.ask()
    evo.tell(asked, _results(evo, asked))
    with pytest.raises(AskTellError, match="asked for generation 0, the run is at "
                                           "generation 1"):
        evo.tell(asked, _results(evo, asked))


def test_tell_refuses_what_another_evolution_asked_for(config):
    evo = Evolution(config, OPS, Evolution.initial_state(config, OPS))
    other = Evolution(config, OPS, Evolution.initial_state(config, OPS)).ask()
    with pytest.raises(AskTellError, match="asked of another Evolution"):
        evo.tell(other, _results(evo, other))
    assert evo.state.generation == 0


def test_tell_refuses_batches_that_ask_did_not_return(config):
    evo = Evolution(config, OPS, Evolution.initial_state(config, OPS))
    asked = evo.ask()
    with pytest.raises(AskTellError,
                       match=r"tell\(\) without a matching ask\(\).*not list"):
        evo.tell(list(asked), _results(evo, asked))


def test_fitness_integration_averages_several_tournaments(tmp_path, config):
    cfg = config.model_copy(update={"tournaments_per_generation": 3})
    rec = RecordingReporter()
    run(cfg, tmp_path / "r", generations=3, reporters=[rec])
    r = rec.records[-1]
    assert r.wins == pytest.approx(r.wins_total / 3)
    assert set(np.round(r.mode2_fraction * 3, 9).tolist()) <= {0.0, 1.0, 2.0, 3.0}


def test_incremental_run_moves_through_worlds_and_all_in_one_stays(tmp_path):
    inc = small_config("population4-sees", threshold=3.0)
    rec = RecordingReporter()
    run(inc, tmp_path / "inc", generations=30, reporters=[rec])
    worlds = [r.world for r in rec.records]
    assert worlds[:5] == ["train1"] * 5
    assert len(set(worlds)) >= 3
    for a, b in zip(rec.records, rec.records[1:], strict=False):
        assert (b.world_index != a.world_index) == a.world_changed
    one = small_config("population1-sees", threshold=3.0)
    rec1 = RecordingReporter()
    run(one, tmp_path / "one", generations=10, reporters=[rec1])
    assert {r.world for r in rec1.records} == {"train7"}


def test_best_genome_and_snapshots_can_be_read_back(tmp_path, config):
    rec = RecordingReporter()
    run(config, tmp_path / "r", generations=6, reporters=[rec])
    gen, best = best_genome(tmp_path / "r", genome_ops=OPS)
    assert gen == 5 and best.equals(rec.records[5].best_genome)
    gen2, best2 = best_genome(tmp_path / "r", 2, genome_ops=OPS)
    assert gen2 == 2 and best2.equals(rec.records[2].best_genome)
    snap = load_snapshot(tmp_path / "r", 5, genome_ops=OPS)
    assert all(a.equals(b) for a, b in zip(snap, rec.records[5].population.genomes,
                                           strict=True))
    with pytest.raises(RunError, match="no population snapshot"):
        load_snapshot(tmp_path / "r", 3, genome_ops=OPS)


def test_timing_is_the_only_column_left_out_of_comparisons():
    assert TIMING_COLUMNS == ("seconds",)
