"""How the teams drive: speed, moving share, turning and straightness, an evolved best
against ``kb`` (issue 23; docs/results/evolution-that-sees.md, "How the bests drive").

    PYTHONPATH=src python docs/results/sees-scripts/gait.py TASK CTRL [CTRL ...]

Each controller plays ``kb`` in test3: the 240 evaluation games of the studies (evaluation
seed 7, 120 positions played twice with the colours swapped, 400 steps), recorded, in task
TASK. For each robot, over its first ``WINDOW`` (100) steps or the game if shorter:
``speed`` the distance its centre moved per step (inches), ``moving`` the share of steps
in which it moved more than 0.05 in, ``turn_rad`` its mean absolute heading change per
step (radians), ``straight10`` the median, over the 10-step windows in which it moved more
than 1 in, of net displacement / distance moved (1.0: a straight line; less: a zig-zag, an
arc or a loop); from its wheel commands (clipped to [-1, 1]) over the game's steps in the
window, ``one_way`` the share of its turning steps (|right - left| / 2 > 0.1) that turn in
the direction it turned most (0.5: both ways alike; 1.0: one way only) and ``left`` the
share of them turning left (right wheel faster). One JSON line per controller with the
medians over robots of each, for the controller's team and (suffix ``_kb``) for ``kb``'s.
"""

import json
import sys

import numpy as np

from evbots.evaluation.search import recorded_chunks
from evbots.evaluation.tournament import evaluation_games, resolve
from evbots.game.types import GameOptions
from evbots.tasks import get_task
from evbots.worlds import load_world

WORLD, SEED, PAIRS, STEPS, WINDOW = "test3", 7, 120, 400, 100


def robot_gait(poses: np.ndarray, commands: np.ndarray) -> tuple[float, ...]:
    """``(speed, moving, turn_rad, straight10, one_way, left)`` of one robot's poses
    ``(n + 1, 3)`` and commands ``(n, 2)``."""
    n = poses.shape[0] - 1
    c = np.clip(commands, -1.0, 1.0)
    turn = (c[:, 1] - c[:, 0]) / 2
    turning = turn[np.abs(turn) > 0.1]
    left = float(np.mean(turning > 0)) if turning.size else float("nan")
    d = np.hypot(np.diff(poses[:, 0]), np.diff(poses[:, 1]))
    dh = np.abs((np.diff(poses[:, 2]) + np.pi) % (2 * np.pi) - np.pi)
    straight = [np.hypot(*(poses[t + 10, :2] - poses[t, :2])) / d[t:t + 10].sum()
                for t in range(0, n - 10, 10) if d[t:t + 10].sum() > 1.0]
    return (float(d.sum() / max(n, 1)), float(np.mean(d > 0.05)), float(np.mean(dh)),
            float(np.median(straight)) if straight else float("nan"), max(left, 1 - left),
            left)


def gait(task: str, spec: str) -> dict:
    n_in = get_task(task).n_inputs()
    focal, _ = resolve(spec, n_inputs=n_in)
    kb, _ = resolve("kb", n_inputs=n_in)
    world = load_world(WORLD)
    robots, goals, seeds, focal_team = evaluation_games(world, WORLD, PAIRS, SEED)
    rows: dict[int, list] = {0: [], 1: []}  # 0: CTRL's team, 1: kb's
    for a, b, out in recorded_chunks(world, robots, goals, seeds, focal_team, [focal, kb],
                                     STEPS, GameOptions(task=task), record_inputs=False):
        for i, g in enumerate(range(a, b)):
            n = min(WINDOW, int(out.results.steps[i]))
            for k in range(out.record.poses.shape[2]):
                side = 0 if k % 2 == focal_team[g] else 1
                rows[side].append(robot_gait(out.record.poses[i, :n + 1, k],
                                             out.record.commands[i, :n, k]))
    row: dict = {"run": spec, "task": task}
    for side, suffix in ((0, ""), (1, "_kb")):
        m = np.array(rows[side])
        for j, name in enumerate(("speed", "moving", "turn_rad", "straight10", "one_way",
                                  "left")):
            row[name + suffix] = round(float(np.nanmedian(m[:, j])), 3)
    return row


def main(argv: list[str]) -> int:
    if len(argv) < 2:
        print("usage: gait.py TASK CTRL [CTRL ...]", file=sys.stderr)
        return 2
    for spec in argv[1:]:
        print(json.dumps(gait(argv[0], spec)), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
