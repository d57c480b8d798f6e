"""Entrants: adding controllers to a league and loading them to play.

Any controller spec of :mod:`evbots.evaluation.controller_spec` can enter: ``kb``,
``kb-table`` (where installed), ``random``, ``wanderer``, ``idle``,
``python:FILE.py:Class``, a network file
(``FILE.evb``, ``FILE#K``, ``FILE.json``), a run directory (``RUN``, ``RUN@GEN``). The spec
is resolved when the entrant is added, so a bad one is refused before anything is written.

**What if the file changes later** (decision):

* **Networks are frozen.** A network entrant (a network file or a run directory) is copied,
  when added, into ``LEAGUE/entrants/NNNN.evb``; the league plays that copy, and records the
  source path and the sha256 of the source file (network files) for provenance. Editing,
  overwriting or deleting the source later changes nothing in the league; a run that keeps
  evolving does not change ``RUN`` entered at an earlier generation. If the frozen copy
  itself is altered, ``play`` refuses (its sha256 is checked).
* **Python plug-ins are checked.** Code cannot be frozen safely (it may import its
  neighbours), so the league stores the absolute path and the sha256 of the ``.py`` file,
  and ``play`` refuses to start (one line, exit 2, nothing played) when the file is missing
  or its content differs: its recorded games would rate another controller than the one
  now playing. Restore the file, or ``evbots league retire NAME`` (no more games; its
  record stays) and add the new version under a new name. The ``.py`` file's data files
  are the plug-in's to check: the RL examples' exports pin the sha256 of their
  ``policy.npz`` in ``policy.py`` and refuse other weights when loaded
  (:mod:`evbots.controllers.pinned`), so the ``.py`` file's hash covers the weights and a
  refusal reaches ``play`` as one line before any game. Entrants added from older,
  unpinned exports keep their record and play as before (docs/league.md, "Entrants").
* Named controllers are code of evbots itself and are taken as they are.

**A league plays one task** (docs/tasks.md): ``ctf`` unless its first ``add`` named
another (``task=``, ``evbots league add --task NAME``); it is recorded in the league
(``meta``, only when it is not ``ctf``). Every entrant must be able to play it: a network
must have the task's inputs (150 for ``ctf``, 154 for ``sound``) and a named controller
must not read more (``sound-homer`` reads 154); anything else is refused in one line when
added, and checked again when the league plays.
"""

from __future__ import annotations

import hashlib
import re
from pathlib import Path
from typing import Any

from evbots.controllers.errors import ControllerError
from evbots.controllers.registry import CONTROLLERS
from evbots.controllers.user import load_user_controller
from evbots.evaluation.controller_spec import check_inputs, parse_controller
from evbots.league.db import Entrant, League, LeagueError, create_league, is_league, open_league
from evbots.networks.files import load_networks, save_networks
from evbots.networks.genome import Network, NetworkError
from evbots.tasks import DEFAULT_TASK, TaskError, get_task

__all__ = ["NAME_PATTERN", "add_entrant", "retire_entrant", "load_controllers", "sha256_file"]

#: Entrant names: 1-100 characters, letters, digits and ``_ . @ / : + = -``.
NAME_PATTERN = re.compile(r"[A-Za-z0-9][A-Za-z0-9_.@/:+=-]{0,99}")


def sha256_file(path: str | Path) -> str:
    """The hex sha256 of a file's bytes."""
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def _check_name(name: str) -> None:
    if not NAME_PATTERN.fullmatch(name):
        raise LeagueError(f"entrant name {name!r}: use 1-100 letters, digits and _ . @ / : "
                          "+ = - (starting with a letter or digit)")


def _open_or_plan(directory: Path) -> League | None:
    """The open league, or None when :func:`create_league` will make one (checked now)."""
    if is_league(directory):
        return open_league(directory)
    if directory.exists() and not directory.is_dir():
        raise LeagueError(f"{directory}: is a file, not a league directory")
    if directory.is_dir() and any(directory.iterdir()):
        raise LeagueError(f"{directory}: not a league directory (no league.sqlite) and not "
                          "empty; choose another --league")
    return None


def league_task(league: League | None, directory: Path, task: str | None) -> str:
    """The task an ``add`` plays: the league's; ``task`` (default ``ctf``) for a new one.

    Raises:
        LeagueError: ``task`` is not a task, or not the existing league's task.
    """
    if task is not None:
        try:
            get_task(task)
        except TaskError as exc:
            raise LeagueError(f"--task: {exc}") from None
    if league is None:
        return task or DEFAULT_TASK
    if task is not None and task != league.task:
        raise LeagueError(f"{directory}: the league plays the task {league.task}, not "
                          f"{task} (a league plays one task; docs/tasks.md)")
    return league.task


def add_entrant(league_dir: str | Path, name: str, ctrl: str, announce: Any = None,
                task: str | None = None) -> Entrant:
    """Add controller ``ctrl`` as entrant ``name`` (creating the league if needed).

    The spec is parsed and resolved first; only then is anything written. ``announce`` is
    told which network a run directory stood for
    (:meth:`evbots.evaluation.controller_spec.ControllerSpec.resolve`). ``task``: the
    task of a new league (module docstring); for an existing one, None or its task.

    Raises:
        LeagueError: a bad or duplicate name, ``league_dir`` is not a league (and not a
            new or empty directory), or ``task`` is not a task or not the league's.
        ControllerError: ``ctrl`` cannot be resolved, or cannot play the league's task.
    """
    directory = Path(league_dir)
    _check_name(name)
    league = _open_or_plan(directory)
    try:
        if league is not None and any(e.name == name for e in league.entrants()):
            raise LeagueError(f"{directory}: an entrant named {name!r} exists already")
        playing = league_task(league, directory, task)
        spec = parse_controller(ctrl)
        controller = spec.resolve(announce=announce,
                                  n_inputs=get_task(playing).n_inputs())
        source = str(spec.path.resolve()) if spec.path is not None else None
        digest = None
        text = spec.text
        if spec.kind == "python":
            assert spec.path is not None
            digest = sha256_file(spec.path)
            text = f"python:{source}:{spec.name}"
        elif spec.kind == "genome":
            assert spec.path is not None
            digest = sha256_file(spec.path)
        if spec.kind in ("genome", "run") and not isinstance(controller, Network):
            raise ControllerError(f"controller {ctrl!r}: not a network")
        if league is None:
            league = create_league(directory, playing)
        with league.transaction() as con:
            entrant_id = league.insert_entrant(con, name, text, spec.kind, source, digest)
            if isinstance(controller, Network):
                rel, net_digest = _freeze(directory, entrant_id, controller)
                league.set_network(con, entrant_id, rel, net_digest)
        return league.entrant(name)
    finally:
        if league is not None:
            league.close()


def _freeze(directory: Path, entrant_id: int, net: Any) -> tuple[str, str]:
    rel = f"entrants/{entrant_id:04d}.evb"
    path = directory / rel
    path.parent.mkdir(exist_ok=True)
    save_networks(path, [net])
    return rel, sha256_file(path)


def retire_entrant(league_dir: str | Path, name: str, retired: bool = True) -> Entrant:
    """Stop scheduling ``name`` (its games and rating stay); ``retired=False`` undoes it.

    Raises:
        LeagueError: not a league, or no such entrant.
    """
    with open_league(league_dir) as league:
        entrant = league.entrant(name)
        with league.transaction() as con:
            league.set_retired(con, entrant.id, retired)
        return league.entrant(name)


def load_controllers(league: League, entrants: list[Entrant]) -> list[Any]:
    """The controller objects of ``entrants`` (module docstring: what is checked).

    Raises:
        LeagueError: a frozen network or a plug-in file changed or vanished, a named
            controller is not part of this evbots, or an entrant cannot play the league's
            task (module docstring).
    """
    n_inputs = get_task(league.task).n_inputs()
    return [_checked(e, c, n_inputs) for e, c in zip(entrants, _load(league, entrants),
                                                    strict=True)]


def _checked(entrant: Entrant, controller: Any, n_inputs: int) -> Any:
    try:
        return check_inputs(controller, f"entrant {entrant.name!r}", n_inputs)
    except ControllerError as exc:
        raise LeagueError(str(exc)) from None


def _load(league: League, entrants: list[Entrant]) -> list[Any]:
    out: list[Any] = []
    for e in entrants:
        if e.network is not None:
            path = league.directory / e.network
            if not path.is_file() or sha256_file(path) != e.network_sha256:
                raise LeagueError(f"{path}: the frozen network of entrant {e.name!r} is "
                                  "missing or was modified")
            try:
                out.append(load_networks(path)[0])
            except NetworkError as exc:
                raise LeagueError(str(exc)) from None
        elif e.kind == "python":
            assert e.source is not None
            if not Path(e.source).is_file() or sha256_file(e.source) != e.source_sha256:
                raise LeagueError(f"{e.source}: plug-in of entrant {e.name!r} is missing or "
                                  "changed since it was added; restore it, or 'evbots league "
                                  f"retire {e.name}' and add the new version under a new name")
            try:
                out.append(load_user_controller(e.spec))
            except ControllerError as exc:
                raise LeagueError(str(exc)) from None
        else:
            if e.spec not in CONTROLLERS:
                raise LeagueError(f"entrant {e.name!r}: controller {e.spec!r} is not part of "
                                  "this evbots")
            out.append(CONTROLLERS[e.spec])
    return out
