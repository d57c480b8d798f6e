"""Human demonstrations and imitation training from them (dissertation 7.3.2, 3.1.3).

7.3.2 proposes that people drive robots "using a simple game interface" while "robot
sensor readings and the resulting human-generated robot movement commands will be
recorded ... and used to train neural controllers", as the imitation experiment of 3.1
did with the rule-based wanderer. ``evbots serve`` records every human game as one
JSON-lines file in a demonstrations folder; :func:`imitate_demos` trains the Fig 3.3
perceptron on them with the greedy mutation search of 3.1.3 (eq 3.5-3.7,
:func:`~evbots.experiments.imitation.train_perceptron`), now on the 150 video inputs
(4.2) instead of 7 laser readings. The result is an ordinary network (150 inputs, two
linear outputs), saved as a JSON controller file that every command takes.

The file format (``demo-*.jsonl``, one JSON object per line)
=============================================================

==========  ==================================================================
``type``    fields
==========  ==================================================================
``header``  ``format`` (``evbots-demo-1``), ``world``, ``seed``, ``max_steps``,
            ``robot`` (the human's robot, 0-3 in the move order red0, green0,
            red1, green1), ``team`` (``red``/``green``), ``teammate``,
            ``opponent`` (controller specs: ``kb``, ``RUN_DIR@GEN``, ...),
            ``started`` (UTC, ISO 8601)
``step``    ``t`` (0-based step), ``inputs`` (the robot's 150 team-view inputs
            sensed at the step, in [0, 1]), ``command`` ([left, right] given, in
            [-1, 1]); a value outside its range is refused, naming line, field,
            index and value
``pause``   ``t`` (the next step), ``reason`` (``hidden``: the tab was hidden,
            ``blur``: the window lost focus, ``tab``: another page of the app,
            ``button``); no steps are played until the ``resume`` line
``resume``  ``t``
``outcome`` ``winner`` (``red``, ``green`` or null for a draw), ``steps``,
            ``result`` (``win``, ``loss`` or ``draw`` from the human's side)
            (a header's ``seed``, ``max_steps``, ``robot``, ``team`` and an outcome's
            fields are checked where given: integers in range, known words)
==========  ==================================================================

A game left unfinished has no ``outcome`` line; its steps are still demonstrations.
"""

from __future__ import annotations

import json
from collections.abc import Callable
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np

from evbots.fileio import FileRefused, read_bounded
from evbots.networks.files import save_network_json
from evbots.numbers import NumberOutOfRange, loads_json

__all__ = ["FORMAT", "N_INPUTS", "DemoError", "imitate_demos", "load_demos", "read_demo"]

FORMAT = "evbots-demo-1"
N_INPUTS = 150
#: Largest demonstration set trained on (examples), bounding memory and time.
MAX_EXAMPLES = 200_000
#: Largest demonstration file read (bytes; a step's line is about 3 KB).
MAX_DEMO_BYTES = 256 * 1024 * 1024


#: What a step's values may be: sensor inputs 0..1 (4.3), wheel commands -1..1 (4.5).
INPUT_RANGE, COMMAND_RANGE = (0.0, 1.0), (-1.0, 1.0)


class DemoError(ValueError):
    """A malformed demonstration file or folder (the message names it)."""


def _checked_values(values: list[Any], field: str, bounds: tuple[float, float],
                    where: str) -> list[float]:
    """``values`` if every one is a number within ``bounds``; else :class:`DemoError`
    naming the line, the field, the index and the value."""
    lo, hi = bounds
    for i, v in enumerate(values):
        if isinstance(v, bool) or not isinstance(v, int | float):
            raise DemoError(f"{where}: {field}[{i}] {json.dumps(v)[:40]} is not a number")
        if not lo <= v <= hi:  # NaN fails it too
            raise DemoError(f"{where}: {field}[{i}] {v:g} is out of range ({lo:g} to {hi:g})")
    return [float(v) for v in values]


#: The header's and the outcome's numbers and words, where a file gives them: field ->
#: (smallest, largest) for an integer, or the allowed values.
HEADER_FIELDS: dict[str, tuple[int, int] | tuple[Any, ...]] = {
    "seed": (0, 2**64 - 1), "max_steps": (1, 10_000), "robot": (0, 3),
    "team": ("red", "green")}
OUTCOME_FIELDS: dict[str, tuple[int, int] | tuple[Any, ...]] = {
    "steps": (0, 10_000), "winner": ("red", "green", None),
    "result": ("win", "loss", "draw")}


def _checked_fields(obj: dict[str, Any], fields: dict[str, Any], where: str) -> None:
    """Each of ``fields`` present in ``obj`` is an integer in its range or one of its
    values; else :class:`DemoError` naming the line, the field and the value."""
    for name, allowed in fields.items():
        if name not in obj:
            continue
        v = obj[name]
        if isinstance(allowed[0], int) and not isinstance(allowed[0], bool):
            lo, hi = allowed
            if isinstance(v, bool) or not isinstance(v, int) or not lo <= v <= hi:
                raise DemoError(f"{where}: {name} {json.dumps(v)[:40]} must be an integer "
                                f"from {lo} to {hi}")
        elif v not in allowed or isinstance(v, bool):
            raise DemoError(f"{where}: {name} {json.dumps(v)[:40]} must be one of "
                            f"{', '.join(json.dumps(a) for a in allowed)}")


@dataclass(frozen=True)
class Demo:
    """One demonstration file: its header, inputs ``(T, 150)``, commands ``(T, 2)`` and
    outcome (None if unfinished)."""

    path: Path
    header: dict[str, Any]
    inputs: np.ndarray
    commands: np.ndarray
    outcome: dict[str, Any] | None


def read_demo(path: str | Path) -> Demo:
    """Read and check one demonstration file (module docstring)."""
    path = Path(path)
    header: dict[str, Any] | None = None
    inputs: list[list[float]] = []
    commands: list[list[float]] = []
    outcome = None

    try:
        lines = (
            read_bounded(path, MAX_DEMO_BYTES, "demonstration file").decode("utf-8").splitlines()
        )
    except FileRefused as exc:  # too large; a FIFO, a device, a socket
        raise DemoError(str(exc)) from None
    except (OSError, UnicodeDecodeError) as exc:
        raise DemoError(f"{path}: cannot read ({exc})") from None
    for n, line in enumerate(lines, 1):
        if not line.strip():
            continue
        try:
            obj = loads_json(line, f"{path}:{n}")
        except NumberOutOfRange as exc:
            raise DemoError(str(exc)) from None
        except (ValueError, RecursionError):
            raise DemoError(f"{path}:{n}: not JSON") from None
        kind = obj.get("type") if isinstance(obj, dict) else None
        if kind == "header":
            if obj.get("format") != FORMAT:
                raise DemoError(f"{path}:{n}: format must be {FORMAT!r}")
            _checked_fields(obj, HEADER_FIELDS, f"{path}:{n}")
            header = obj
        elif kind == "step":
            x, c = obj.get("inputs"), obj.get("command")
            if not (
                isinstance(x, list) and len(x) == N_INPUTS and isinstance(c, list) and len(c) == 2
            ):
                raise DemoError(f"{path}:{n}: a step needs 150 inputs and a 2-value command")
            inputs.append(_checked_values(x, "inputs", INPUT_RANGE, f"{path}:{n}"))
            commands.append(_checked_values(c, "command", COMMAND_RANGE, f"{path}:{n}"))
        elif kind == "outcome":
            _checked_fields(obj, OUTCOME_FIELDS, f"{path}:{n}")
            outcome = obj
        elif kind in ("pause", "resume"):
            continue  # the game stood still: no example to train on
        else:
            raise DemoError(f"{path}:{n}: unknown line type {kind!r}")
    if header is None:
        raise DemoError(f"{path}: no header line")
    X = np.asarray(inputs, dtype=np.float64).reshape(-1, N_INPUTS)
    Y = np.asarray(commands, dtype=np.float64).reshape(-1, 2)
    if not (np.all(np.isfinite(X)) and np.all(np.isfinite(Y))):
        raise DemoError(f"{path}: inputs and commands must be finite numbers")
    return Demo(path, header, X, Y, outcome)


def load_demos(folder: str | Path) -> tuple[np.ndarray, np.ndarray, list[Demo]]:
    """Every ``*.jsonl`` demonstration of a folder, in name order: ``(X, Y, demos)``."""
    folder = Path(folder)
    if not folder.is_dir():
        raise DemoError(f"{folder}: no such demonstrations folder")
    demos = [read_demo(p) for p in sorted(folder.glob("*.jsonl")) if p.name != "results.jsonl"]
    demos = [d for d in demos if d.inputs.shape[0] > 0]
    if not demos:
        raise DemoError(f"{folder}: no demonstration with any step (demo-*.jsonl)")
    X = np.concatenate([d.inputs for d in demos])
    Y = np.concatenate([d.commands for d in demos])
    if X.shape[0] > MAX_EXAMPLES:
        raise DemoError(f"{folder}: {X.shape[0]} examples, more than {MAX_EXAMPLES}")
    return X, Y, demos


def imitate_demos(
    folder: str | Path,
    out: str | Path,
    seed: int = 0,
    epochs: int = 200,
    n_hidden: int = 8,
    progress: Callable[[int, int], None] | None = None,
) -> dict[str, Any]:
    """Train the perceptron of Fig 3.3 on a folder of demonstrations (3.1.3, 7.3.2).

    Same search and parameters as :func:`evbots.experiments.imitation.run_imitation`
    (greedy mutation, eq 3.7 mutation probability), with the inputs the 150 video inputs
    and the targets the human's commands, except the acceptance: **decision**, the
    demonstrations keep the set acceptance they were built with (docs/chapter3.md shows
    the example acceptance on the wanderer's record only, not on people's games). Writes
    ``out/trained.json`` (the controller), ``out/initial.json`` and ``out/summary.json``;
    returns the summary.
    ``progress(epochs_done, epochs)`` is called after every training epoch.
    """
    # local: it loads Numba (1 s), needed only here
    from evbots.experiments.imitation import ImitationConfig, _rng, train_perceptron

    X, Y, demos = load_demos(folder)
    config = replace(ImitationConfig(seed=seed), epochs=epochs, n_hidden=n_hidden, acceptance="set")
    result = train_perceptron(X, Y, config, _rng(seed, 2), _rng(seed, 3), progress=progress)
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    save_network_json(out / "trained.json", result.network)
    save_network_json(out / "initial.json", result.initial)
    summary = {
        "demos": [d.path.name for d in demos],
        "examples": int(X.shape[0]),
        "epochs": epochs,
        "n_hidden": n_hidden,
        "seed": seed,
        "training_error": result.errors,
        "iterations": result.iterations,
        "accepted": result.accepted,
        "weights": int(result.network.n_weights),
        "controller": str(out / "trained.json"),
    }
    (out / "summary.json").write_text(json.dumps(summary, indent=1) + "\n")
    return summary
