"""Sensing alone (docs/speed.md): ``sense_inputs_batch_serial`` over the poses of 80 games
x 220 steps of random wheel commands in ``train7``, one thread; microseconds per
robot-step (minimum of 5) and the SHA-256 of every robot-step's 150 inputs
(``python tools/speed_sensing.py``, with ``PYTHONPATH=src``)."""

import hashlib
import time

import numpy as np

from evbots.simulation.collisions import move_games_kernel
from evbots.simulation.params import SimParams
from evbots.simulation.sensors.video_compiled import sense_inputs_batch_serial, video_consts
from evbots.simulation.sensors.wall_index import build_wall_index
from evbots.worlds import load_world
from evbots.worlds.placement import random_placement

GAMES, STEPS = 80, 220
world = load_world("train7")
params = SimParams()
rng = np.random.default_rng(0)
placements = [random_placement(world, rng) for _ in range(GAMES)]
poses = np.stack([p.robots for p in placements]).copy()
goals = np.stack([p.goals for p in placements]).copy()
commands = np.random.default_rng(1).uniform(-1.0, 1.0, (STEPS, GAMES, 4, 2))
active = np.ones(GAMES, dtype=np.bool_)
blocked = np.zeros((GAMES, 4), dtype=np.bool_)
blocked_run = np.zeros((GAMES, 4), dtype=np.int32)
immobilised = np.zeros((GAMES, 4), dtype=np.bool_)
winner = np.full(GAMES, -1, dtype=np.int32)
trail = []
for t in range(STEPS):
    trail.append(poses.copy())
    move_games_kernel(world.walls, float(world.cell_size), poses, goals,
                      np.ascontiguousarray(commands[t]), active, blocked, blocked_run,
                      immobilised, winner, 0, params.robot_radius, params.goal_radius,
                      params.wheel_base, params.v_max, params.dt, params.immobilised_steps)
    active[:] = True  # games that were won keep running: the same work every step
    winner[:] = -1
args = build_wall_index(world).kernel_args()
consts = video_consts(params)
out = np.zeros((GAMES, 4, 5 * params.n_groups))
digest = hashlib.sha256()
for p in trail:
    sense_inputs_batch_serial(*args, p, goals, active, *consts, out)
    digest.update(out.tobytes())
times = []
for _ in range(5):
    c0 = time.process_time()
    for p in trail:
        sense_inputs_batch_serial(*args, p, goals, active, *consts, out)
    times.append(time.process_time() - c0)
per = 1e6 / (STEPS * GAMES * 4)
print(f"sensing {min(times) * per:.3f} us per robot-step (minimum of 5, median "
      f"{float(np.median(times)) * per:.3f}); inputs sha256 {digest.hexdigest()[:16]}")
