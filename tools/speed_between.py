"""Between generations without the games (docs/speed.md): ``ask`` + ``tell`` (fitness,
ranking, the 20 mutations) and packing the bred population, one-thread CPU per
generation, for ``population1``; one real generation's results are replayed for
``GENERATIONS`` generations (``python tools/speed_between.py [GENERATIONS]``, with
``PYTHONPATH=src``)."""

import sys
import time

import numpy as np

from evbots.bench import parts as bench_parts
from evbots.evolution.config import preset
from evbots.evolution.run import Evolution, genome_ops_for
from evbots.game.engine import play_games
from evbots.game.types import play_batch
from evbots.networks.packed import pack_population

generations = int(sys.argv[1]) if len(sys.argv) > 1 else 16
cfg = preset("population1-sees")
ops = genome_ops_for(cfg)
with bench_parts.one_thread():
    evo = Evolution(cfg, ops, Evolution.initial_state(cfg, ops))
    results = [play_batch(play_games, evo.state.population.genomes, b) for b in evo.ask()]
    evo = Evolution(cfg, ops, Evolution.initial_state(cfg, ops))
    acc = {"mutation": 0.0}
    evo.ops = bench_parts._TimedOps(ops, acc)
    pack_population(list(evo.state.population.genomes))
    ga, mutation, packing = [], [], []
    for g in range(generations + 1):
        m0 = acc["mutation"]
        c0 = time.process_time()
        evo.tell(evo.ask(), results)
        c1 = time.process_time()
        pack_population(list(evo.state.population.genomes))
        c2 = time.process_time()
        if g:  # the first is a warm-up
            ga.append(c1 - c0)
            mutation.append(acc["mutation"] - m0)
            packing.append(c2 - c1)
ms = lambda x: 1e3 * float(np.median(x))  # noqa: E731
print(f"GA {ms(ga):.2f} ms (mutation {ms(mutation):.2f}), packing {ms(packing):.2f}, "
      f"GA + packing {ms(np.add(ga, packing)):.2f} ms per generation (medians of "
      f"{generations})")
