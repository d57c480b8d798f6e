"""Sensing benchmark: the reference against the compiled video sensor (docs/speed.md).

:func:`bench_sensing` times both implementations on the *same* poses — ``n_games`` games
of four robots drawn by :func:`evbots.worlds.random_placement`, then moved by a random
walk (each robot turns by a random angle and drives up to ``v_max`` forward, staying put
if that would overlap a wall) — and checks that they agree on the steps both ran.
Compile time (or cache load) is measured apart from steady-state speed. The numbers are
robot-steps per second of sensing alone (all 150 inputs of every robot); ``evbots bench``
adds motion.
"""

from __future__ import annotations

import math
import time

import numpy as np

from evbots.simulation.geometry import disc_overlaps_walls
from evbots.simulation.params import SimParams
from evbots.simulation.sensors.video_compiled import sense_inputs
from evbots.simulation.sensors.video_reference import sense_inputs_reference
from evbots.simulation.sensors.wall_index import build_wall_index
from evbots.worlds.world import World

__all__ = ["bench_sensing", "random_walk_states"]


def random_walk_states(world: World, n_games: int, steps: int,
                       rng: np.random.Generator,
                       params: SimParams = SimParams()) -> tuple[np.ndarray, np.ndarray]:
    """``poses`` float64 ``(steps, n_games, 4, 3)`` and ``goals`` ``(n_games, 2, 2)``."""
    from evbots.worlds import random_placement

    placements = [random_placement(world, rng) for _ in range(n_games)]
    pose = np.stack([p.robots for p in placements])
    goals = np.stack([p.goals for p in placements])
    out = np.empty((steps,) + pose.shape)
    turn = rng.uniform(-0.5, 0.5, (steps,) + pose.shape[:2])
    speed = rng.uniform(0.0, params.v_max * params.dt, (steps,) + pose.shape[:2])
    walls, c, r = world.walls, world.cell_size, params.robot_radius
    for s in range(steps):
        out[s] = pose
        h = pose[:, :, 2] + turn[s]
        nx = pose[:, :, 0] + speed[s] * np.cos(h)
        ny = pose[:, :, 1] + speed[s] * np.sin(h)
        for g in range(n_games):
            for k in range(pose.shape[1]):
                if not disc_overlaps_walls(walls, c, nx[g, k], ny[g, k], r):
                    pose[g, k, 0], pose[g, k, 1] = nx[g, k], ny[g, k]
        pose[:, :, 2] = (h + math.pi) % (2 * math.pi) - math.pi
    return out, goals


def bench_sensing(world: World | str, n_games: int = 80, steps: int = 300, seed: int = 0,
                  reference_steps: int = 1, params: SimParams = SimParams()) -> dict:
    """Robot-steps per second of the reference and of the compiled video sensor.

    Args:
        world: a world or a world name / path (``evbots.worlds.load_world``).
        n_games: games of four robots sensed per step (80 in ``evbots bench``).
        steps: steps timed for the compiled sensor.
        seed: seed of the placements and the random walk.
        reference_steps: steps timed for the (slow) reference, the first ones of the walk.
        params: sensor parameters.

    Returns:
        ``{"world", "n_games", "robots", "steps", "threads", "index": {"rects",
        "tile_size", "build_s"}, "compile_s", "reference": {"robot_steps", "seconds",
        "cpu_seconds", "robot_steps_per_s"}, "fast": {...}, "speedup", "max_abs_diff"}``;
        ``robot_steps_per_s`` is wall-clock; ``cpu_seconds`` (all threads) helps read a
        busy machine; ``max_abs_diff`` compares the inputs of the steps both ran.
    """
    import numba

    if not isinstance(world, World):
        from evbots.worlds import load_world

        world = load_world(world)
    rng = np.random.default_rng(seed)
    n_steps = max(steps, reference_steps)
    poses, goals = random_walk_states(world, n_games, n_steps, rng, params)
    robots = poses.shape[2]

    t0 = time.perf_counter()
    index = build_wall_index(world)
    build_s = time.perf_counter() - t0

    out = np.ones((n_games, robots, 5 * params.n_groups))
    t0 = time.perf_counter()
    sense_inputs(index, poses[0], goals, params=params, out=out)
    compile_s = time.perf_counter() - t0
    sense_inputs(index, poses[0], goals, params=params, out=out)  # warm the thread pool

    fast_first = []
    t0, c0 = time.perf_counter(), time.process_time()
    for s in range(steps):
        sense_inputs(index, poses[s], goals, params=params, out=out)
        if s < reference_steps:
            fast_first.append(out.copy())
    fast_s, fast_cpu = time.perf_counter() - t0, time.process_time() - c0

    ref_out = []
    t0, c0 = time.perf_counter(), time.process_time()
    for s in range(reference_steps):
        ref_out.append(sense_inputs_reference(world, poses[s], goals, params=params))
    ref_s, ref_cpu = time.perf_counter() - t0, time.process_time() - c0
    diff = max((float(np.abs(a - b).max()) for a, b in zip(fast_first, ref_out,
                                                             strict=False)), default=0.0)

    def rate(n: int, sec: float, cpu: float) -> dict:
        rs = n * n_games * robots
        return {"robot_steps": rs, "seconds": sec, "cpu_seconds": cpu,
                "robot_steps_per_s": rs / sec if sec > 0 else float("inf")}

    fast = rate(steps, fast_s, fast_cpu)
    ref = rate(reference_steps, ref_s, ref_cpu)
    return {
        "world": world.name, "n_games": n_games, "robots": robots, "steps": steps,
        "threads": numba.get_num_threads(),
        "index": {"rects": index.n_rects, "tile_size": index.tile_size, "build_s": build_s},
        "compile_s": compile_s, "reference": ref, "fast": fast,
        "speedup": fast["robot_steps_per_s"] / ref["robot_steps_per_s"],
        "max_abs_diff": diff,
    }
