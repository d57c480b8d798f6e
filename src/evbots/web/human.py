"""Human games: a person drives one robot against controllers, step by step (7.3.2).

The game is the engine's own: a :class:`evbots.game.stepper.Stepper` holds the state and
applies the rules (motion, collisions, capture, time limit, sensing), and the other
robots think with :class:`evbots.game.thinking.Thinkers`, the think phase of every game.
The person's robot is ``red0`` (or ``green0``); its teammates (``red1``, and in the
flocking task's teams of four, dissertation 7.3.3, ``red2`` and ``red3``:
:func:`robot_controllers`) run the teammate controller and every opponent runs the
opponent controller (a team's controller is copied
onto its robots, 5.3.3, except that here one of them is the person). Each step the browser
sends the person's wheel commands, clipped to [-1, 1]; the person sees what the page shows,
down to only the inputs of the robot (150, or the task's) in the "robot's eye" mode
(7.3.2: "make control decisions based on processed video images of the same format used
by the evolved controllers"). In the sound task (docs/tasks.md) the robots also hear the goals: the
person's robot's inputs are its 154, the page shows the four sound readings beside the
video (the strip's sound row, the robot's eye's meters); in the foraging task its 180, the
food block a sixth row of the strip and a sixth kind of bar in the eye, and the state
carries every item and the step it was eaten at (``food``, ``food_eaten_at``: 0 uneaten),
as a replay does, so that the canvas draws eaten items hollow.

Every game is written, step by step, as a demonstration file (format in
:mod:`evbots.experiments.demonstrations`) into the demonstrations folder, and each
finished game appends one line to ``results.jsonl`` there. :meth:`HumanGames.results` is
the table of the person against each opponent with Wilson 95 % intervals
(:func:`evbots.evaluation.stats.outcome_record`).
"""

from __future__ import annotations

import datetime as dt
import json
import threading
import uuid
from collections import OrderedDict
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from evbots.controllers import CONTROLLERS
from evbots.evaluation.stats import DRAW, LOSS, WIN, outcome_record
from evbots.experiments.demonstrations import FORMAT
from evbots.game.stepper import Stepper
from evbots.tasks import DEFAULT_TASK
from evbots.web.players import BadRequest, Players
from evbots.web.replay import check_world, task_json, task_options, world_json
from evbots.web.runs import NotFound, excerpt
from evbots.worlds import random_placement

__all__ = ["GamePaused", "HumanGames", "Quota", "QuotaFull", "RESULTS_NAME"]

RESULTS_NAME = "results.jsonl"
#: Why a game may be paused (recorded in its demonstration).
PAUSE_REASONS = ("button", "hidden", "blur", "tab")
#: Games kept in memory at once (the oldest unfinished one is dropped beyond it).
MAX_GAMES = 16
TEAMS = ("red", "green")


@dataclass(frozen=True)
class Quota:
    """At most ``files`` demonstration files and ``megabytes`` MB in the demonstrations
    folder; a new game beyond either is refused (:class:`QuotaFull`, HTTP 507). A game
    under way may finish past it (a 2,000-step game is about 1.9 MB)."""

    files: int = 1000
    megabytes: float = 500.0


class QuotaFull(RuntimeError):
    """The demonstrations folder holds as much as ``--demos-quota`` allows."""


class GamePaused(RuntimeError):
    """A step sent to a paused game (HTTP 409): it stands until resumed."""


@dataclass
class _Game:
    id: str
    robot: int
    stepper: Any
    thinkers: Any
    obs: np.ndarray
    demo: Path
    header: dict[str, Any]
    lock: threading.Lock = field(default_factory=threading.Lock)
    finished: dict[str, Any] | None = None
    paused: str | None = None  # the reason, while paused


def robot_controllers(n_robots: int, robot: int) -> np.ndarray:
    """Which controller each of a game's ``n_robots`` robots runs, ``(1, n_robots)``: 0 the
    person's placeholder (idle; its commands are replaced) for ``robot``, 1 the teammate
    controller for the other robots of its team (``robot + 2``, ``robot + 4``, ...: the
    team of robot ``k`` is ``k % 2``), 2 the opponent controller for the other team."""
    k = np.arange(n_robots)
    ctrl = np.where(k % 2 == robot % 2, 1, 2).astype(np.int64)
    ctrl[robot] = 0
    return ctrl[None]


def _now() -> str:
    return dt.datetime.now(dt.UTC).strftime("%Y-%m-%dT%H:%M:%SZ")


class HumanGames:
    """The human games of one server and the demonstrations folder they write."""

    def __init__(self, players: Players, folder: Path, quota: Quota | None = None) -> None:
        self.players = players
        self.folder = Path(folder)
        self.quota = quota or Quota()
        self._games: OrderedDict[str, _Game] = OrderedDict()
        self._lock = threading.Lock()
        self._refuse_run_dirs()

    def _refuse_run_dirs(self) -> None:
        """The demonstrations folder must not be inside a served run folder."""
        real = self.folder.resolve()
        for entry in self.players.catalogue.runs():
            run = entry.path.resolve()
            if real == run or run in real.parents:
                raise ValueError(f"--demos {self.folder}: inside the run folder {entry.path}; "
                                 "demonstrations are never written into runs")

    def check_quota(self) -> None:
        """:class:`QuotaFull` if the folder holds the quota's files or bytes already."""
        if not self.folder.is_dir():
            return
        files = list(self.folder.glob("demo-*.jsonl"))
        size = sum(f.stat().st_size for f in files if f.is_file())
        if len(files) >= self.quota.files or size >= self.quota.megabytes * 1e6:
            raise QuotaFull(
                f"demonstrations quota reached: {len(files)} files, {size / 1e6:.1f} MB in "
                f"{self.folder} (at most {self.quota.files} files, {self.quota.megabytes:g} "
                "MB); move some away or restart with a larger --demos-quota")

    def new(self, world: str, teammate: str, opponent: str, seed: int, max_steps: int,
            team: str = "red", task: str = DEFAULT_TASK) -> dict[str, Any]:
        """Start a game of ``task``; returns its id, the world, the goals and the first
        state (and the task, when it is not ``ctf``)."""
        # local: it loads the compiled network (0.06 s), needed only here
        from evbots.game.thinking import Thinkers

        if team not in TEAMS:
            raise BadRequest(f"team: expected red or green, got {excerpt(team)}")
        if seed < 0:
            raise BadRequest(f"seed: must be >= 0, got {seed}")
        w = check_world(world)
        self.check_quota()
        mate_name, opp_name = self.players.pin(teammate), self.players.pin(opponent)
        mate, opp = self.players.resolve(mate_name, task), self.players.resolve(opp_name, task)
        side = TEAMS.index(team)
        robot = side  # red0 is robot 0, green0 robot 1 in the move order
        stepper = Stepper(w, max_steps, options=task_options(task))
        robot_ctrl = robot_controllers(stepper.n_robots, robot)
        placement = random_placement(w, np.random.default_rng(seed))
        # As play_matches: the controllers take the game's generator before sensing does.
        rngs = [np.random.default_rng(seed)]
        thinkers = Thinkers([CONTROLLERS["idle"], mate, opp], robot_ctrl, rngs, max_steps,
                            stepper.params, n_inputs=stepper.n_inputs)
        obs = stepper.reset(placement, rngs)
        game_id = uuid.uuid4().hex[:16]
        self.folder.mkdir(parents=True, exist_ok=True)
        stamp = dt.datetime.now(dt.UTC).strftime("%Y%m%d-%H%M%S")
        demo = self.folder / f"demo-{stamp}-{game_id[:8]}.jsonl"
        header = {"type": "header", "format": FORMAT, "world": w.name, "seed": seed,
                  "max_steps": max_steps, "robot": robot, "team": team,
                  "teammate": self.players.spec(mate_name),
                  "opponent": self.players.spec(opp_name), "started": _now()}
        if task != DEFAULT_TASK:  # a Capture the Flag demonstration is what it was
            header["task"] = task
        with demo.open("x", encoding="utf-8") as f:
            f.write(json.dumps(header) + "\n")
        game = _Game(game_id, robot, stepper, thinkers, obs.copy(), demo, header)
        with self._lock:
            self._games[game_id] = game
            while len(self._games) > MAX_GAMES:
                self._games.popitem(last=False)
        return {**task_json(task), "game": game_id, "world": world_json(w),
                "goals": [] if task_json(task).get("no_goals") else stepper.goals[0].tolist(),
                "robot": robot, "team": team, "teammate": header["teammate"],
                "opponent": header["opponent"],
                "demo": demo.name, **self._state(game)}

    def _state(self, game: _Game) -> dict[str, Any]:
        s = game.stepper
        food = {} if s.food.shape[1] == 0 else {  # the foraging task's items, as a replay's
            "food": np.round(s.food[0], 3).tolist(),
            "food_eaten_at": s.eaten[0].tolist()}
        return {**food, "poses": np.round(s.poses[0], 3).tolist(),
                "inputs": np.round(game.obs[0, game.robot], 4).tolist(),
                "steps": int(s.steps[0]), "done": bool(not s.active[0]),
                "paused": game.paused, "finished": game.finished}

    def step(self, game_id: str, left: float, right: float) -> dict[str, Any]:
        """One step of a game with the person's wheel commands."""
        if not (np.isfinite(left) and np.isfinite(right)):
            raise BadRequest("command: left and right must be finite numbers")
        game = self._get(game_id)
        with game.lock:
            s = game.stepper
            if not s.active[0]:
                return self._state(game)
            if game.paused is not None:
                raise GamePaused(f"game {game.id} is paused ({game.paused}); resume it first")
            t = int(s.steps[0])
            command = [float(np.clip(left, -1.0, 1.0)), float(np.clip(right, -1.0, 1.0))]
            commands = game.thinkers.act(game.obs, s.active.copy(), t).copy()
            commands[0, game.robot] = command
            line = {"type": "step", "t": t,
                    "inputs": np.round(game.obs[0, game.robot], 6).tolist(),
                    "command": command}
            obs, out = s.step(commands)
            game.obs = obs.copy()
            with game.demo.open("a", encoding="utf-8") as f:
                f.write(json.dumps(line) + "\n")
                if bool(out.done[0]):
                    game.finished = self._finish(game, int(out.winner[0]), int(out.steps[0]))
                    f.write(json.dumps(game.finished) + "\n")
            return self._state(game)

    def pause(self, game_id: str, paused: bool, reason: str) -> dict[str, Any]:
        """Pause (or resume) a game and record it in its demonstration: a ``pause`` line
        with the reason (``hidden``: the tab was hidden; ``blur``: the window lost focus;
        ``tab``: another page of the app was opened; ``button``) or a ``resume`` line, at
        step t. A paused game refuses steps (:class:`GamePaused`) until resumed, so no
        step of the person's absence is recorded; pausing twice writes one line."""
        if reason not in PAUSE_REASONS:
            raise BadRequest(f"reason: expected one of {', '.join(PAUSE_REASONS)}, got "
                             f"{excerpt(reason)}")
        game = self._get(game_id)
        with game.lock:
            if game.stepper.active[0] and paused != (game.paused is not None):
                line: dict[str, Any] = {"type": "pause" if paused else "resume",
                                        "t": int(game.stepper.steps[0])}
                if paused:
                    line["reason"] = reason
                with game.demo.open("a", encoding="utf-8") as f:
                    f.write(json.dumps(line) + "\n")
                game.paused = reason if paused else None
            return self._state(game)

    def _get(self, game_id: str) -> _Game:
        with self._lock:
            game = self._games.get(game_id)
        if game is None:
            raise NotFound(f"no human game {excerpt(game_id)}")
        return game

    def _finish(self, game: _Game, winner: int, steps: int) -> dict[str, Any]:
        side = TEAMS.index(game.header["team"])
        result = "draw" if winner < 0 else ("win" if winner == side else "loss")
        outcome = {"type": "outcome", "winner": TEAMS[winner] if winner >= 0 else None,
                   "steps": steps, "result": result}
        row = {"demo": game.demo.name, "world": game.header["world"],
               "opponent": game.header["opponent"], "teammate": game.header["teammate"],
               "team": game.header["team"], "seed": game.header["seed"], "steps": steps,
               "result": result, "finished": _now()}
        with (self.folder / RESULTS_NAME).open("a", encoding="utf-8") as f:
            f.write(json.dumps(row) + "\n")
        return outcome

    def results(self) -> dict[str, Any]:
        """The person against each opponent: games, wins, losses, draws, Wilson 95 %."""
        path = self.folder / RESULTS_NAME
        by: dict[str, list[int]] = {}
        if path.is_file():
            code = {"win": WIN, "loss": LOSS, "draw": DRAW}
            for line in path.read_text(encoding="utf-8").splitlines():
                try:
                    row = json.loads(line)
                    by.setdefault(str(row["opponent"]), []).append(code[row["result"]])
                except (ValueError, KeyError, TypeError):
                    continue  # a torn last line of a killed server
        rows = [{"opponent": k, **outcome_record(v)} for k, v in sorted(by.items())]
        return {"rows": rows, "file": str(path)}
