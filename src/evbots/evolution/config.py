"""Typed, strict configuration of an evolution run, and the presets of Table 5.3.

:class:`EvolutionConfig` holds everything that decides a run; unknown keys and bad values
are errors (``extra="forbid"``, strict types). Every field documents itself (the docstring
under it becomes its description). The resolved configuration is saved as ``config.json``
beside every run.

Presets (:data:`PRESETS`, Table 5.3): ``population1`` (``train7`` only, constant opponent),
``population2`` (``train7`` only, random opponent), ``population3`` (incremental
``train1``…``train7``, constant), ``population4`` (incremental, random). All four share one
run seed and one initial-population seed, so they start from the same initial population
(5.3.3) and, with the same seed, draw the same placements in generations where they agree.

Configuration files are JSON (``.json``) or TOML (``.toml``). A file may name a ``preset``
to start from; its other keys override that preset (nested tables merge key by key)::

    preset = "population4"
    generations = 150
    [fitness]
    s = 0.5
"""

from __future__ import annotations

import functools
import json
import tomllib
from collections.abc import Callable
from pathlib import Path
from typing import Any, Literal

from pydantic import (
    BaseModel,
    ConfigDict,
    Field,
    ValidationError,
    field_validator,
    model_validator,
)

from evbots import limits
from evbots.fileio import FileRefused, read_bounded
from evbots.numbers import NumberOutOfRange, check_integers, loads_json
from evbots.tasks import DEFAULT_TASK, get_task, known_task

__all__ = [
    "ConfigError",
    "OpponentForm",
    "FitnessConfig",
    "NetworkConfig",
    "MutationConfig",
    "SimulationConfig",
    "ESConfig",
    "EvolutionConfig",
    "PRESETS",
    "preset",
    "load_config",
    "config_from_dict",
]

#: Largest configuration file read (bytes).
MAX_CONFIG_BYTES = 1024 * 1024
#: How a tournament draws each individual's opponents (:mod:`evbots.evolution.tournament`);
#: here, below the tournament and the fitness, because both import this module.
OpponentForm = Literal["constant", "random", "random_pair"]
TRAINING_WORLDS = ["train1", "train2", "train3", "train4", "train5", "train6", "train7"]


class ConfigError(ValueError):
    """A configuration is invalid; the message names the file and the field."""


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", strict=True, frozen=True, allow_inf_nan=False,
                              use_attribute_docstrings=True, validate_default=True)


class FitnessConfig(_Strict):
    """Constants of the bimodal fitness (eq 5.1-5.3, Table 5.1).

    The one definition of them: the fitness functions take this class under its other
    name, :class:`evbots.evolution.fitness.FitnessConstants` (the same class), so each
    field, its default, its bounds and its description are written once, here."""

    win_win: float = Field(3.0, gt=0, le=limits.MAX_CONSTANT)
    """Mode-2 points for winning both reciprocal games (Table 5.1)."""
    win_draw: float = Field(1.0, gt=0, le=limits.MAX_CONSTANT)
    """Mode-2 points for one win and one draw (Table 5.1)."""
    win_lose: float = Field(0.5, gt=0, le=limits.MAX_CONSTANT)
    """Mode-2 points for one win and one loss (Table 5.1)."""
    alpha: float | None = Field(None, ge=0, le=limits.MAX_CONSTANT)
    """α of eq 5.3; null means 1/D (D = half the world's greatest dimension)."""
    s: float = Field(1.0, ge=0, le=limits.MAX_CONSTANT)
    """Penalty s of eq 5.2 for a game in which a robot of the team was immobilised."""
    m: float = Field(1.0, ge=0, le=limits.MAX_CONSTANT)
    """Penalty weight m of eq 5.2 on the out-of-range wheel-command fraction."""
    out_of_range: Literal["any_wheel", "graded"] = "any_wheel"
    """What m multiplies: the share of robot-steps with either wheel command out of range
    (any_wheel), or the mean over robot-steps and wheels of 1 - 1/max(1, |command|), which
    grows with how far out a command is (graded)."""
    stuck: Literal["immobilised", "blocked_share"] = "blocked_share"
    """What s multiplies: the share of the team's robot-steps that were blocked ("stuck by
    any means", 5.2; blocked_share, the default, chosen by experiment,
    docs/results/evolution-that-sees.md), or 1 if a robot of the team was immobilised
    (blocked on 10 consecutive steps; immobilised, the literal reading of the
    `-nelson2003` and `-bounded` presets)."""
    ties: Literal["random", "mode1"] = "random"
    """How the GA orders individuals of equal F (eq 5.1): at random (random, the
    dissertation's reading), or by their mode-1 value F₁ (eq 5.2-5.3, computed for everyone,
    winners too, with the configured stuck and out_of_range readings, averaged over the
    generation's tournaments like F), higher first, and then at random (mode1; not the
    dissertation's reading). Win levels still decide; among equal F₂ the one that goes
    farther, collides less and stays in range ranks first."""
    win_speed: float = Field(0.0, ge=0, le=limits.MAX_CONSTANT)
    """w_t: mode 2 weighs how quickly the wins were made, F₂ · (1 + w_t·q_t − w_b·q_b) with
    q_t the mean share of the time limit left at the capture over the pair's won games
    (0, the default, is the dissertation's F₂; docs/evolution.md, "Quick and clean wins")."""
    win_blocked: float = Field(0.0, ge=0, lt=1)
    """w_b: mode 2 weighs a winner's collisions, q_b the mean blocked share of the winning
    team over the pair's won games; below 1, so a win's points stay positive (0: none)."""
    displacement: Literal["farthest", "coverage", "approach", "path"] = "farthest"
    """What d of eq 5.3 (5.2) reads: the team's largest distance from the start (farthest,
    the dissertation's); or the ground the team covered, d = D · min(1, cells / C) with
    cells the distinct 6-inch cells its two robots' centres occupied over the game and C =
    max_steps · v_max · dt / 6 the cells one robot driving straight at full speed enters
    in the time limit (coverage; docs/evolution.md, "Ground covered as d"); or the team's
    progress toward the goal it must capture, d = D · min(1, max(0, r_start − r_min) / D)
    with r_start the smaller distance of its two robots' centres to the opponent goal's
    centre at the start and r_min the smallest over every step of the game (approach; a
    loser that drove at the goal and nearly got there scores better than one that stood
    back; docs/evolution.md, "Progress toward the goal as d"); or how far the team got
    around the walls, d = D · min(1, p / P) with p the largest path distance
    (evbots.worlds.paths) from the nearer of its robots' starts to a 6-inch cell its
    robots' centres occupied, P the farthest any point of the world lies by path from
    those starts (path; docs/evolution.md, "Progress around the walls as d"). Coverage,
    approach and path are not the dissertation's readings: farthest saturates at D after
    about 18 full-speed steps, so among losers it tells only their collisions apart."""

    @property
    def weighs_wins(self) -> bool:
        """Whether mode 2 sees how the wins were made (:func:`evbots.evolution.fitness.
        win_quality`)."""
        return self.win_speed != 0.0 or self.win_blocked != 0.0


class HallOfFameConfig(_Strict):
    """Earlier bests among the training opponents (not the dissertation's; docs/evolution.md,
    "Hall of fame")."""

    size: int = Field(0, ge=0, le=limits.MAX_POPULATION)
    """How many earlier bests the hall keeps (the oldest leaves first); 0, the default,
    is the dissertation's method: only the population plays."""
    interval: int = Field(10, ge=1, le=limits.MAX_GENERATIONS)
    """Every this many generations the generation's fittest individual enters the hall."""
    tournaments: int = Field(1, ge=1, le=limits.MAX_TOURNAMENTS)
    """Tournaments per generation against the hall (once it has a member), beside the
    ``tournaments_per_generation`` within the population: each individual plays its
    reciprocal pair against one hall member drawn at random, and F is averaged over all
    the generation's tournaments (7.2.2)."""


class TrainersConfig(_Strict):
    """Hand-coded training opponents (not the dissertation's; docs/evolution.md, "Training
    opponents that search")."""

    names: list[str] = Field(default_factory=list, max_length=16)
    """Named controllers of docs/controllers.md (for example ``["kb-table"]``) the
    population also plays; empty, the default, is the dissertation's method: only the
    population (and a hall of fame, if any) plays. Naming ``kb`` makes chapter 6's test
    opponent a training opponent, so its evaluation is no longer held out."""
    tournaments: int = Field(1, ge=1, le=limits.MAX_TOURNAMENTS)
    """Tournaments per generation against the trainers, beside the population's (and the
    hall's): each individual plays its reciprocal pair against one trainer drawn at
    random, and F is averaged over all the generation's tournaments (7.2.2)."""

    @field_validator("names")
    @classmethod
    def _named_controllers(cls, names: list[str]) -> list[str]:
        # local: the registry loads Numba (1 s), needed only when trainers are named
        from evbots.controllers.registry import CONTROLLERS

        for name in names:
            if name not in CONTROLLERS:
                raise ValueError(f"unknown controller {name!r}; known: "
                                 f"{', '.join(CONTROLLERS)}")
        return names


class ESConfig(_Strict):
    """The evolution strategy of ``optimizer = "es"`` (Salimans et al. 2017; not the
    dissertation's method: a control that separates the bimodal fitness from the GA,
    docs/evolution.md, "An evolution strategy on the same fitness")."""

    sigma: float = Field(0.1, gt=0, le=limits.MAX_WEIGHT_RANGE)
    """σ: the perturbations are θ ± σ·ε with ε standard normal, one ε per antithetic pair."""
    learning_rate: float = Field(0.03, gt=0, le=limits.MAX_WEIGHT_RANGE)
    """α: the step size of the update (Adam's, or plain gradient ascent's with step sgd)."""
    weight_decay: float = Field(0.0, ge=0, le=limits.MAX_CONSTANT)
    """λ: the gradient estimate less λ·θ (L2 decay toward 0; 0, the default: none)."""
    step: Literal["adam", "sgd"] = "adam"
    """How the gradient estimate moves θ: adam (β₁ = 0.9, β₂ = 0.999, ε = 1e-8, with bias
    correction; the default) or sgd (θ + α·g)."""


class NetworkConfig(_Strict):
    """The initial networks (Table 5.2, docs/networks.md)."""

    n_internal: int = Field(60, ge=0, le=limits.MAX_NEURONS - limits.NETWORK_INPUTS_AND_OUTPUTS)
    """Internal (hidden) sigmoid neurons of an initial network."""
    feedforward_p: float = Field(0.6, ge=0, le=1)
    """Probability of each possible feedforward connection in an initial network."""
    feedback_p: float = Field(0.2, ge=0, le=1)
    """Probability of each possible feedback connection in an initial network."""
    weight_range: float = Field(1.0, gt=0, le=limits.MAX_WEIGHT_RANGE)
    """Initial weights are drawn from U(-weight_range, weight_range)."""
    tau_max: int = Field(5, ge=0, le=127)
    """Largest input delay a neuron may evolve."""
    output_unit: Literal["linear", "bounded"] = "bounded"
    """Unit type of the two output neurons: bounded (the default: a linear unit saturating
    at [-1, 1], so commands are produced in range and what the network feeds back is
    bounded; chosen by experiment, docs/results/evolution-that-sees.md) or linear (Table 5.2
    read literally: the motors clip commands out of range; the `-nelson2003` presets)."""
    steering: Literal["wheels", "drive_turn"] = "wheels"
    """How the initial networks' outputs are wired: wheels (Table 5.2: each wheel neuron
    draws its connections from the whole network), or drive_turn (not the dissertation's:
    two more units, drive D and turn T, drawn as the outputs would be, and the wheels
    wired to them alone, left = D - T, right = D + T; docs/networks.md, "Drive and turn")."""
    inputs: Literal["distance", "nearness"] = "distance"
    """How the initial networks' input units read the task's range inputs (the video
    groups, 4.2, and any other input that reads 1.0 when nothing is sensed): distance (the
    dissertation's: the reading, 1.0 for nothing seen) or nearness (not the
    dissertation's: input units of type nearness holding 1 - reading, so 0 for nothing
    seen; docs/networks.md, "Nearness inputs"). The stall, trail and sound inputs stay as
    they are."""


class MutationConfig(_Strict):
    """Mutation rates of eq 4.10 (Table 5.2), passed to :mod:`evbots.networks.mutation`."""

    weight_p: float = Field(0.25, ge=0, le=1)
    """Probability that each existing weight and bias is perturbed (M_w), or with
    weight_reading per_network that the child gets one weight perturbation."""
    weight_reading: Literal["per_weight", "per_network"] = "per_weight"
    """How weight_p is read: per_weight (each existing weight and bias is perturbed with
    probability weight_p, 4.5.3), or per_network (not the dissertation's reading: with
    probability weight_p one existing weight or bias, drawn uniformly among all of them, is
    perturbed; otherwise none, as M_c and M_s act on one connection / one neuron)."""
    weight_range: float = Field(1.0, gt=0, le=limits.MAX_WEIGHT_RANGE)
    """Weight perturbations are drawn from U(-weight_range, weight_range)."""
    connection_p: float = Field(0.7, ge=0, le=1)
    """Probability of adding or removing one connection (M_c)."""
    neuron_p: float = Field(0.7, ge=0, le=1)
    """Probability of adding or removing one internal neuron (M_s)."""
    delay_p: float = Field(0.1, ge=0, le=1)
    """Probability of changing one neuron's delay (docs/networks.md decision)."""
    new_type_p: list[float] = Field(default_factory=lambda: [0.7, 0.1, 0.1, 0.1],
                                    min_length=4, max_length=4)
    """Type probabilities of a new neuron: sigmoid, linear, step, radial basis."""
    protect_inactive: bool = False
    """Activity-based protection from mutation (7.3.4; not the dissertation's reading, which
    proposes it as future research): in the children of mode-2 parents (F₂ > 0), every
    mutation touching a neuron (inputs included) that was inactive in the parent during
    the generation's games is drawn and then discarded: weight perturbations of its
    connections or bias, adding or removing a connection to or from it, removing it,
    changing its delay (neuron additions are kept). docs/evolution.md."""
    activity_threshold: float = Field(0.01, ge=0, le=limits.MAX_CONSTANT)
    """A neuron is active when the range (max - min) of its output over the parent's
    robot-steps of the generation's games exceeds this (protect_inactive)."""

    @model_validator(mode="after")
    def _types_sum_to_one(self) -> MutationConfig:
        if any(p < 0 for p in self.new_type_p) or abs(sum(self.new_type_p) - 1.0) > 1e-9:
            raise ValueError("new_type_p must be 4 non-negative probabilities summing to 1")
        return self


class SimulationConfig(_Strict):
    """Simulation options handed to the game engine (docs/motion.md)."""

    motion_model: Literal["nelson2003", "exact"] = "nelson2003"
    """Kinematics: eq 4.2 as published (nelson2003) or the exact differential-drive arc."""
    sensor_noise: float = Field(0.0, ge=0, le=limits.MAX_NOISE)
    """Std of the multiplicative Gaussian noise on every sensor reading (0 = none)."""
    motor_noise: float = Field(0.0, ge=0, le=limits.MAX_NOISE)
    """Std of the multiplicative Gaussian noise on every wheel command (0 = none)."""
    precision: Literal["exact", "fast"] = "exact"
    """The engine's arithmetic: exact (float64, bit for bit the reference's numbers, the
    default) or fast (float32 networks and fast-math kernels: deterministic on one machine,
    not bit-reproducible across processors or against the reference; docs/speed.md, "Fast
    precision"). config.json records it for fast runs only (no key: exact)."""


class EvolutionConfig(_Strict):
    """Everything that decides an evolution run (docs/evolution.md, Table 5.2, Table 5.3)."""

    name: str = "custom"
    """Name of the condition (the preset's name, or 'custom')."""
    seed: int = Field(1, ge=0, le=limits.MAX_SEED)
    """Run seed: every generation's placements, opponents, games, ties and mutations are
    drawn from generators derived from (seed, generation, purpose)."""
    initial_population_seed: int = Field(2003, ge=0, le=limits.MAX_SEED)
    """Seed of the initial population alone, so conditions can share it (5.3.3)."""
    population_size: int = Field(40, ge=4, le=limits.MAX_POPULATION)
    """Individuals per generation (Table 5.2)."""
    generations: int = Field(450, ge=1, le=limits.MAX_GENERATIONS)
    """Planned length of the run in generations (450 in the dissertation)."""
    worlds: list[str] = Field(default_factory=lambda: list(TRAINING_WORLDS), min_length=1)
    """World sequence (built-in names or world files); one world for all-in-one runs."""
    incremental: bool = True
    """Environmental-incremental evolution through `worlds` (dissertation 5.3.1)."""
    threshold: float = Field(18.0, ge=0, le=limits.MAX_CONSTANT)
    """Rolling mean of wins per tournament at which the next world is used (dissertation 5.3.1)."""
    rolling_window: int = Field(5, ge=1, le=limits.MAX_WINDOW)
    """Generations in the rolling mean of wins (current world only)."""
    min_stay: int = Field(5, ge=1, le=limits.MAX_WINDOW)
    """Minimum generations in a world before moving on."""
    opponents: OpponentForm = "random"
    """Opponent selection: constant, random (new opponent every game) or random_pair."""
    tournaments_per_generation: int = Field(1, ge=1, le=limits.MAX_TOURNAMENTS)
    """Tournaments per generation, each with its own placement; fitnesses are averaged
    (fitness integration, 7.2.2)."""
    max_steps: int = Field(220, ge=1, le=limits.MAX_STEPS)
    """Steps after which a game is a draw (220 in training, 5.6)."""

    @field_validator("max_steps", mode="before")
    @classmethod
    def _max_steps_in_range(cls, value: Any) -> Any:
        """The range of ``max_steps`` in the one check of it and its message
        (:func:`evbots.limits.check_max_steps`; the field's bounds say the same); its type
        stays the strict field's to check."""
        if isinstance(value, int | float) and not isinstance(value, bool):
            limits.check_max_steps(value)
        return value
    placement: Literal["uniform", "goal_unseen"] = "goal_unseen"
    """Training start positions: uniform in free space but redrawn until no robot sees the
    opponent goal at step 0 (goal_unseen, the default, chosen by experiment,
    docs/results/evolution-that-sees.md), or uniform in free space (5.3.2 read literally;
    the `-nelson2003` and `-bounded` presets)."""
    snapshot_interval: int = Field(50, ge=1, le=50)
    """A full population file is kept every this many generations (at most 50)."""
    fitness: FitnessConfig = Field(default_factory=FitnessConfig)
    """Bimodal fitness constants."""
    network: NetworkConfig = Field(default_factory=NetworkConfig)
    """Initial network parameters."""
    mutation: MutationConfig = Field(default_factory=MutationConfig)
    """Mutation rates."""
    simulation: SimulationConfig = Field(default_factory=SimulationConfig)
    """Motion model and noise levels."""
    hall_of_fame: HallOfFameConfig = Field(default_factory=HallOfFameConfig)
    """Earlier bests as training opponents (size 0: none, the dissertation's method)."""
    trainers: TrainersConfig = Field(default_factory=TrainersConfig)
    """Hand-coded training opponents (none: the dissertation's method)."""
    optimizer: Literal["ga", "es"] = "ga"
    """What breeds the next generation from the scored one: ga (the GA of 4.5.3, the
    dissertation's method, the default) or es (an OpenAI-style evolution strategy over the
    weights and biases of generation 0's individual 0, its topology fixed; the ``es``
    table; docs/evolution.md, "An evolution strategy on the same fitness"). config.json
    records it, and the ``es`` table, for es runs only (no key: ga)."""
    es: ESConfig = Field(default_factory=ESConfig)
    """The evolution strategy's constants (read only with ``optimizer = "es"``)."""
    task: str = DEFAULT_TASK
    """The task played (dissertation 7.3.3, docs/tasks.md; `evbots tasks` lists them): ctf
    (Capture the Flag, the default), sound (homing on sound: the goals emit, networks
    have 154 inputs, the fitness unchanged) or forage (group foraging: food eaten on
    contact, won at half the food, networks have 180 inputs, mode 1 unchanged).
    config.json records it for other tasks only (no key: ctf)."""

    _known_task = field_validator("task")(known_task)

    @model_validator(mode="after")
    def _check(self) -> EvolutionConfig:
        if any(not w.strip() for w in self.worlds):
            raise ValueError("world names must not be empty")
        # a network gains at most one neuron a generation (eq 4.10): the run's own files
        # must be readable back (evbots.networks.files.limits.MAX_NEURONS, docs/limits.md)
        most = (limits.NETWORK_INPUTS_AND_OUTPUTS + get_task(self.task).extra_inputs()
                + self.network.n_internal + self.generations
                + (2 if self.network.steering == "drive_turn" else 0))  # D and T
        if most > limits.MAX_NEURONS:
            raise ValueError(f"network.n_internal + generations: networks could grow to {most} "
                             f"neurons, more than the {limits.MAX_NEURONS} a network file holds")
        self._check_optimizer()
        return self

    def _check_optimizer(self) -> None:
        """The es table only with the es optimizer; the es population a centre and pairs."""
        if self.optimizer == "ga":
            if self.es != ESConfig():
                raise ValueError('es: set only with optimizer = "es" (the GA does not '
                                 "read it)")
            return
        if self.population_size % 2 == 0:
            raise ValueError(f"population_size: optimizer es needs an odd population (θ "
                             f"and antithetic pairs θ ± σε), got {self.population_size}")
        if self.mutation.protect_inactive:
            raise ValueError("mutation.protect_inactive: optimizer es does not mutate; "
                             "leave it false")

    def to_json(self) -> dict[str, Any]:
        """The JSON form saved as ``config.json``. ``simulation.precision`` is written only
        when it is not ``exact``, ``task`` only when it is not ``ctf``, ``trainers`` only
        when it names a controller, ``optimizer`` and ``es`` only when the optimizer is
        es, ``network.steering`` only when it is not ``wheels``, ``network.inputs`` only
        when it is not ``distance``: such a run's file and checkpoint identity are what
        they were before the fields existed, and a file without the keys reads as exact,
        ctf, no trainers, the GA, wheels and distance."""
        data = self.model_dump(mode="json")
        if data["simulation"]["precision"] == "exact":
            del data["simulation"]["precision"]
        if data["task"] == DEFAULT_TASK:
            del data["task"]
        if not data["trainers"]["names"]:
            del data["trainers"]
        if data["optimizer"] == "ga":
            del data["optimizer"], data["es"]
        if data["network"]["steering"] == "wheels":
            del data["network"]["steering"]
        if data["network"]["inputs"] == "distance":
            del data["network"]["inputs"]
        return data


def _preset(name: str, *, incremental: bool, opponents: OpponentForm,
            reading: str = "default") -> EvolutionConfig:
    worlds = list(TRAINING_WORLDS) if incremental else ["train7"]
    fields: dict[str, Any] = {}
    if reading == "default":  # the stall sensor and fitness integration (round 21)
        fields = {"task": "ctf-stall", "tournaments_per_generation": 3}
    elif reading != "sees":  # the earlier readings: s counts immobilisation, uniform starts
        fields = {"fitness": FitnessConfig(stuck="immobilised"), "placement": "uniform"}
    if reading == "nelson2003":
        fields["network"] = NetworkConfig(output_unit="linear")
    return EvolutionConfig(name=name, worlds=worlds, incremental=incremental,
                           opponents=opponents, **fields)


_CONDITIONS: dict[str, tuple[bool, OpponentForm]] = {
    "population1": (False, "constant"),
    "population2": (False, "random"),
    "population3": (True, "constant"),
    "population4": (True, "random"),
}

#: The four conditions of Table 5.3 in four readings (docs/evolution.md, "Presets";
#: docs/results/evolution-that-sees.md): ``populationK``, the default design chosen by
#: experiment (bounded output units, the blocked-step share as s, start positions where no
#: robot sees the opponent goal, the stall sensor of task ``ctf-stall`` and three
#: tournaments a generation); ``populationK-sees``, the default until the stall sensor
#: (the same without the last two: the field defaults); ``populationK-bounded``, the
#: earlier choice (bounded output units only; s counts immobilised robots, uniform
#: starts); ``populationK-nelson2003``, Table 5.2 read literally (linear output units as
#: well).
PRESETS: dict[str, Callable[[], EvolutionConfig]] = {
    full: functools.partial(_preset, full, incremental=cond[0], opponents=cond[1],
                            reading=reading)
    for reading in ("default", "sees", "bounded", "nelson2003")
    for name, cond in _CONDITIONS.items()
    for full in [name if reading == "default" else f"{name}-{reading}"]
}


def preset(name: str) -> EvolutionConfig:
    """The preset ``name``; :class:`ConfigError` for an unknown name."""
    try:
        return PRESETS[name]()
    except KeyError:
        raise ConfigError(f"unknown preset {name!r}; known: {', '.join(PRESETS)}") from None


def _merge(base: dict[str, Any], over: dict[str, Any]) -> dict[str, Any]:
    out = dict(base)
    for k, v in over.items():
        if isinstance(v, dict) and isinstance(out.get(k), dict):
            out[k] = _merge(out[k], v)
        else:
            out[k] = v
    return out


def _describe(exc: ValidationError) -> str:
    parts = []
    for err in exc.errors():
        loc = ".".join(str(x) for x in err["loc"]) or "(top level)"
        msg = err["msg"]
        if err["type"] == "extra_forbidden":
            msg = "unknown key"
        parts.append(f"{loc}: {msg}")
    return "; ".join(parts)


def config_from_dict(data: dict[str, Any], source: str = "config",
                     base: str | None = None) -> EvolutionConfig:
    """Validate ``data`` (optionally over the preset ``data['preset']`` or ``base``)."""
    if not isinstance(data, dict):
        raise ConfigError(f"{source}: the configuration must be a table/object")
    data = dict(data)
    name = data.pop("preset", base)
    merged = data
    if name is not None:
        if not isinstance(name, str):
            raise ConfigError(f"{source}: preset: must be a preset name")
        try:
            start = preset(name)
        except ConfigError as exc:
            raise ConfigError(f"{source}: preset: {exc}") from None
        merged = _merge(start.to_json(), data)
    try:
        # validated in JSON mode: the same rules for JSON and TOML files (lists, ints as
        # floats) while strict types still refuse strings for numbers and the like
        return EvolutionConfig.model_validate_json(json.dumps(merged, default=str))
    except ValidationError as exc:
        raise ConfigError(f"{source}: {_describe(exc)}") from None


#: Values that runs saved before a field existed were made with (a saved ``config.json``
#: without the field means this value, not today's default), so old runs resume exactly.
#: Dotted paths: ``"network.output_unit"`` is the field ``output_unit`` of the table
#: ``network``.
LEGACY_DEFAULTS: dict[str, Any] = {"network.output_unit": "linear",
                                   "fitness.stuck": "immobilised",
                                   "placement": "uniform"}


def load_config(path: str | Path, base: str | None = None,
                legacy: bool = False) -> EvolutionConfig:
    """Read a JSON or TOML configuration file (see the module docstring).

    ``legacy``: the file is a saved run configuration; fields it lacks take the values of
    :data:`LEGACY_DEFAULTS` (what the run was made with) instead of today's defaults.

    Raises:
        ConfigError: unreadable file, bad syntax, unknown key or bad value; the message
            names the file and the field.
    """
    path = Path(path)
    try:
        text = read_bounded(path, MAX_CONFIG_BYTES, "config file").decode("utf-8-sig")
    except OSError as exc:
        raise ConfigError(f"{path}: cannot read: {exc.strerror or exc}") from None
    except (FileRefused, UnicodeDecodeError) as exc:
        raise ConfigError(f"{path}: {exc}" if isinstance(exc, UnicodeDecodeError)
                          else str(exc)) from None
    try:
        if path.suffix.lower() == ".toml":
            data = check_integers(tomllib.loads(text), str(path))
        elif path.suffix.lower() == ".json":
            data = loads_json(text, str(path))
        else:
            raise ConfigError(f"{path}: unknown config format (use .json or .toml)")
    except NumberOutOfRange as exc:
        raise ConfigError(str(exc)) from None
    except (tomllib.TOMLDecodeError, json.JSONDecodeError) as exc:
        raise ConfigError(f"{path}: syntax error: {exc}") from None
    except RecursionError:
        raise ConfigError(f"{path}: nested too deeply") from None
    except ValueError as exc:  # e.g. an integer of more than 4300 digits
        raise ConfigError(f"{path}: {exc}") from None
    if legacy and isinstance(data, dict):
        for dotted, value in LEGACY_DEFAULTS.items():
            *tables, field = dotted.split(".")
            table: Any = data
            for t in tables:
                table = table.get(t) if isinstance(table, dict) else None
            if isinstance(table, dict):
                table.setdefault(field, value)
    return config_from_dict(data, source=str(path), base=base)
