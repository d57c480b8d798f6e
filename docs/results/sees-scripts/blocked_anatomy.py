"""What the evolved bests are blocked against (docs/diagnostics.md#blocked-by; issue 23).

    PYTHONPATH=src python docs/results/sees-scripts/blocked_anatomy.py OUT_STEM RUN [RUN ...]

Each RUN (a study's ``runs/CONDITION/seed_S``) plays its generation-450 chapter-6 best
(``RUN@450``, ``RUN/best/best_0450.evb``) against ``kb`` in test3: 240 games from
evaluation seed 7, the games of the studies' evaluations
(:func:`evbots.evaluation.search.search_diagnostics`, pairs 120, 400 steps). Writes
OUT_STEM.jsonl (one row per run: its search_diagnostics record) and OUT_STEM.md (the
tables), and draws OUT_STEM.png: the red game (CTRL red) of the first RUN with the most
blocked robot-steps of the evolved team, replayed (same start, same game seed).
"""

import json
import sys
from pathlib import Path

import numpy as np

from evbots.evaluation.controller_spec import parse_controller
from evbots.evaluation.search import search_diagnostics
from evbots.evaluation.tournament import evaluation_placements, evaluation_seeds
from evbots.game.engine import play_matches
from evbots.game.single import play_one
from evbots.worlds import Placement, load_world

WORLD, SEED, PAIRS, STEPS, GEN = "test3", 7, 120, 400, 450
COLS = ("wall", "teammate", "opponent", "goal", "unexplained", "searching", "homing")


def label(run: str) -> str:
    parts = Path(run).parts
    return f"{parts[-4].removeprefix('sees-')}/{parts[-2]}/{parts[-1].removeprefix('seed_')}"


def row(name: str, d: dict, side: str) -> str:
    share = d[f"{side}_search"]["blocked_share"]
    b = d[f"{side}_blocked_by"]
    homing_rate = b["homing"] / b["homing_time"] if b["homing_time"] else float("nan")
    search_rate = b["searching"] / (1 - b["homing_time"]) if b["homing_time"] < 1 else 0.0
    cells = [f"{share:.3f}"] + [f"{b[c]:.3f}" for c in COLS] + [
        f"{b['homing_time']:.2f}", f"{search_rate:.3f}", f"{homing_rate:.3f}",
        f"{b['streak_median']:g}", f"{b['step_streak_median']:g}"]
    return f"| {name} | {d['wins']}/{d['losses']}/{d['draws']} | " + " | ".join(cells) + " |"


def most_blocked_red_game(ctrl, w) -> int:
    """Index of the evaluation game with CTRL red (even) whose red robots were blocked most."""
    robots, goals = evaluation_placements(w, PAIRS, SEED)
    seeds = evaluation_seeds(WORLD, 2 * PAIRS, SEED)[::2]
    out = play_matches(w, robots, goals, [ctrl, parse_controller("kb").resolve()],
                       np.zeros(PAIRS, dtype=np.int64), np.ones(PAIRS, dtype=np.int64), STEPS,
                       seeds, record=True)
    return 2 * int(out.record.blocked[:, :, 0::2].sum(axis=(1, 2)).argmax())


def main(stem: Path, runs: list[str]) -> None:
    head = ("| run | W/L/D (evolved) | blocked | wall | teammate | opponent | goal | unexplained "
            "| searching "
            "| homing | homing time | rate searching | rate homing | streak median "
            "| step streak median |")
    rule = "|" + " --- |" * 15
    mine, kb, rows = [head, rule], [head, rule], []
    for run in runs:
        d = search_diagnostics(f"{run}@{GEN}", "kb", world=WORLD, pairs=PAIRS, seed=SEED,
                               max_steps=STEPS)
        d["run"] = run
        rows.append(d)
        mine.append(row(label(run), d, "controller"))
        kb.append(row(f"kb vs {label(run)}", d, "against"))
        print(mine[-1], flush=True)
    stem.with_suffix(".jsonl").write_text("".join(json.dumps(r) + "\n" for r in rows))
    text = ["# What the evolved bests are blocked against (issue 23)", "",
            "Made by (from the repository root, about a minute on 2 cores):", "", "```sh",
            "PYTHONPATH=src python docs/results/sees-scripts/blocked_anatomy.py \\",
            f"    {stem} \\", "    " + " ".join(runs), "```", "",
            f"JSON rows: [{stem.name}.jsonl]({stem.name}.jsonl) (`search_diagnostics` "
            "records). Columns: docs/diagnostics.md, \"Blocked by\"; shares of the team's "
            "robot-steps; *rate searching / homing*: blocked share within each phase.", "",
            "### Evolved bests (generation 450) against kb, test3, 240 games, seed 7", "",
            *mine, "", "### kb in the same games", "", *kb, ""]
    w = load_world(WORLD)
    ctrl = parse_controller(f"{runs[0]}@{GEN}").resolve()
    g = most_blocked_red_game(ctrl, w)
    robots, goals = evaluation_placements(w, PAIRS, SEED)
    game_seed = int(evaluation_seeds(WORLD, 2 * PAIRS, SEED)[g])
    game = play_one(w, ctrl, parse_controller("kb").resolve(), seed=SEED, max_steps=STEPS,
                    placement=Placement(robots[g // 2], goals[g // 2]), game_seed=game_seed)
    from evbots.figures.game import draw_game

    draw_game(game, stem.with_suffix(".png"), title=f"{label(runs[0])} (red) vs kb, "
              f"{WORLD} evaluation game {g} (seed {SEED})")
    blocked = game.record.blocked[0]
    text.append(f"Drawn: {stem.with_suffix('.png').name}, evaluation game {g}: "
                f"{game.steps} steps, winner {game.winner}, red robots blocked "
                f"{blocked[:, 0::2].sum(axis=0).tolist()} steps, green "
                f"{blocked[:, 1::2].sum(axis=0).tolist()}.")
    stem.with_suffix(".md").write_text("\n".join(text) + "\n")


if __name__ == "__main__":
    if len(sys.argv) < 3:
        print("usage: blocked_anatomy.py OUT_STEM RUN [RUN ...]", file=sys.stderr)
        sys.exit(2)
    for run in sys.argv[2:]:
        if not (Path(run) / "best" / f"best_{GEN:04d}.evb").is_file():
            print(f"{run}: no best/best_{GEN:04d}.evb (run `evbots best` first)",
                  file=sys.stderr)
            sys.exit(2)
    main(Path(sys.argv[1]), sys.argv[2:])
