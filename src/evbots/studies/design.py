"""Study designs: which conditions, seeds and evaluations make up a multi-seed study.

The dissertation ran one seed per condition because a run took weeks, and says itself
(6.2) that repeated evolutions with different seeds are needed to compare the four
conditions of Table 5.3. A :class:`StudyDesign` names them all; it is strict like the run
configuration (:mod:`evbots.evolution.config`): unknown keys and bad values are errors
naming the file and the field.

A design file (TOML)::

    name = "my-study"
    seeds = 10                     # or a list: [1, 2, 5]
    generations = 450
    evaluate_generations = [50, 150, 250, 350, 450]   # the Fig 6.3 sweep points
    opponents = ["kb"]             # controller specs (evbots.evaluation.controller_spec)
    worlds = ["test1", "test2", "test3"]
    pairs = 120                    # positions per world, each played twice (240 games)
    best_tournaments = 30          # intra-population tournaments of the best selection
    [common]                       # overrides applied to every condition
    population_size = 40
    [conditions.population1]
    preset = "population1"
    [conditions.wide]
    preset = "population4"
    mutation = { weight_p = 0.1 }

Run ``k`` of condition ``C`` is the condition's configuration with ``seed = k`` and
``initial_population_seed = initial_seed_offset + k`` (offset 2002 by default): every
condition of one seed starts from the same initial population (5.3.3; seed 1 is the
presets' own 2003), so conditions are compared in pairs. ``generations``, ``seed``,
``initial_population_seed``, ``snapshot_interval`` and ``name`` are set by the study and
may not be overridden in a condition. With ``diagnostics = true`` every evaluation also
records what ``evbots diagnose`` measures in its games (7.3.1, docs/studies.md).
With ``task = "sound"`` (7.3.3, docs/tasks.md) every run, evaluation, diagnostic and
Fig 6.4 tournament plays that task; a condition may not name another one. Without
``task`` the study plays its conditions' task, which they must share (``ctf-stall`` for
the ``populationK`` presets of the default design, ``ctf`` for the other readings).
"""

from __future__ import annotations

import math
import tomllib
from pathlib import Path
from typing import Any, Literal

import tomli_w
from pydantic import (
    BaseModel,
    ConfigDict,
    Field,
    ValidationError,
    field_validator,
    model_serializer,
    model_validator,
)

from evbots import limits
from evbots.evolution.config import (
    MAX_CONFIG_BYTES,
    ConfigError,
    EvolutionConfig,
    _describe,
    config_from_dict,
)
from evbots.fileio import FileRefused, read_bounded
from evbots.numbers import NumberOutOfRange, check_integers
from evbots.tasks import DEFAULT_TASK, known_task

__all__ = ["DesignError", "StudyDesign", "BUILTIN_DESIGNS", "builtin_design", "load_design",
           "design_from_dict", "resolve_design", "design_toml", "STUDY_FIELDS",
           "INITIAL_SEED_OFFSET"]

#: Run fields the study sets itself (a condition may not override them).
STUDY_FIELDS = ("seed", "initial_population_seed", "generations", "snapshot_interval",
                "name")
#: The default ``initial_seed_offset``: initial_population_seed = 2002 + seed (seed 1 ->
#: the presets' 2003).
INITIAL_SEED_OFFSET = 2002
#: Most seeds and conditions a design may name (bounds the work before anything runs).
MAX_SEEDS = 1000
MAX_CONDITIONS = 100


class DesignError(ValueError):
    """A study design is invalid; the message names the file and the field."""


class StudyDesign(BaseModel):
    """A multi-seed comparative study (6.2, 7.3.1)."""

    model_config = ConfigDict(extra="forbid", strict=True, frozen=True,
                              use_attribute_docstrings=True, validate_default=True)

    name: str = "study"
    """Name of the study (shown in STUDY.md)."""
    conditions: dict[str, dict[str, Any]] = Field(min_length=1, max_length=MAX_CONDITIONS)
    """Condition name -> run configuration (a ``preset`` plus overrides, as in a run
    config file), merged over ``common``."""
    common: dict[str, Any] = Field(default_factory=dict)
    """Overrides applied to every condition before its own."""
    seeds: list[int] = Field(min_length=1, max_length=MAX_SEEDS)
    """Run seeds (a count n in a file means seeds 1..n)."""
    generations: int = Field(450, ge=1, le=100_000)
    """Generations of every run."""
    evaluate_generations: list[int] = Field(default_factory=list)
    """Generations whose best is selected and evaluated (the Fig 6.3 sweep points); the
    last generation is always among them."""
    opponents: list[str] = Field(default_factory=lambda: ["kb"], min_length=1)
    """Evaluation opponents: controller specs (kb, kb-table, kb-table-literal, random, FILE,
    ...)."""
    worlds: list[str] = Field(default_factory=lambda: ["test1", "test2", "test3"],
                              min_length=1)
    """Evaluation worlds (6.1, Fig 6.1)."""
    pairs: int = Field(120, ge=1, le=100_000)
    """Positions per evaluation world, each played twice with colours swapped."""
    evaluation_max_steps: int = Field(400, ge=1, le=100_000)
    """Time limit of evaluation and best-selection games (400, Fig 5.8)."""
    best_tournaments: int = Field(30, ge=1, le=10_000)
    """Intra-population tournaments (in test3) that select a generation's best (6.1)."""
    evaluation_seed: int = Field(1, ge=0)
    """Seed of the evaluation positions and games (evbots.evaluation.tournament)."""
    chunk_generations: int = Field(50, ge=1, le=100_000)
    """A run advances in chunks of this many generations (the unit of work that a killed
    study redoes); evaluated generations always end a chunk."""
    initial_seed_offset: int = Field(INITIAL_SEED_OFFSET, ge=0, le=limits.MAX_SEED)
    """Run ``k`` starts from ``initial_population_seed = initial_seed_offset + k`` (0: the
    run seed itself)."""
    # initial_seed_offset and diagnostics came after the first studies: a design.toml
    # without them (an earlier evbots') reads as their defaults, the same design
    diagnostics: bool = False
    """Also record, for every evaluation, the diagnostics of ``evbots diagnose`` (7.3.1)
    from the same games (docs/studies.md)."""
    precision: Literal["exact", "fast"] = "exact"
    """The engine's arithmetic in every run and evaluation of the study: exact (float64,
    bit for bit the reference's numbers) or fast (docs/speed.md, "Fast precision"); a
    condition's own ``simulation.precision`` wins for its runs. Written into design.toml,
    study.sqlite and the figures' captions when fast."""
    task: str = DEFAULT_TASK
    """The task every run, evaluation, diagnostic and Fig 6.4 tournament plays (7.3.3,
    docs/tasks.md): every condition's configuration gets it, and a condition naming
    another task is an error. Not given, the conditions' own task (their presets' and
    overrides'), which they must share. Written into design.toml, study.sqlite and
    STUDY.md when not ``ctf``."""

    @model_validator(mode="before")
    @classmethod
    def _task_of_conditions(cls, data: Any) -> Any:
        """A design without ``task`` plays the task its conditions' configurations name
        (the default design's presets play ``ctf-stall``)."""
        if not isinstance(data, dict) or "task" in data:
            return data
        conds, common = data.get("conditions"), data.get("common", {})
        if not isinstance(conds, dict) or not isinstance(common, dict):
            return data  # the field checks name the fault
        tasks = {}
        for cname, cond in conds.items():
            if not isinstance(cond, dict):
                return data
            merged = _merge(common, cond)
            try:
                tasks[cname] = merged.get("task") or config_from_dict(
                    {k: v for k, v in merged.items() if k == "preset"}).task
            except ConfigError:
                return data  # resolving the condition later names the fault
        if len(set(tasks.values())) > 1:
            raise ValueError("task: the conditions play different tasks ("
                             + ", ".join(f"{k}: {v}" for k, v in tasks.items())
                             + "); a study plays one task: set task at the top of the "
                             "design")
        return {**data, "task": next(iter(tasks.values()), DEFAULT_TASK)}

    @model_serializer(mode="wrap")
    def _defaults_unwritten(self, handler: Any) -> dict[str, Any]:
        """An exact Capture the Flag design dumps (and so writes design.toml) as it did
        before the ``precision`` and ``task`` fields."""
        data = handler(self)
        if data.get("precision") == "exact":
            del data["precision"]
        if data.get("task") == DEFAULT_TASK:
            del data["task"]
        return data

    _known_task = field_validator("task")(known_task)

    @field_validator("seeds", mode="before")
    @classmethod
    def _count_to_list(cls, v: Any) -> Any:
        if isinstance(v, int) and not isinstance(v, bool):
            if not 1 <= v <= MAX_SEEDS:
                raise ValueError(f"a seed count must be between 1 and {MAX_SEEDS}")
            return list(range(1, v + 1))
        return v

    @model_validator(mode="after")
    def _check(self) -> StudyDesign:
        if len(set(self.seeds)) != len(self.seeds) or any(s < 0 for s in self.seeds):
            raise ValueError("seeds: must be distinct non-negative integers")
        if self.initial_seed_offset + max(self.seeds) > limits.MAX_SEED:
            raise ValueError(f"initial_seed_offset: {self.initial_seed_offset} + seed "
                             f"{max(self.seeds)} is above the largest seed {limits.MAX_SEED}")
        for g in self.evaluate_generations:
            if not 0 <= g <= self.generations:
                raise ValueError(f"evaluate_generations: {g} is outside 0..{self.generations}")
        for label, items in (("opponents", self.opponents), ("worlds", self.worlds)):
            if len(set(items)) != len(items) or any(not s.strip() for s in items):
                raise ValueError(f"{label}: must be distinct, non-empty names")
        for cname, cond in self.conditions.items():
            if not cname or not cname.replace("-", "").replace("_", "").isalnum():
                raise ValueError(f"conditions: name {cname!r} must be letters, digits, - or _")
            for key in STUDY_FIELDS:
                if key in cond or key in self.common:
                    where = f"conditions.{cname}" if key in cond else "common"
                    raise ValueError(f"{where}.{key}: set by the study, not by a condition")
            task = _merge(self.common, cond).get("task", self.task)
            if task != self.task:
                where = f"conditions.{cname}" if "task" in cond else "common"
                raise ValueError(f"{where}.task: {task!r} is not the study's task "
                                 f"{self.task!r} (a study plays one task: set task at "
                                 "the top of the design)")
        return self

    @property
    def eval_generations(self) -> list[int]:
        """The evaluated generations, sorted, always with the last one."""
        return sorted(set(self.evaluate_generations) | {self.generations})

    @property
    def fig64_world(self) -> str:
        """The world of Fig 6.4 (6.3): the hardest, the last of ``worlds`` (test3)."""
        return self.worlds[-1]

    @property
    def fig64_generations(self) -> list[int]:
        """The earlier generations whose best meets the final best in Fig 6.4 (6.3):
        every evaluated generation but the last."""
        return self.eval_generations[:-1]

    @property
    def snapshot_interval(self) -> int:
        """Every run keeps a population snapshot at each evaluated generation (and at 0)."""
        return math.gcd(50, *self.eval_generations)

    def condition_config(self, name: str) -> EvolutionConfig:
        """The configuration of condition ``name`` (seed 1)."""
        return self.run_config(name, self.seeds[0]).model_copy(
            update={"seed": 1, "initial_population_seed": self.initial_seed_offset + 1})

    def run_config(self, name: str, seed: int) -> EvolutionConfig:
        """The configuration of run ``seed`` of condition ``name``."""
        if name not in self.conditions:
            raise DesignError(f"unknown condition {name!r}; known: "
                              f"{', '.join(self.conditions)}")
        data = _merge(self.common, self.conditions[name])
        if self.precision != "exact":
            data = _merge({"simulation": {"precision": self.precision}}, data)
        data["task"] = self.task
        data.update(name=name, seed=seed,
                    initial_population_seed=self.initial_seed_offset + seed,
                    generations=self.generations, snapshot_interval=self.snapshot_interval)
        return config_from_dict(data, source=f"conditions.{name}")

    def chunk_ends(self) -> list[int]:
        """Generations at which a run's chunks end (multiples of ``chunk_generations``,
        evaluated generations, the last)."""
        ends = set(range(self.chunk_generations, self.generations, self.chunk_generations))
        ends |= {g for g in self.eval_generations if g > 0}
        return sorted(ends | {self.generations})

    def runs(self) -> list[tuple[str, int]]:
        """Every (condition, seed) of the study."""
        return [(c, s) for c in self.conditions for s in self.seeds]


def _merge(base: dict[str, Any], over: dict[str, Any]) -> dict[str, Any]:
    out = dict(base)
    for k, v in over.items():
        out[k] = _merge(out[k], v) if isinstance(v, dict) and isinstance(out.get(k), dict) \
            else v
    return out


def design_from_dict(data: dict[str, Any], source: str = "design") -> StudyDesign:
    """Validate a design; every condition is resolved (preset + overrides) here, so a bad
    condition is an error before anything runs.

    Raises:
        DesignError: naming ``source`` and the field.
    """
    if not isinstance(data, dict):
        raise DesignError(f"{source}: the design must be a table")
    try:
        design = StudyDesign.model_validate(data)
    except ValidationError as exc:
        raise DesignError(f"{source}: {_describe(exc)}") from None
    for cname in design.conditions:
        try:
            design.run_config(cname, design.seeds[0])
        except ConfigError as exc:
            raise DesignError(f"{source}: {exc}") from None
    return design


def load_design(path: str | Path) -> StudyDesign:
    """Read a TOML design file."""
    path = Path(path)
    try:
        text = read_bounded(path, MAX_CONFIG_BYTES, "design file").decode("utf-8")
    except OSError as exc:
        raise DesignError(f"{path}: cannot read: {exc.strerror or exc}") from None
    except FileRefused as exc:  # too large; a FIFO, a device, a socket
        raise DesignError(str(exc)) from None
    except UnicodeDecodeError:
        raise DesignError(f"{path}: not UTF-8 text") from None

    try:
        data = check_integers(tomllib.loads(text), str(path))
    except NumberOutOfRange as exc:
        raise DesignError(str(exc)) from None
    except tomllib.TOMLDecodeError as exc:
        raise DesignError(f"{path}: syntax error: {exc}") from None
    except ValueError as exc:  # an integer of more than 4300 digits
        raise DesignError(f"{path}: {exc}".splitlines()[0]) from None
    return design_from_dict(data, source=str(path))


def _four(**common: Any) -> dict[str, dict[str, Any]]:
    return {f"population{k}": {"preset": f"population{k}", **common} for k in range(1, 5)}


#: Built-in designs: the full comparison of Table 5.3 and a small one for tests and demos.
BUILTIN_DESIGNS: dict[str, dict[str, Any]] = {
    "nelson2003": {
        "name": "nelson2003", "conditions": _four(), "seeds": 10, "generations": 450,
        "evaluate_generations": [50, 150, 250, 350, 450], "opponents": ["kb", "kb-table"],
        "worlds": ["test1", "test2", "test3"], "pairs": 120, "best_tournaments": 30,
    },
    "quick": {
        "name": "quick", "conditions": _four(), "seeds": 2, "generations": 4,
        "evaluate_generations": [2, 4], "opponents": ["kb"], "chunk_generations": 2,
        "common": {"population_size": 6, "max_steps": 40},
        "worlds": ["test1", "test3"], "pairs": 2, "best_tournaments": 2,
        "evaluation_max_steps": 60,
    },
}


def builtin_design(name: str, **overrides: Any) -> StudyDesign:
    """A built-in design, optionally with top-level fields replaced (e.g. ``seeds=3``)."""
    if name not in BUILTIN_DESIGNS:
        raise DesignError(f"unknown design {name!r}; built-in: {', '.join(BUILTIN_DESIGNS)} "
                          "(or a .toml file)")
    return design_from_dict({**BUILTIN_DESIGNS[name], **overrides}, source=name)


def resolve_design(spec: str | Path) -> StudyDesign:
    """A built-in design name or a design file."""
    text = str(spec)
    if text in BUILTIN_DESIGNS:
        return builtin_design(text)
    path = Path(text)
    if not path.exists():
        raise DesignError(f"{text}: no such design file and not a built-in design "
                          f"({', '.join(BUILTIN_DESIGNS)})")
    return load_design(path)


#: The first line of a written design.toml (tomli-w writes no comments).
TOML_HEADER = "# The resolved study design (written once by evbots study run).\n"


def design_toml(design: StudyDesign) -> str:
    """The design as TOML text, written by ``tomli-w`` (the standard library reads TOML
    but does not write it); :func:`load_design` reads it back to an equal design, as it
    does the files of the hand-written writer of earlier evbots versions."""
    data = design.model_dump(mode="json")
    data = {**{k: v for k, v in data.items() if k != "conditions"},
            "conditions": data["conditions"]}  # [common] before the conditions
    return TOML_HEADER + tomli_w.dumps(data)
