"""Scene files: one frozen arrangement of robots and goals in a world, for ``evbots sense``.

A scene file is JSON (docs/sensors.md; issue 2)::

    {"world": "train7",                       # a built-in name or a world file path
     "robots": [{"team": "red", "x": 20, "y": 30, "heading_deg": 45}, ...],
     "goals":  [{"team": "green", "x": 100, "y": 110}, ...],
     "observer": 0}                           # index into "robots"

* Any number of robots per team and of goals (zero goals is allowed; at least one robot).
* Coordinates are inches in the world frame (docs/motion.md), headings in degrees CCW from +x,
  at most :data:`MAX_HEADING_DEG` either way (past 1e16 a float's step is 2 degrees, so the
  heading would not be the one written).
* A relative world path is looked up beside the scene file first, then as given.
* Refused with one-line :class:`SceneError` messages naming the file and the field: bad
  JSON, a missing or unknown field, a value of the wrong type or not finite, an unknown
  team, an observer index out of range, an object inside or overlapping a wall (cells
  outside the grid included; touching is allowed), and objects overlapping each other
  (centre distance below the sum of the radii; touching is allowed).

The observer sees every other robot and every goal: the sensor functions here take the
objects as a plain list of discs, so the fixed four-robot game layout does not apply.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from evbots.simulation.geometry import disc_overlaps_walls
from evbots.simulation.params import OBJECT_TYPES, TEAMS, SimParams
from evbots.worlds.world import World

__all__ = ["Scene", "SceneError", "SceneGoal", "SceneObservation", "SceneRobot",
           "load_scene", "observe_scene", "parse_scene"]

#: Largest scene file (a scene is a few dozen objects: 1 MiB is far above any).
MAX_SCENE_BYTES = 1024 * 1024

_TOP_KEYS = ("world", "robots", "goals", "observer")
_ROBOT_KEYS = ("team", "x", "y", "heading_deg")
#: Largest heading (degrees, either sign) of a scene robot: any number of turns a person
#: writes, with a float's step still below 1e-9 degrees.
MAX_HEADING_DEG = 1e6
_GOAL_KEYS = ("team", "x", "y")


class SceneError(ValueError):
    """A scene file that cannot be used; the message is one complete line."""


@dataclass(frozen=True)
class SceneRobot:
    """A robot of a scene: ``team`` 0 red / 1 green; ``heading`` in radians."""

    team: int
    x: float
    y: float
    heading: float


@dataclass(frozen=True)
class SceneGoal:
    """A goal of a scene: ``team`` 0 red / 1 green."""

    team: int
    x: float
    y: float


@dataclass(frozen=True, eq=False)
class Scene:
    """A parsed, validated scene."""

    world: World
    robots: tuple[SceneRobot, ...]
    goals: tuple[SceneGoal, ...]
    observer: int
    params: SimParams = SimParams()

    def objects(self, observer: int | None = None
                ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Discs seen by ``observer`` (default the scene's): ``(x, y, r, kind)`` arrays of
        every other robot (kind ``1 + team``) and every goal (kind ``3 + team``)."""
        o = self.observer if observer is None else observer
        others = [r for k, r in enumerate(self.robots) if k != o]
        p = self.params
        xs = [r.x for r in others] + [g.x for g in self.goals]
        ys = [r.y for r in others] + [g.y for g in self.goals]
        rs = [p.robot_radius] * len(others) + [p.goal_radius] * len(self.goals)
        ks = [1 + r.team for r in others] + [3 + g.team for g in self.goals]
        return (np.array(xs, dtype=np.float64), np.array(ys, dtype=np.float64),
                np.array(rs, dtype=np.float64), np.array(ks, dtype=np.int64))


@dataclass(frozen=True, eq=False)
class SceneObservation:
    """What the observer of a scene senses.

    Attributes:
        dist: float64 ``(n_rays,)`` inches, left to right; kind: int8 ``(n_rays,)``.
        rays: float64 ``(5, n_rays)`` range vectors in world colours
            (order :data:`~evbots.simulation.params.OBJECT_TYPES`).
        inputs: float64 ``(5·n_groups,)`` controller inputs in the observer's team view.
    """

    dist: np.ndarray
    kind: np.ndarray
    rays: np.ndarray
    inputs: np.ndarray

    def to_json(self) -> dict:
        """``{"rays": {type: [n_rays numbers]}, "inputs": [5·n_groups numbers]}``."""
        return {"rays": {t: [float(v) for v in self.rays[i]] for i, t in
                         enumerate(OBJECT_TYPES)},
                "inputs": [float(v) for v in self.inputs]}


def observe_scene(scene: Scene, observer: int | None = None,
                  compiled: bool = True) -> SceneObservation:
    """Sense the scene from ``observer`` (default the scene's) with the compiled caster
    (``compiled=False``: the plain reference)."""
    from evbots.simulation.sensors.reduction import inputs_from_rays, rays_by_type
    from evbots.simulation.sensors.video_compiled import observe
    from evbots.simulation.sensors.video_reference import observe_reference

    o = scene.observer if observer is None else observer
    r = scene.robots[o]
    f = observe if compiled else observe_reference
    p = scene.params
    dist, kind = f(scene.world, r.x, r.y, r.heading, *scene.objects(o), params=p)
    rays = rays_by_type(dist, kind, p.sensor_range)
    inputs = inputs_from_rays(rays, r.team, p.n_groups, p.sensor_range)
    return SceneObservation(dist=dist, kind=kind, rays=rays, inputs=inputs)


def load_scene(path: str | Path, params: SimParams = SimParams()) -> Scene:
    """Read and validate a scene file (raises :class:`SceneError`)."""
    from evbots.fileio import FileRefused, read_bounded

    p = Path(path)
    try:
        text = read_bounded(p, MAX_SCENE_BYTES, "scene file").decode("utf-8")
    except FileRefused as exc:  # too large; a FIFO, a device, a socket
        raise SceneError(str(exc)) from None
    except FileNotFoundError:
        raise SceneError(f"{p}: no such scene file") from None
    except IsADirectoryError:
        raise SceneError(f"{p}: is a directory, not a scene file") from None
    except UnicodeDecodeError:
        raise SceneError(f"{p}: not a text file (scene files are UTF-8 JSON)") from None
    except OSError as exc:
        raise SceneError(f"{p}: cannot read: {exc.strerror}") from None
    from evbots.numbers import NumberOutOfRange, loads_json

    try:
        data = loads_json(text, str(p))
    except NumberOutOfRange as exc:
        raise SceneError(str(exc)) from None
    except RecursionError:
        raise SceneError(f"{p}: not valid JSON: nested too deeply") from None
    except json.JSONDecodeError as exc:
        raise SceneError(f"{p}: not valid JSON: {exc.msg} at line {exc.lineno}, "
                         f"column {exc.colno}") from None
    return parse_scene(data, source=str(p), base_dir=p.parent, params=params)


def parse_scene(data: Any, source: str = "scene", base_dir: Path | None = None,
                params: SimParams = SimParams()) -> Scene:
    """Validate the decoded JSON of a scene (raises :class:`SceneError`)."""

    def fail(msg: str) -> SceneError:
        return SceneError(f"{source}: {msg}")

    def check_keys(obj: Any, where: str, keys: tuple[str, ...]) -> dict:
        if not isinstance(obj, dict):
            raise fail(f"{where} must be a JSON object, got {type(obj).__name__}")
        missing = [k for k in keys if k not in obj]
        if missing:
            raise fail(f"{where}: missing field {missing[0]!r} (fields: {', '.join(keys)})")
        unknown = [k for k in obj if k not in keys]
        if unknown:
            raise fail(f"{where}: unknown field {unknown[0]!r} (fields: {', '.join(keys)})")
        return obj

    def number(obj: dict, key: str, where: str) -> float:
        v = obj[key]
        if isinstance(v, bool) or not isinstance(v, int | float) or not math.isfinite(v):
            raise fail(f"{where}.{key} must be a finite number, got {json.dumps(v)}")
        return float(v)

    def team(obj: dict, where: str) -> int:
        t = obj["team"]
        if t not in TEAMS:
            raise fail(f"{where}.team: unknown team {json.dumps(t)} (expected \"red\" or "
                       "\"green\")")
        return TEAMS.index(t)

    top = check_keys(data, "the scene", _TOP_KEYS)
    world = _load_world(top["world"], base_dir, fail)

    if not isinstance(top["robots"], list) or not top["robots"]:
        raise fail("robots must be a non-empty list")
    if not isinstance(top["goals"], list):
        raise fail("goals must be a list")
    robots = []
    for k, raw in enumerate(top["robots"]):
        where = f"robots[{k}]"
        check_keys(raw, where, _ROBOT_KEYS)
        heading = number(raw, "heading_deg", where)
        if abs(heading) > MAX_HEADING_DEG:
            raise fail(f"{where}.heading_deg {heading:g} is out of range (at most "
                       f"{MAX_HEADING_DEG:g} degrees either way)")
        robots.append(SceneRobot(team(raw, where), number(raw, "x", where),
                                 number(raw, "y", where), math.radians(heading)))
    goals = []
    for k, raw in enumerate(top["goals"]):
        where = f"goals[{k}]"
        check_keys(raw, where, _GOAL_KEYS)
        goals.append(SceneGoal(team(raw, where), number(raw, "x", where),
                               number(raw, "y", where)))
    obs = top["observer"]
    if isinstance(obs, bool) or not isinstance(obs, int):
        raise fail(f"observer must be an integer index into robots, got {json.dumps(obs)}")
    if not 0 <= obs < len(robots):
        raise fail(f"observer {obs} is out of range: the scene has {len(robots)} robot(s) "
                   f"(indices 0..{len(robots) - 1})")

    discs = ([(f"robots[{k}]", r.x, r.y, params.robot_radius) for k, r in enumerate(robots)]
             + [(f"goals[{k}]", g.x, g.y, params.goal_radius) for k, g in enumerate(goals)])
    for name, x, y, r in discs:
        if not (0.0 <= x <= world.width and 0.0 <= y <= world.height):
            raise fail(f"{name} at ({x:g}, {y:g}) is outside the world "
                       f"({world.width:g} x {world.height:g} in)")
        if disc_overlaps_walls(world.walls, world.cell_size, x, y, r):
            raise fail(f"{name} at ({x:g}, {y:g}) is inside or overlaps a wall of "
                       f"{world.name!r} (radius {r:g} in)")
    for a in range(len(discs)):
        for b in range(a + 1, len(discs)):
            na, xa, ya, ra = discs[a]
            nb, xb, yb, rb = discs[b]
            if math.hypot(xa - xb, ya - yb) < ra + rb:
                raise fail(f"{na} and {nb} overlap (centres {math.hypot(xa - xb, ya - yb):g}"
                           f" in apart, radii {ra:g} + {rb:g})")
    return Scene(world=world, robots=tuple(robots), goals=tuple(goals), observer=obs,
                 params=params)


def _load_world(value: Any, base_dir: Path | None, fail: Any) -> World:
    if not isinstance(value, str) or not value:
        raise fail(f"world must be a built-in world name or a world file path, got "
                   f"{json.dumps(value)}")
    from evbots.worlds import BUILTIN_WORLDS, WorldError, load_world

    target: str | Path = value
    if value not in BUILTIN_WORLDS and base_dir is not None and not Path(value).is_absolute():
        beside = base_dir / value
        if beside.exists():
            target = beside
    try:
        return load_world(target)
    except WorldError as exc:
        raise fail(f"world: {exc}") from None
