"""How much better than its chosen best is a population against ``kb``? (issue 23's diagnostic;
docs/results/evolution-that-sees.md, "The population's ceiling").

For one run and generation: every individual of the population snapshot plays ``kb`` in
``test3``, 240 games from the seed-7 positions (the tuning positions; chapter 6 uses seed 1),
and the best of 6.1 (30 intra-population tournaments, :func:`evbots.evaluation.best.
select_best`) is found as the study found it. The individual with most wins against ``kb``
is a maximum over the population, biased upward by chance; it and the chosen best play a
second set of 240 games from the seed-13 positions, which chose nothing, so their wins there
are an unbiased comparison. Prints one JSON object per run.

    PYTHONPATH=src python tools/population_ceiling.py GEN RUN [RUN ...]
"""

import json
import sys

import numpy as np
from scipy.stats import spearmanr

from evbots.controllers import get_controller
from evbots.evaluation.best import population_at, select_best
from evbots.evaluation.stats import WIN
from evbots.evaluation.tournament import play_focal
from evbots.worlds import load_world

TUNE_SEED, CHECK_SEED = 7, 13


def ceiling(run: str, generation: int) -> dict:
    _, population = population_at(run, generation)
    world, kb = load_world("test3"), get_controller("kb")
    tune = (play_focal(population, kb, world, "test3", 120, TUNE_SEED) == WIN).sum(axis=1)
    chosen = select_best(population)
    top = int(np.argmax(tune))
    check = (play_focal([population[chosen.index], population[top]], kb, world, "test3", 120,
                        CHECK_SEED) == WIN).sum(axis=1)
    rho = spearmanr(chosen.wins, tune).statistic
    return {"run": run, "generation": generation, "size": len(population),
            "chosen": chosen.index, "chosen_kb_wins": int(tune[chosen.index]),
            "top": top, "top_kb_wins": int(tune[top]),
            "median_kb_wins": float(np.median(tune)),
            "chosen_check_wins": int(check[0]), "top_check_wins": int(check[1]),
            "spearman_inpop_vs_kb": round(float(rho), 3),
            "kb_wins": tune.tolist()}


if __name__ == "__main__":
    gen = int(sys.argv[1])
    for r in sys.argv[2:]:
        print(json.dumps(ceiling(r, gen)), flush=True)
