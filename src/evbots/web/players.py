"""The controllers a browser may pick (docs/controllers.md), by name only.

A request never hands the server a path or Python code. It names a controller as:

========================  =============================================================
name                      controller
========================  =============================================================
``kb``, ``random``, ...   a named controller of :data:`evbots.controllers.CONTROLLERS`
``run:ID``                the fittest network of the last finished generation of run ID
``run:ID@GEN``            the fittest network of generation GEN of run ID
``spec:K``                the K-th ``--controller CTRL`` given to ``evbots serve`` (any
                          controller spec of :mod:`evbots.evaluation.controller_spec`, chosen by
                          whoever started the server)
========================  =============================================================

Run networks are read from the run's database read-only (the best genome of a generation,
``best_genomes`` table), never through a connection that could write.

**Task** (docs/tasks.md, docs/web.md): every game the app plays has a task (``ctf`` unless
the request names another, :func:`check_task`). The controllers offered for a task are
those that can play it: the named controllers that read only the 150 video inputs or
exactly the task's (``sound-homer`` only for ``sound``, ``forager`` only for ``forage``:
:func:`evbots.tasks.fits_inputs`), the ``--controller`` specs, and the runs whose
``config.json`` names the task (no ``task`` field: ``ctf``). A controller asked for in a
task it cannot play (a 150-input network in ``sound``) is refused, 400, in one line.
"""

from __future__ import annotations

import sqlite3
from dataclasses import dataclass, field
from typing import Any

from evbots.controllers import CONTROLLERS
from evbots.controllers.errors import ControllerError
from evbots.evaluation.controller_spec import (
    check_inputs,
    load_controller,
    parse_controller,
    resolve_run_network,
)
from evbots.tasks import DEFAULT_TASK, TASKS, fits_inputs, get_task
from evbots.web.runs import Catalogue, Damaged, NotFound, excerpt

__all__ = ["BadRequest", "Players", "canonical_spec", "check_task", "excerpt", "parse_int"]

#: Largest generation a ``run:ID@GEN`` may name.
MAX_GENERATION = 2**31 - 1


class BadRequest(ValueError):
    """A malformed request value (HTTP 400)."""


def parse_int(name: str, text: str, lo: int, hi: int) -> int:
    """An integer request value in ``lo..hi``, else :class:`BadRequest` (never 500)."""
    t = str(text).strip()
    if not (t.lstrip("-").isdigit() and len(t) <= 30):
        raise BadRequest(f"{name}: expected an integer {lo}..{hi}, got {excerpt(text)}")
    value = int(t)
    if not lo <= value <= hi:
        raise BadRequest(f"{name}: must be {lo}..{hi}, got {excerpt(t)}")
    return value


def check_task(name: str) -> str:
    """A task name of a request (``ctf``, ``sound``: :data:`evbots.tasks.TASKS`), else
    :class:`BadRequest`."""
    if not isinstance(name, str) or name not in web_tasks():
        raise BadRequest(f"task: unknown task {excerpt(name)}; expected one of "
                         f"{', '.join(web_tasks())}")
    return name


def web_tasks() -> list[str]:
    """The tasks the app plays: every task of :data:`evbots.tasks.TASKS` (the flocking
    task's eight robots included, docs/web.md "Tasks")."""
    return list(TASKS)


def canonical_spec(text: str) -> str:
    """A controller spec with every path absolute and symbolic links followed, so the
    same controller has the same key whatever the server's working directory."""
    spec = parse_controller(text)
    if spec.kind == "named" or spec.path is None:
        return spec.text
    path = spec.path.resolve()
    if spec.kind == "python":
        return f"python:{path}:{spec.name}"
    if spec.kind == "genome":
        return f"{path}#{spec.index}" if spec.index else str(path)
    gen = "" if spec.generation is None else f"@{spec.generation}"
    return f"{path}{gen}{':fittest' if spec.fittest else ''}"


@dataclass
class Players:
    """Resolves controller names for one server."""

    catalogue: Catalogue
    specs: list[str] = field(default_factory=list)

    def named(self, task: str = DEFAULT_TASK) -> list[str]:
        """The named controllers that can play ``task`` (module docstring): in Capture
        the Flag every one but the sound task's ``sound-homer``, which reads inputs its
        robots lack (docs/tasks.md)."""
        n_in = get_task(task).n_inputs()
        return [n for n, c in CONTROLLERS.items() if fits_inputs(n_in, c.min_inputs, True)]

    def options(self, exclude: set[str] | frozenset[str] = frozenset(),
                task: str = DEFAULT_TASK) -> list[dict[str, str]]:
        """Every controller the page offers for ``task`` (runs' current bests of that
        task included, except the runs in ``exclude``: damaged ones)."""
        out = [{"name": n, "label": n} for n in self.named(task)]
        out += [{"name": f"spec:{k}", "label": s} for k, s in enumerate(self.specs)]
        out += [{"name": f"run:{r.id}", "label": f"best of {r.label}"}
                for r in self.catalogue.runs()
                if r.id not in exclude and _run_task(r) == task]
        return out

    def pin(self, name: str) -> str:
        """The name with a run's generation made explicit (``run:ID`` -> ``run:ID@GEN``),
        so that a cached game stays right while the run evolves."""
        name = self._check(name)
        if name.startswith("run:") and "@" in name:
            parse_int("controller run:ID@GEN", name.partition("@")[2], 0, MAX_GENERATION)
        if name.startswith("run:") and "@" not in name:
            entry = self.catalogue.run(name[4:])
            with entry.db() as db:
                try:
                    last = db.last_generation()
                except sqlite3.Error as exc:
                    raise Damaged(f"run {entry.id}: unreadable database ({exc})") from None
            if last is None:
                raise NotFound(f"run {entry.id} has no finished generation")
            return f"{name}@{last}"
        return name

    def spec(self, name: str) -> str:
        """The controller spec a pinned name stands for, as every evbots command takes it
        (``kb``, ``DIR@GEN:fittest``, the ``--controller`` text): stable across servers, whatever
        order the folders were named in, so human results can be pooled by it."""
        if name.startswith("run:"):
            run_id, _, gen = name[4:].partition("@")
            path = self.catalogue.run(run_id).path.resolve()
            # the web serves a run's training-fittest network; ``:fittest`` keeps the spec
            # naming that network after a chapter-6 best is selected (docs/controllers.md)
            return f"{path}@{gen}:fittest" if gen else f"{path}:fittest"
        if name.startswith("spec:"):
            try:
                return canonical_spec(self.specs[int(name[5:])])
            except (ValueError, IndexError):
                raise NotFound(f"no controller {excerpt(name)}") from None
        return name

    def _check(self, name: str) -> str:
        if not isinstance(name, str) or not name or len(name) > 300:
            raise BadRequest(f"controller: expected a controller name, got {excerpt(name)}")
        return name

    def resolve(self, name: str, task: str = DEFAULT_TASK) -> Any:
        """The controller object the engine takes, checked to play ``task`` (400 when it
        cannot: module docstring)."""
        controller = self._resolve(name, task)
        n_in = get_task(task).n_inputs()
        try:
            return check_inputs(controller, f"controller {excerpt(name)}", n_in)
        except ControllerError as exc:
            raise BadRequest(str(exc)) from None

    def _resolve(self, name: str, task: str) -> Any:
        name = self._check(name)
        named = self.named(task)
        if name in named:
            return CONTROLLERS[name]
        if name.startswith("spec:"):
            k = parse_int("controller spec:K", name[5:], 0, MAX_GENERATION)
            if not 0 <= k < len(self.specs):
                raise NotFound(f"no controller {excerpt(name)}")

            return load_controller(self.specs[k])
        if name.startswith("run:"):
            run_id, at, gen = name[4:].partition("@")
            generation = None
            if at:
                generation = parse_int("controller run:ID@GEN", gen, 0, MAX_GENERATION)
            return self.run_network(run_id, generation)
        raise NotFound(f"unknown controller {excerpt(name)}: expected one of "
                       f"{', '.join(named)}, run:ID, run:ID@GEN or spec:K")

    def run_network(self, run_id: str, generation: int | None) -> Any:
        """The training-fittest network of a generation of a run (the spec
        ``RUN@GEN:fittest``, resolved as every command resolves it:
        :func:`~evbots.evaluation.controller_spec.resolve_run_network`), read-only; the
        messages name the run by its id, never by its path."""
        entry = self.catalogue.run(run_id)
        with entry.db() as db:
            try:
                found = db.best_genome(generation)
            except sqlite3.Error as exc:
                raise Damaged(f"run {run_id}: unreadable database ({exc})") from None
        if found is None:
            which = "any generation" if generation is None else f"generation {generation}"
            raise NotFound(f"run {run_id}: no best genome for {which}")
        try:
            return resolve_run_network(entry.path, found[0], fittest=True)[0]
        except Exception as exc:  # noqa: BLE001 - a damaged run is the user's to see
            # the message names the run by its id: the resolver's would show its path
            raise Damaged(f"run {run_id}: unreadable genome ({type(exc).__name__})") from None


def _run_task(entry: Any) -> str:
    """A run's task, from its ``config.json`` (``ctf`` when it names none; a run whose
    configuration cannot be read is listed under ``ctf``, where its error shows)."""
    try:
        task = entry.config().get("task", DEFAULT_TASK)
    except Damaged:
        return DEFAULT_TASK
    return task if isinstance(task, str) else DEFAULT_TASK
