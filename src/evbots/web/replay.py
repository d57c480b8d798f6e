"""Replays: one game played by the engine, recorded step by step for the canvas (5.6).

A replay is the game :func:`evbots.game.engine.play_matches` plays from the placement
drawn from ``seed`` (the game's seed too, as ``evbots play``), with ``record=True`` and
``record_inputs=True``: every robot's pose before step 1 and after every step, its raw
wheel commands and its 150 team-view inputs (4.2, 4.4) at every step (154 in the sound
task: the four sound inputs after the video's, docs/tasks.md).

A replay plays a task (``ctf`` unless asked): a task other than ``ctf`` is played with
its game options and named in the JSON (``"task"``; a sound replay also gives
``"sound_rings"``, the radii of the rings the canvas draws round each goal, as the figures
do; every one gives ``"extra_inputs"``, the layout of the inputs after the 150 video ones
that the strip and the robot's eye draw, and a forage replay ``"food_radius"``; a flocking
replay (dissertation 7.3.3) gives ``"robots_per_team"`` (its ``poses``, ``commands`` and
``inputs`` carry all ``2 R`` robots in the move order red0, green0, red1, green1, ...),
``"gather_radius"`` (the end condition the canvas draws round each team's centroid) and
``"no_goals": true`` with ``"goals": []``, as its games have none: :func:`task_json`); a
Capture the Flag replay is the game and the JSON it always was.

Games are deterministic, so a replay is computed once (:func:`replay_json`, in the
server's replay pool) and its JSON kept in a bounded least-recently-used cache
(:class:`ReplayCache`); a run's "current best" is pinned to its generation before the
cache is asked, so the cache never serves an outdated game.
"""

from __future__ import annotations

import json
import os
import threading
from collections import OrderedDict
from typing import Any

import numpy as np

from evbots.controllers import CONTROLLERS
from evbots.game.types import GameOptions
from evbots.simulation.params import SimParams
from evbots.simulation.sensors.fan import fan_angles
from evbots.tasks import DEFAULT_TASK, get_task
from evbots.tasks.sound_model import ring_radii
from evbots.web.players import BadRequest
from evbots.web.runs import excerpt
from evbots.worlds import BUILTIN_WORLDS, World, load_world, random_placement

__all__ = ["CACHE_BYTES", "MAX_STEPS_LIMIT", "SOUND_LABELS", "TRAIL_LABELS", "ReplayCache",
           "check_world", "encode_json", "extra_inputs_json", "goals_json", "play_replay",
           "replay_json", "task_json", "task_options", "warm_worker", "world_json"]

#: Longest game a browser may ask for (steps); 400 is the evaluation limit (Fig 5.8).
MAX_STEPS_LIMIT = 2000


def check_world(name: str) -> World:
    """A built-in world by name (a request never names a file)."""
    if name not in BUILTIN_WORLDS:
        raise BadRequest(f"world: unknown world {excerpt(name)}; expected one of "
                         f"{', '.join(BUILTIN_WORLDS)}")
    return load_world(name)


def world_json(world: World, params: SimParams | None = None) -> dict[str, Any]:
    """What the canvas needs to draw a world and the sensor fan: the wall grid (rows from
    the bottom, ``walls[j][i]`` is cell (i, j)), the cell size and the robots' geometry."""
    p = params or SimParams()
    return {"name": world.name, "cell_size": world.cell_size,
            "width": world.width, "height": world.height,
            "walls": world.walls.astype(np.int8).tolist(),
            "robot_radius": p.robot_radius, "goal_radius": p.goal_radius,
            "sensor_range": p.sensor_range, "n_groups": p.n_groups,
            "ray_angles": np.round(fan_angles(p.n_rays, p.half_fov), 5).tolist()}


def task_options(task: str) -> GameOptions | None:
    """The game options of ``task``: None for ``ctf`` (the games of before tasks)."""
    return None if task == DEFAULT_TASK else GameOptions(task=task)


#: The sound task's four inputs after the video's, in order (docs/tasks.md, "Input layout").
SOUND_LABELS = ("own goal, left mic", "own goal, right mic", "opponent goal, left mic",
                "opponent goal, right mic")

#: The trail memory's three inputs, in order (docs/tasks.md, "ctf-trail").
TRAIL_LABELS = ("been ahead-left", "been ahead", "been ahead-right")


def extra_inputs_json(task: str, params: SimParams | None = None) -> dict[str, Any] | None:
    """The layout of ``task``'s inputs after the 150 video ones, for the strip and the
    robot's eye: ``{"kind": "sound", "start": 150, "labels": SOUND_LABELS}`` (one reading
    each, louder = higher), ``{"kind": "food", "start": 150, "labels": ["food"]}`` (one
    block of ``n_groups`` ranges, as a video block: 1.0 nothing seen), ``{"kind":
    "stall", "start": 150, "labels": ["stall"]}`` (one input, 1.0 when the robot's last
    move was blocked), ``{"kind": "trail", "start": 150, "labels": TRAIL_LABELS, "stall":
    153}`` (the trail memory's three readings, 1.0 where the team has been, then the stall
    input at ``stall``), or None (``ctf``)."""
    spec = get_task(task)
    start = 5 * (params or SimParams()).n_groups
    if spec.food is not None:
        return {"kind": "food", "start": start, "labels": ["food"]}
    if spec.sound is not None:
        return {"kind": "sound", "start": start, "labels": list(SOUND_LABELS)}
    if spec.trail is not None:
        return {"kind": "trail", "start": spec.trail_index(params), "labels": list(TRAIL_LABELS),
                "stall": spec.stall_index(params)}
    if spec.stall:
        return {"kind": "stall", "start": spec.stall_index(params), "labels": ["stall"]}
    return None


def task_json(task: str) -> dict[str, Any]:
    """What a replay's or a human game's JSON says of its task: nothing for ``ctf`` (its
    JSON is what it was), else ``{"task": NAME}``, the ``extra_inputs`` layout
    (:func:`extra_inputs_json`), where the goals emit sound the ``sound_rings`` radii in
    inches (:func:`~evbots.tasks.sound_model.ring_radii`), where there is food its
    ``food_radius`` in inches, and where the game ends by gathering (flocking) its
    ``robots_per_team``, its ``gather_radius`` in inches and ``no_goals`` (its goals are
    placed far outside the world, :mod:`evbots.worlds.flock`: a replay lists none)."""
    if task == DEFAULT_TASK:
        return {}
    spec = get_task(task)
    out: dict[str, Any] = {"task": task, "extra_inputs": extra_inputs_json(task)}
    if spec.sound is not None:
        out["sound_rings"] = [round(r, 3) for r in ring_radii(spec.sound)]
    if spec.food is not None:
        out["food_radius"] = spec.food.radius
    if spec.end == "gather":
        out.update(robots_per_team=spec.robots_per_team, gather_radius=spec.gather_radius,
                   no_goals=True)
    return out


def goals_json(task: str, goals: np.ndarray) -> list[list[float]]:
    """The goals a replay or a human game lists: none in a task without goals
    (:func:`task_json`'s ``no_goals``), else the game's two."""
    if task_json(task).get("no_goals"):
        return []
    return np.round(goals, 3).tolist()


def play_replay(world_name: str, red: Any, green: Any, seed: int,
                max_steps: int, task: str = DEFAULT_TASK) -> dict[str, Any]:
    """Play and record one game (module docstring); the JSON object of a replay."""
    # local: read when called, so that a test can replace it on its module
    from evbots.game.engine import play_matches

    world = check_world(world_name)
    placement = random_placement(world, np.random.default_rng(seed))
    out = play_matches(world, placement.robots[None], placement.goals[None], [red, green],
                       np.array([0]), np.array([1]), max_steps,
                       np.array([seed], dtype=np.uint64), task_options(task), record=True,
                       record_inputs=True)
    res, rec = out.results, out.record
    assert rec is not None and rec.inputs is not None
    steps = int(res.steps[0])
    winner = int(res.winner[0])
    head = task_json(task)
    if res.food is not None:  # the foraging task: the items and when each was eaten
        assert res.food_eaten_at is not None
        head["food"] = np.round(res.food[0], 3).tolist()
        head["food_eaten_at"] = res.food_eaten_at[0].tolist()
    return {
        **head,
        "world": world_json(world),
        "seed": seed, "max_steps": max_steps, "steps": steps,
        "winner": ("red", "green")[winner] if winner >= 0 else None,
        "goals": goals_json(task, rec.goals[0]),
        "poses": np.round(rec.poses[0, : steps + 1], 3).tolist(),
        "commands": np.round(rec.commands[0, :steps], 3).tolist(),
        "inputs": np.round(rec.inputs[0, :steps], 3).tolist(),
        "displacement": res.displacement[0].tolist(),
    }


def replay_json(players: Any, world: str, red: str, green: str, seed: int,
                max_steps: int, task: str = DEFAULT_TASK) -> bytes:
    """The JSON bytes of one replay between the pinned controller names ``red`` and
    ``green`` (resolved by ``players``, a :class:`~evbots.web.players.Players`) in
    ``task``: the job the server's replay pool runs in a process of its own
    (:mod:`evbots.web.pool`)."""
    rec = play_replay(world, players.resolve(red, task), players.resolve(green, task), seed,
                      max_steps, task)
    rec.update(red=red, green=green)
    return encode_json(rec)


def warm_worker() -> int:
    """Load what a replay needs (the engine and its compiled kernels) by playing a 1-step
    game: run in the replay worker process at launch, so that the first replay a page asks
    for does not wait for it. Returns the worker's process id."""
    play_replay("test3", CONTROLLERS["idle"], CONTROLLERS["idle"], 0, 1)
    return os.getpid()


def encode_json(obj: dict[str, Any]) -> bytes:
    """``json.dumps(obj)`` compactly, a long list one item at a time.

    The same bytes as one ``json.dumps`` call, which holds the interpreter lock for the
    whole of a 2,000-step game's 6 MB (half a second): written in pieces, other threads of
    the same process run between them. (The server encodes replays in a process of its
    own, :mod:`evbots.web.pool`, so its listing never waits for either.)
    """
    parts = []
    for k, v in obj.items():
        key = json.dumps(k)
        if isinstance(v, list) and len(v) > 64:
            parts.append(f"{key}:[" + ",".join(_dumps(x) for x in v) + "]")
        else:
            parts.append(f"{key}:{_dumps(v)}")
    return ("{" + ",".join(parts) + "}").encode()


def _dumps(v: Any) -> str:
    return json.dumps(v, separators=(",", ":"))


#: Bytes of replay JSON the cache keeps at most (a 2,000-step game is about 7 MB).
CACHE_BYTES = 64 << 20


class ReplayCache:
    """A bounded LRU cache of replay JSON (bytes): at most ``size`` games and
    ``max_bytes`` bytes (the least recently used go first).

    The server computes a missing game in its replay pool (which plays a game asked for
    twice at once only once) and :meth:`put` s the result; ``computed`` counts them.
    """

    def __init__(self, size: int = 32, max_bytes: int = CACHE_BYTES) -> None:
        self.size = size
        self.max_bytes = max_bytes
        self.bytes = 0
        self._data: OrderedDict[tuple, bytes] = OrderedDict()
        self._lock = threading.Lock()
        self.computed = 0

    def put(self, key: tuple, body: bytes) -> bytes:
        """Keep ``body`` as the game of ``key``, dropping the least recently used beyond
        the bounds; returns ``body``."""
        with self._lock:
            self.computed += 1
            old = self._data.pop(key, None)
            self.bytes += len(body) - (0 if old is None else len(old))
            self._data[key] = body
            while len(self._data) > self.size or (self.bytes > self.max_bytes
                                                  and len(self._data) > 1):
                self.bytes -= len(self._data.popitem(last=False)[1])
            return body

    def peek(self, key: tuple) -> bytes | None:
        """The cached JSON of ``key`` (marked recently used), or None."""
        with self._lock:
            body = self._data.get(key)
            if body is not None:
                self._data.move_to_end(key)
            return body
