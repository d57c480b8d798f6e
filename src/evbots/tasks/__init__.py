"""Tasks: what a game is played for, each one definition (dissertation 7.3.3; docs/tasks.md).

Dissertation 7.3.3: the bimodal fitness (eq 5.1-5.3) is general because "it is only
necessary to specify a single condition for success/failure": mode 1 (moving in the
environment) is the same for every task, mode 2 counts the wins of the task's own end
condition. A :class:`Task` says what differs between tasks, and the one engine
(:mod:`evbots.game`) plays every task from it:

=================  ==========================================================================
field              meaning
=================  ==========================================================================
``name``           the command-line name (``--task NAME``; ``evbots tasks`` lists them)
``end``            the end condition, mode 2's success: ``capture`` (a robot reaches the
                   opponent goal, 5.1), ``food`` (a team has eaten half the food, 7.3.3)
                   or ``gather`` (all robots of a team within ``gather_radius`` of their
                   centroid, 7.3.3's flocking; :mod:`evbots.simulation.gathering`)
``robots_per_team`` robots of each team (2 in Capture the Flag, 5.1; 1 to
                   :data:`MAX_ROBOTS_PER_TEAM`): a game has twice as many, in the move order
                   red0, green0, red1, green1, ...
``gather_radius``  the flocking task's gathering radius (inches; 0: no gathering)
``sound``          the goals' sound and the robots' two microphones
                   (:class:`~evbots.tasks.sound_model.SoundModel`), or None
``food``           the foraging task's food (:class:`~evbots.tasks.food_model.FoodModel`:
                   items, radius, the share that wins, the teams' start as groups), or None
``baseline``       the hand-coded controller that gives the task its absolute measure (as
                   ``kb`` does for Capture the Flag, chapter 6)
``stall``          one proprioceptive input more, the last: 1.0 when the robot's move of the
                   step just played was blocked, else 0.0 (a stall a real robot reads from
                   its motor current; evbots' departure from the dissertation, docs/tasks.md)
``trail``          the trail memory (:class:`~evbots.tasks.trail_model.TrailModel`), or
                   None: three inputs before the stall input, whether the team has occupied
                   the 6-inch cell at a probe ahead-left, ahead and ahead-right of the robot
                   (:mod:`evbots.game.trail`; evbots' departure, docs/tasks.md)
=================  ==========================================================================

Inputs of a task's networks: the 150 video inputs (4.2, :mod:`evbots.simulation.sensors.
reduction`), then the task's extra sensing (:meth:`Task.extra_inputs`: sound or food, then
the trail memory's three, then the stall input); :meth:`Task.n_inputs` is the count a
network must have to play it.

Only tasks that run are listed (:data:`TASKS`): ``ctf`` (Capture the Flag, the default,
bit for bit the game evbots has always played), ``sound`` (homing on sound, 7.3.3),
``forage`` (group foraging, 7.3.3), ``flock`` (flocking as a competitive game, 7.3.3),
``ctf-stall`` (Capture the Flag with the stall input, docs/tasks.md) and ``ctf-trail``
(``ctf-stall`` with the trail memory, docs/tasks.md).
"""

from __future__ import annotations

from dataclasses import dataclass, fields
from typing import Literal

import numpy as np

from evbots.simulation.params import SimParams
from evbots.tasks.food_model import FoodModel, food_to_win
from evbots.tasks.sound_model import N_SOUND_INPUTS, SoundModel, sound_consts
from evbots.tasks.trail_model import N_TRAIL_INPUTS, TrailModel, trail_consts

__all__ = ["DEFAULT_TASK", "MAX_ROBOTS_PER_TEAM", "TASKS", "Task", "TaskError", "TaskParam",
           "check_inputs", "fits_inputs", "get_task", "input_counts", "task_names", "known_task"]

#: The task of every run, game and command that names none.
DEFAULT_TASK = "ctf"
#: The most robots of a team (bounds the sensors' object lists and the engine's arrays).
MAX_ROBOTS_PER_TEAM = 8


class TaskError(ValueError):
    """An unknown task name (the message names it and the known ones)."""


@dataclass(frozen=True)
class TaskParam:
    """One documented parameter of a task (``evbots tasks`` prints them)."""

    name: str
    value: float | int | str
    unit: str
    doc: str


@dataclass(frozen=True)
class Task:
    """One task (module docstring)."""

    name: str
    title: str
    cites: str
    success: str
    """Mode 2's success condition in words (the binary element of 7.3.3)."""
    baseline: str
    """The hand-coded controller measuring the task (docs/controllers.md)."""
    end: Literal["capture", "food", "gather"] = "capture"
    sound: SoundModel | None = None
    food: FoodModel | None = None
    robots_per_team: int = 2
    gather_radius: float = 0.0
    stall: bool = False
    trail: TrailModel | None = None

    def __post_init__(self) -> None:
        r = self.robots_per_team
        if isinstance(r, bool) or not isinstance(r, int) or not 1 <= r <= MAX_ROBOTS_PER_TEAM:
            raise ValueError(f"task {self.name}: robots_per_team must be a whole number 1 to "
                             f"{MAX_ROBOTS_PER_TEAM}, got {r!r}")
        if (self.end == "gather") != (self.gather_radius > 0.0):
            raise ValueError(f"task {self.name}: the end 'gather' needs a gather_radius > 0, "
                             "and only it has one")

    @property
    def n_robots(self) -> int:
        """Robots of one game: two teams of :attr:`robots_per_team`."""
        return 2 * self.robots_per_team

    def sensed_inputs(self, params: SimParams | None = None) -> int:
        """The extra sensing's inputs after the 150 video inputs: 4 with sound,
        ``n_groups`` (30) with food (the video's food block,
        :mod:`evbots.simulation.sensors.food`), else 0 (the stall input not counted)."""
        if self.food is not None:
            return (params or SimParams()).n_groups
        return N_SOUND_INPUTS if self.sound is not None else 0

    def extra_inputs(self, params: SimParams | None = None) -> int:
        """Inputs after the 150 video inputs: :meth:`sensed_inputs`, then 3 with
        ``trail``, then 1 with ``stall``."""
        trail = N_TRAIL_INPUTS if self.trail is not None else 0
        return self.sensed_inputs(params) + trail + int(self.stall)

    def trail_index(self, params: SimParams | None = None) -> int:
        """The index of the trail memory's first (left) input, or -1: none."""
        if self.trail is None:
            return -1
        return 5 * (params or SimParams()).n_groups + self.sensed_inputs(params)

    def trail_consts(self, params: SimParams | None = None) -> tuple:
        """The compiled trail sensor's constants
        (:func:`~evbots.tasks.trail_model.trail_consts`; index -1 without it)."""
        return trail_consts(self.trail, self.trail_index(params))

    def stall_index(self, params: SimParams | None = None) -> int:
        """The index of the stall input in a robot's row (the last), or -1: none."""
        return self.n_inputs(params) - 1 if self.stall else -1

    def n_inputs(self, params: SimParams | None = None) -> int:
        """The inputs of a network playing this task: ``5 * n_groups`` video inputs (150
        with the defaults) and :meth:`extra_inputs`."""
        return 5 * (params or SimParams()).n_groups + self.extra_inputs(params)

    def nothing_sensed(self, params: SimParams | None = None) -> np.ndarray:
        """The input row of a robot that senses nothing (the blind stream and blinding of
        docs/diagnostics.md): 1.0 for every video input ("nothing seen", 4.2), 0.0 for
        every sound input (silence), 1.0 for every food input (no food seen), 0.0 for the
        trail inputs (no ground remembered) and the stall input (not blocked)."""
        row = np.ones(self.n_inputs(params))
        if self.sound is not None:
            row[5 * (params or SimParams()).n_groups:] = 0.0
        if self.trail is not None:
            t = self.trail_index(params)
            row[t:t + N_TRAIL_INPUTS] = 0.0
        if self.stall:
            row[-1] = 0.0
        row.flags.writeable = False
        return row

    def sound_consts(self) -> tuple:
        """The compiled sound sensor's constants
        (:func:`~evbots.simulation.sensors.sound.sound_consts`; ``n`` 0 without sound)."""
        return sound_consts(self.sound)

    def parameters(self) -> tuple[TaskParam, ...]:
        """The task's documented parameters, as ``evbots tasks`` lists them."""
        out = [TaskParam("end", self.end, "", self.success),
               TaskParam("inputs", self.n_inputs(), "",
                         "network inputs: 150 video"
                         + (f" + {self.sensed_inputs()} sound" if self.sound else "")
                         + (f" + {self.sensed_inputs()} food" if self.food else "")
                         + (f" + {N_TRAIL_INPUTS} trail" if self.trail else "")
                         + (" + 1 stall" if self.stall else "")),
               TaskParam("baseline", self.baseline, "", "hand-coded controller")]
        if self.robots_per_team != 2 or self.end == "gather":
            out.append(TaskParam("robots_per_team", self.robots_per_team, "",
                                 "robots of each team (a game has twice as many)"))
        if self.end == "gather":
            out.append(TaskParam("gather_radius", self.gather_radius, "in",
                                 "a team wins when all its robots lie within this of their "
                                 "centroid"))
        if self.stall:
            out.append(TaskParam("stall", "last input", "",
                                 "1.0 when the robot's last move was blocked, else 0.0"))
        if self.trail is not None:
            out.append(TaskParam("trail.reach", self.trail.reach, "in",
                                 "each probe's distance from the robot's centre"))
            out.append(TaskParam("trail.angle", self.trail.angle, "deg",
                                 "the side probes' angle from the heading (inputs: left, "
                                 "ahead, right; 1.0: the team has occupied the probe's "
                                 "6-in cell)"))
        if self.sound is not None:
            units = {"i0": "", "r0": "in", "mic_forward": "in", "mic_side": "in",
                     "mic_angle": "deg"}
            for f in fields(SoundModel):
                out.append(TaskParam(f"sound.{f.name}", getattr(self.sound, f.name),
                                     units[f.name], _SOUND_DOCS[f.name]))
        if self.food is not None:
            units = {"n_food": "", "radius": "in", "win_share": "", "group_radius": "in"}
            for f in fields(FoodModel):
                out.append(TaskParam(f"food.{f.name}", getattr(self.food, f.name),
                                     units[f.name], _FOOD_DOCS[f.name]))
        return tuple(out)

    def food_to_win(self) -> int:
        """Items a team must eat to win (0: the task has no food)."""
        return food_to_win(self.food) if self.food is not None else 0


_SOUND_DOCS = {
    "i0": "intensity at the source (largest reading)",
    "r0": "distance at which the intensity is halved",
    "mic_forward": "microphones ahead of the robot's centre",
    "mic_side": "microphones left / right of the centre line",
    "mic_angle": "each microphone's axis from the heading (cardioid pickup)",
}

_FOOD_DOCS = {
    "n_food": "food items per game, at random free positions",
    "radius": "radius of a food item (eaten on contact)",
    "win_share": "a team wins having eaten this share of the food (7.3.3: 50 %)",
    "group_radius": "a team's second robot starts within this of its first",
}

#: The tasks that run, by name (module docstring).
TASKS: dict[str, Task] = {
    "ctf": Task(
        name="ctf", title="Capture the Flag", cites="dissertation 5.1",
        success="a robot reaches the opponent goal (capture)", baseline="kb"),
    "sound": Task(
        name="sound", title="Homing on sound", cites="dissertation 7.3.3",
        success="a robot reaches the opponent goal (capture), as in ctf",
        baseline="sound-homer", sound=SoundModel()),
    "forage": Task(
        name="forage", title="Group foraging", cites="dissertation 7.3.3",
        success="a team has eaten at least 50 % of the food",
        baseline="forager", end="food", food=FoodModel()),
    "flock": Task(
        name="flock", title="Flocking", cites="dissertation 7.3.3",
        success="all robots of a team lie within the gathering radius of their centroid",
        baseline="flocker", end="gather", robots_per_team=4, gather_radius=12.0),
    "ctf-stall": Task(
        name="ctf-stall", title="Capture the Flag with a stall sensor",
        cites="dissertation 5.1; stall sensing is evbots' (docs/tasks.md)",
        success="a robot reaches the opponent goal (capture), as in ctf",
        baseline="kb", stall=True),
    "ctf-trail": Task(
        name="ctf-trail", title="Capture the Flag with a stall sensor and a trail memory",
        cites="dissertation 5.1; stall and trail sensing are evbots' (docs/tasks.md)",
        success="a robot reaches the opponent goal (capture), as in ctf",
        baseline="kb", stall=True, trail=TrailModel()),
}


def task_names() -> tuple[str, ...]:
    """The names of :data:`TASKS`, in listing order."""
    return tuple(TASKS)


def get_task(name: str) -> Task:
    """The task ``name``, or :class:`TaskError` naming it and the known ones."""
    try:
        return TASKS[name]
    except (KeyError, TypeError):
        raise TaskError(f"unknown task {name!r}; known: {', '.join(TASKS)} "
                        "(docs/tasks.md)") from None


def known_task(name: str) -> str:
    """``name`` when it names a task, else ValueError with :func:`get_task`'s message:
    the one check of a ``task`` field (the run configuration's, a study design's)."""
    try:
        get_task(name)
    except TaskError as exc:
        raise ValueError(str(exc)) from None
    return name


def input_counts() -> str:
    """The input count of every task, in words (``150 in the task ctf, 154 in sound``)."""
    counts = [f"{t.n_inputs()} in {'the task ' if i == 0 else ''}{t.name}"
              for i, t in enumerate(TASKS.values())]
    return ", ".join(counts)


def fits_inputs(need: int, have: int, named: bool = False) -> bool:
    """Whether a controller of ``have`` inputs plays robots of ``need`` (:func:`check_inputs`):
    a network must have exactly ``need``; a named controller must read no more than the 150
    video inputs (it plays every task) or exactly ``need`` (a task's own baseline reads its
    layout: ``sound-homer`` the sound task's 154, ``forager`` forage's 180, and neither
    plays the other's task, whose inputs past the 150 mean something else)."""
    if have == need:
        return True
    return named and have <= 5 * SimParams().n_groups


def check_inputs(need: int, have: int, what: str, named: bool = False) -> None:
    """The one check that a controller fits the robots of a task (docs/tasks.md): every
    layer (the engine's controllers, controller specs, league entrants, the web app's
    players, the environments' opponents) calls it, so the refusal reads the same
    everywhere, one line naming ``what`` (a file, an entrant, a controller).

    ``need``: the robots' inputs (:meth:`Task.n_inputs`); ``have``: a network's input
    neurons, or, with ``named``, the inputs a named controller reads
    (:func:`fits_inputs` says which fit).

    Raises:
        evbots.controllers.errors.ControllerError: the counts do not fit (a ValueError;
            the one error type of every layer's refusal).
    """
    if fits_inputs(need, have, named):
        return
    # local: the controllers package loads Numba (1 s); the registry is read without it
    from evbots.controllers.errors import ControllerError

    raise ControllerError(f"{what}: takes {have} inputs, a robot has {need} "
                          f"({input_counts()}: give --task, docs/tasks.md)")
