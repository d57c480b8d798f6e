"""Benchmark of the motion-and-collision step, reference against compiled (docs/speed.md).

A benchmark, not a test: :func:`bench_motion` times the plain reference
(:func:`~evbots.simulation.move_reference.move_games_reference`) and the compiled
parallel mover (:func:`~evbots.simulation.collisions.move_games`) on the same work —
``n_games`` games of 4 robots placed by :func:`evbots.worlds.random_placement`, moved by
the same pre-drawn uniform random commands in [−1, 1] — and reports robot-steps per
second for each, their ratio, the compile (or cache-load) time apart, and whether the two
ended in exactly the same state. A robot-step is one robot of one active game moved once.

Run it alone with ``python tools/speed_motion.py [WORLD]`` (a tool beside the others of
docs/speed.md; `evbots bench`'s ``sim`` section times sensing and motion together).
"""

from __future__ import annotations

import json
import sys
import time
from functools import partial

import numba
import numpy as np

from evbots.simulation.collisions import MoveState, move_games
from evbots.simulation.move_reference import move_games_reference
from evbots.simulation.params import SimParams
from evbots.worlds import World, load_world, random_placement

__all__ = ["bench_motion"]


def _scene(world: World, n_games: int,
           rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    placements = [random_placement(world, rng) for _ in range(n_games)]
    poses = np.ascontiguousarray([p.robots for p in placements], dtype=np.float64)
    goals = np.ascontiguousarray([p.goals for p in placements], dtype=np.float64)
    return poses, goals


def _run(mover, world: World, poses: np.ndarray, goals: np.ndarray, commands: np.ndarray,
         model: str, params: SimParams) -> tuple[float, int, np.ndarray, MoveState,
                                                 np.ndarray]:
    """Run all steps from a copy of the start state; (seconds, robot-steps, end state)."""
    poses = poses.copy()
    state = MoveState.new(poses.shape[0])
    active = np.ones(poses.shape[0], dtype=np.bool_)
    robot_steps = 0
    t0 = time.perf_counter()
    for step in range(commands.shape[0]):
        robot_steps += int(active.sum()) * poses.shape[1]
        mover(world.walls, world.cell_size, poses, goals, commands[step], active,
              *state.arrays(), model=model, params=params)
    return time.perf_counter() - t0, robot_steps, poses, state, active


def _best_run(mover, world: World, poses: np.ndarray, goals: np.ndarray,
              commands: np.ndarray, model: str, params: SimParams, min_repeats: int,
              min_seconds: float) -> tuple:
    """Best of repeated runs: at least ``min_repeats`` and until ``min_seconds`` spent."""
    best: tuple[float, int, np.ndarray, MoveState, np.ndarray] | None = None
    spent, repeats = 0.0, 0
    while repeats < min_repeats or (spent < min_seconds and repeats < 1000):
        run = _run(mover, world, poses, goals, commands, model, params)
        spent += run[0]
        repeats += 1
        if best is None or run[0] < best[0]:
            best = run
    assert best is not None  # the loop ran (min_repeats or min_seconds above 0)
    return (*best, repeats)


def bench_motion(world: World | str, n_games: int = 80, steps: int = 40, seed: int = 0,
                 model: str = "nelson2003", fast_repeats: int = 5,
                 min_fast_s: float = 0.3, params: SimParams | None = None) -> dict:
    """Robot-steps per second of the reference and the compiled mover on the same work.

    Args:
        world: a :class:`~evbots.worlds.World` or a built-in world's name.
        n_games: games of 4 robots (80 = the paper's tournament batch).
        steps: control steps, each with fresh uniform random commands in [−1, 1].
        seed: seeds the placements and the commands.
        model: motion model name.
        fast_repeats, min_fast_s: the compiled run is repeated from the same start at
            least ``fast_repeats`` times and until ``min_fast_s`` seconds were spent, and
            its best time kept (one run takes milliseconds and the machine is shared).

    Returns:
        ``{"world", "n_games", "steps", "model", "threads",
        "reference": {"robot_steps_per_s", "seconds", "robot_steps"},
        "fast": {"robot_steps_per_s", "seconds", "robot_steps"}, "fast_serial": {...},
        "speedup", "compile_s", "agree", "fast_repeats"}``; ``compile_s`` is the first compiled call
        (compilation or loading from numba's disk cache), excluded from ``fast``;
        ``fast`` is the parallel mover (``prange`` over games), ``fast_serial`` the same
        on one thread (on a loaded machine a parallel region per step can stall while a
        thread waits for a core; the serial figure shows the work itself).
    """
    params = SimParams() if params is None else params
    if isinstance(world, str):
        world = load_world(world)
    if n_games < 1 or steps < 1 or fast_repeats < 1:
        raise ValueError("n_games, steps and fast_repeats must be ≥ 1")
    rng = np.random.default_rng(seed)
    poses, goals = _scene(world, n_games, rng)
    commands = rng.uniform(-1.0, 1.0, (steps, n_games, poses.shape[1], 2))

    t0 = time.perf_counter()
    _run(move_games, world, poses[:1], goals[:1], commands[:1, :1], model, params)
    compile_s = time.perf_counter() - t0

    ref_s, ref_n, ref_poses, ref_state, ref_active = _run(
        move_games_reference, world, poses, goals, commands, model, params)
    fast_s, fast_n, fast_poses, fast_state, fast_active, repeats = _best_run(
        move_games, world, poses, goals, commands, model, params, fast_repeats, min_fast_s)
    serial = _best_run(partial(move_games, parallel=False), world, poses, goals, commands,
                       model, params, fast_repeats, min_fast_s)
    agree = (np.array_equal(ref_poses, fast_poses) and np.array_equal(serial[2], fast_poses)
             and np.array_equal(ref_active, fast_active)
             and all(np.array_equal(a, b)
                     for a, b in zip(ref_state.arrays(), fast_state.arrays(), strict=True)))
    ref_rate = ref_n / ref_s
    fast_rate = fast_n / fast_s
    return {
        "world": world.name,
        "n_games": n_games,
        "steps": steps,
        "model": model,
        "threads": numba.get_num_threads(),
        "reference": {"robot_steps_per_s": ref_rate, "seconds": ref_s, "robot_steps": ref_n},
        "fast": {"robot_steps_per_s": fast_rate, "seconds": fast_s, "robot_steps": fast_n},
        "fast_serial": {"robot_steps_per_s": serial[1] / serial[0], "seconds": serial[0],
                        "robot_steps": serial[1]},
        "speedup": fast_rate / ref_rate,
        "compile_s": compile_s,
        "agree": bool(agree),
        "fast_repeats": repeats,
    }


if __name__ == "__main__":
    print(json.dumps(bench_motion(sys.argv[1] if len(sys.argv) > 1 else "train7"), indent=2))
