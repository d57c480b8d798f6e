"""A run with ``network.inputs = "nearness"`` (docs/networks.md, "Nearness inputs") plays
networks with nearness inputs through the real engine: every saved population, the best
genomes and the checkpoint hold them, the stall input stays a plain input, and a resumed
run equals the uninterrupted one."""

from __future__ import annotations

import numpy as np

from evbots.evolution import evolve
from evbots.evolution.checkpoint import CHECKPOINT_NAME, read_checkpoint
from evbots.evolution.config import preset
from evbots.evolution.run import genome_ops_for, resume
from evbots.game.engine import play_games
from evbots.networks.files import load_population
from evbots.networks.genome import INPUT, NEARNESS


def _config(generations: int):
    cfg = preset("population4")
    return cfg.model_copy(update={
        "population_size": 4, "generations": generations, "max_steps": 25, "seed": 5,
        "snapshot_interval": 2,
        "network": cfg.network.model_copy(update={"inputs": "nearness"})})


def test_a_nearness_run_keeps_its_input_units_and_resumes_to_the_same_run(tmp_path):
    cfg = _config(4)
    assert cfg.task == "ctf-stall"
    evolve(cfg, tmp_path / "full", play_games, quiet=True)
    for snap in sorted((tmp_path / "full" / "populations").iterdir()):
        for net in load_population(snap):
            assert (net.types[:150] == NEARNESS).all() and net.types[150] == INPUT
    state = read_checkpoint(tmp_path / "full", genome_ops_for(cfg))
    assert state is not None
    assert all((g.types[:150] == NEARNESS).all() for g in state.population.genomes)
    evolve(cfg, tmp_path / "split", play_games, generations=2, quiet=True)
    resume(tmp_path / "split", play_games, 4, quiet=True)
    assert (tmp_path / "full" / CHECKPOINT_NAME).read_bytes() == \
        (tmp_path / "split" / CHECKPOINT_NAME).read_bytes()
    # and the distance run from the same seeds plays other games
    plain = cfg.model_copy(update={"network": preset("population4").network})
    evolve(plain, tmp_path / "plain", play_games, quiet=True)
    assert (tmp_path / "plain" / CHECKPOINT_NAME).read_bytes() != \
        (tmp_path / "full" / CHECKPOINT_NAME).read_bytes()
    first = load_population(tmp_path / "plain" / "populations" / "gen_0000.bin")
    near = load_population(tmp_path / "full" / "populations" / "gen_0000.bin")
    assert all(np.array_equal(a.weights, b.weights) for a, b in zip(first, near, strict=True))
