"""The issue-16 criteria on a chapter-6 study (docs/results/chapter6.md): `evbots diagnose`
of population 4's chapter-6 bests of generations 50 and 450 (every seed; test3 against
kb-table, the seed-1 positions of the study's own evaluation), as eval.jsonl rows for
``sees_experiment_analyse.py``:

    chapter6_criteria.py STUDY_DIR LABEL > rows.jsonl
    sees_experiment_analyse.py rows.jsonl
"""
import json
import sys
from pathlib import Path

from evbots.evaluation.diagnose import diagnose

study, label = Path(sys.argv[1]), sys.argv[2]
for run in sorted((study / "runs" / "population4").glob("seed_*"),
                  key=lambda p: int(p.name.split("_")[1])):
    seed = int(run.name.split("_")[1])
    for generation in (50, 450):
        d = diagnose(f"{run}@{generation}", against="kb-table", world="test3", games=240,
                     seed=1)
        # "seed" is the run's; diagnose's own "seed" (the positions') becomes positions_seed
        d["positions_seed"] = d.pop("seed")
        print(json.dumps({**d, "variant": label, "seed": seed, "generation": generation}),
              flush=True)
