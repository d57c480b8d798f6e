"""How far, around the walls, the teams travel from where they start: an evolved best
against ``kb`` (issue 23; docs/results/evolution-that-sees.md, "How far the teams travel").

    PYTHONPATH=src python docs/results/sees-scripts/travel.py TASK CTRL [CTRL ...]

Each controller plays ``kb`` in test3: the 240 evaluation games of the studies (evaluation
seed 7, 120 positions played twice with the colours swapped, 400 steps), recorded, in
task TASK (``ctf`` or ``ctf-stall``). For each game and team, over the first ``WINDOW``
(100) steps or the game if shorter: ``path`` the largest path distance around the walls
(:mod:`evbots.worlds.paths`) of a robot of the team from its own start, ``line`` the
largest straight-line distance (mode 1's d of eq 5.3 before it saturates); one JSON line
per controller with the medians over games of each, for the controller's team and for
``kb``'s, and the share of games in which the team's robots got 60 in or more from their
starts by path (out of a room of test3, about). And whether the team looks where it goes:
``turn`` the first step at which a robot of the team would see the opponent goal if it
turned on the spot to face it (in range, no wall or robot between:
:func:`evbots.simulation.sight.opponent_goal_seen` with ``turning``), ``sight`` the first
step at which one saw it (its inputs, :func:`evbots.evaluation.search.first_sight`);
``missed`` counts the games in which the goal lay in reach of a turn but the team never
saw it, ``turn_to_sight_median`` the median steps from ``turn`` to ``sight`` where both
happen.
"""

import json
import sys

import numpy as np

from evbots.evaluation.search import OPPONENT_GOAL, first_sight, recorded_chunks
from evbots.evaluation.tournament import evaluation_games, resolve
from evbots.game.types import GameOptions
from evbots.simulation.params import SimParams
from evbots.simulation.sensors.video_compiled import sense_inputs
from evbots.tasks import get_task
from evbots.worlds import load_world
from evbots.worlds.paths import path_distances

WORLD, SEED, PAIRS, STEPS, WINDOW, FAR = "test3", 7, 120, 400, 100, 60.0


def turn_sight(world, poses: np.ndarray, goals: np.ndarray, steps: int) -> np.ndarray:
    """bool ``(steps, 4)``: robot k, turned on the spot to face the opponent goal, would
    see it at the start of step t (the poses before it)."""
    faced = poses[:steps].copy()
    opp = goals[1 - np.arange(faced.shape[1]) % 2]  # (4, 2): each robot's opponent goal
    faced[..., 2] = np.arctan2(opp[None, :, 1] - faced[..., 1], opp[None, :, 0] - faced[..., 0])
    params = SimParams()
    inputs = sense_inputs(world, faced, np.repeat(goals[None], steps, axis=0), params=params)
    return ~np.all(inputs[..., 4 * params.n_groups:] == 1.0, axis=2)


def travel(task: str, spec: str) -> dict:
    n_in = get_task(task).n_inputs()
    focal, _ = resolve(spec, n_inputs=n_in)
    kb, _ = resolve("kb", n_inputs=n_in)
    world = load_world(WORLD)
    c = world.cell_size
    robots, goals, seeds, focal_team = evaluation_games(world, WORLD, PAIRS, SEED)
    path = np.zeros((2 * PAIRS, 2))  # (CTRL's team, kb's team)
    line = np.zeros((2 * PAIRS, 2))
    turn = np.full((2 * PAIRS, 2), -1)
    sight = np.full((2 * PAIRS, 2), -1)
    for a, b, out in recorded_chunks(world, robots, goals, seeds, focal_team, [focal, kb],
                                     STEPS, GameOptions(task=task)):
        seen = first_sight(out.record.inputs[..., :OPPONENT_GOAL.stop], out.results.steps)
        for i, g in enumerate(range(a, b)):
            f = focal_team[g]
            sight[g] = seen[i, f], seen[i, 1 - f]
            n = int(out.results.steps[i])
            could = turn_sight(world, out.record.poses[i], out.record.goals[i], n)
            for side, team in ((0, f), (1, 1 - f)):
                hit = could[:, team::2].any(axis=1)
                turn[g, side] = int(hit.argmax()) if hit.any() else -1
            t_end = min(WINDOW, int(out.results.steps[i])) + 1
            poses = out.record.poses[i, :t_end]
            for k in range(poses.shape[1]):
                side = 0 if k % 2 == focal_team[g] else 1
                x0, y0 = poses[0, k, :2]
                d = path_distances(world, x0, y0)
                jj = np.clip((poses[:, k, 1] / c).astype(int), 0, d.shape[0] - 1)
                ii = np.clip((poses[:, k, 0] / c).astype(int), 0, d.shape[1] - 1)
                reach = d[jj, ii]
                reach = reach[np.isfinite(reach)]  # a pose on a cell pressed to a wall: none
                if reach.size:
                    path[g, side] = max(path[g, side], float(reach.max()))
                line[g, side] = max(line[g, side], float(np.max(np.hypot(
                    poses[:, k, 0] - x0, poses[:, k, 1] - y0))))
    both = (turn >= 0) & (sight >= 0)
    gap = sight - turn
    return {"run": spec, "task": task,
            "missed": int(((turn[:, 0] >= 0) & (sight[:, 0] < 0)).sum()),
            "missed_kb": int(((turn[:, 1] >= 0) & (sight[:, 1] < 0)).sum()),
            "turn_ever": int((turn[:, 0] >= 0).sum()),
            "turn_ever_kb": int((turn[:, 1] >= 0).sum()),
            "turn_to_sight_median": float(np.median(gap[both[:, 0], 0])),
            "turn_to_sight_median_kb": float(np.median(gap[both[:, 1], 1])),
            "path_median": float(np.median(path[:, 0])),
            "path_median_kb": float(np.median(path[:, 1])),
            "line_median": float(np.median(line[:, 0])),
            "line_median_kb": float(np.median(line[:, 1])),
            "far_share": float(np.mean(path[:, 0] >= FAR)),
            "far_share_kb": float(np.mean(path[:, 1] >= FAR))}


def main(argv: list[str]) -> int:
    if len(argv) < 2:
        print("usage: travel.py TASK CTRL [CTRL ...]", file=sys.stderr)
        return 2
    for spec in argv[1:]:
        print(json.dumps(travel(argv[0], spec)), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
