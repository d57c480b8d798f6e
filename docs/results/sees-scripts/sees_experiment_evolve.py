"""Evolve the issue-16 variants: population 4, 450 generations, 5 seeds each (run seeds
101..105; the initial population seed equals the run seed, shared by all variants).

Usage: ``sees_experiment_evolve.py DIR [VARIANT ...]`` (default: the round-1 variants)."""
import multiprocessing
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

VARIANTS = {
    "nelson2003": {},
    "bounded": {"network": {"output_unit": "bounded"}},
    "bounded-sparse": {"network": {"output_unit": "bounded"}, "mutation": {"weight_p": 0.02}},
    "bounded-sparse-unseen": {"network": {"output_unit": "bounded"},
                              "mutation": {"weight_p": 0.02}, "placement": "goal_unseen"},
    "graded-sparse": {"fitness": {"out_of_range": "graded"}, "mutation": {"weight_p": 0.02}},
    # round 2 (docs/results/evolution-that-sees.md): over bounded, against collisions
    "bounded-blocked": {"network": {"output_unit": "bounded"},
                        "fitness": {"stuck": "blocked_share"}},
    "bounded-pernet": {"network": {"output_unit": "bounded"},
                       "mutation": {"weight_reading": "per_network"}},
    "bounded-blocked-ties": {"network": {"output_unit": "bounded"},
                             "fitness": {"stuck": "blocked_share", "ties": "mode1"}},
    "bounded-protect": {"network": {"output_unit": "bounded"},
                        "mutation": {"protect_inactive": True}},
    "bounded-integrate3": {"network": {"output_unit": "bounded"},
                           "tournaments_per_generation": 3},
}
ROUND1 = ["nelson2003", "bounded", "bounded-sparse", "bounded-sparse-unseen", "graded-sparse"]
SEEDS = [101, 102, 103, 104, 105]


def variant_config(name, seed):
    """The configuration of variant ``name`` with run seed ``seed``."""
    from evbots.evolution.config import config_from_dict

    # the variants are stated over Table 5.2's literal reading (population4-nelson2003),
    # the default when round 1 ran, so they mean the same whatever today's default is
    return config_from_dict({"preset": "population4-nelson2003", "name": name, "seed": seed,
                             "initial_population_seed": seed, "generations": 450,
                             **VARIANTS[name]}, "variant")


def one(args):
    import numba
    numba.set_num_threads(1)
    from evbots.evolution.run import evolve, resume
    from evbots.game.engine import play_games
    name, seed, out = args
    d = Path(out)
    t0 = time.time()
    if (d / "checkpoint.bin").exists():
        resume(d, play_games, quiet=True)
    else:
        evolve(variant_config(name, seed), d, play_games, quiet=True)
    return name, seed, time.time() - t0


if __name__ == "__main__":
    # usage: sees_experiment_evolve.py DIR [VARIANT ...]  (default: the round-1 variants)
    root = Path(sys.argv[1])
    names = sys.argv[2:] or ROUND1
    jobs = [(v, s, str(root / "runs" / v / f"seed_{s}")) for s in SEEDS for v in names]
    with ProcessPoolExecutor(2, mp_context=multiprocessing.get_context("spawn")) as pool:
        for name, seed, sec in pool.map(one, jobs):
            print(f"{time.strftime('%H:%M:%S')} {name} seed {seed}: {sec:.0f} s", flush=True)
