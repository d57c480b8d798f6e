"""Evaluate the issue-16 variant runs: the chapter-6 best (30 tournaments in test3) of
generations 50 and 450 of every run, diagnosed in 240 test3 games against kb-table from
seed-7 positions (not the chapter-6 seed-1 ones). One JSON line per (run, generation)."""
import json
import multiprocessing
import sys
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path


def one(args):
    import numba
    numba.set_num_threads(1)
    from evbots.evaluation.best import best_of_run
    from evbots.evaluation.diagnose import diagnose
    from evbots.networks.files import save_networks
    run, gen = args
    run = Path(run)
    g, genome, sel = best_of_run(run, gen, tournaments=30)
    (run / "best").mkdir(exist_ok=True)
    save_networks(run / "best" / f"best_{g:04d}.evb", [genome])
    d = diagnose(genome, against="kb-table", world="test3", games=240, seed=7)
    return {"variant": run.parent.name, "seed": int(run.name.split("_")[1]), "generation": g,
            "best_index": int(sel.index), "best_wins": int(sel.wins[sel.index]),
            **{k: d[k] for k in ("out_of_range_share", "max_abs_command", "blocked_share",
                                 "sensor_dependence")},
            "sighted": d["sighted"], "blind": d["blind"]}


if __name__ == "__main__":
    root = Path(sys.argv[1])
    out = root / "eval.jsonl"
    done = set()
    if out.exists():
        for line in out.read_text().splitlines():
            r = json.loads(line)
            done.add((r["variant"], r["seed"], r["generation"]))
    from evbots.studies.layout import checkpoint_generation

    # only finished runs (so this can run while others still evolve)
    finished = [r for r in sorted(root.glob("runs/*/seed_*")) if checkpoint_generation(r) >= 450]
    jobs = [(str(run), gen) for run in finished for gen in (450, 50)
            if (run.parent.name, int(run.name.split("_")[1]), gen) not in done]
    with ProcessPoolExecutor(2, mp_context=multiprocessing.get_context("spawn")) as pool, \
            out.open("a") as f:
        for r in pool.map(one, jobs):
            f.write(json.dumps(r) + "\n")
            f.flush()
            print(r["variant"], r["seed"], r["generation"], r["sighted"]["wins"],
                  r["sensor_dependence"], flush=True)
