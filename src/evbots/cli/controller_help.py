"""What every command says about controller specs (docs/controllers.md).

:data:`CTRL_HELP` is the help of every controller option; :func:`announce_network` is the
``announce`` callback of :meth:`evbots.evaluation.controller_spec.ControllerSpec.resolve` that
prints, on stderr, which network a run directory stood for.

The named controllers in the help are read from the registry's source
(:data:`evbots.controllers.registry.CONTROLLERS`, in its order) rather than imported: the
registry imports every compiled kernel, and ``--help`` imports no Numba
(tests/trust/test_cli_startup.py). A new registry entry is thus in every command's help
without anyone editing it.
"""

from __future__ import annotations

import ast
from pathlib import Path
from typing import Any

from evbots.cli.errors import note

__all__ = ["CTRL_HELP", "announce_network", "registered_names"]

#: The registry's source file (read, never imported, here).
REGISTRY_SOURCE = Path(__file__).resolve().parent.parent / "controllers" / "registry.py"


def registered_names(source: Path = REGISTRY_SOURCE) -> tuple[str, ...]:
    """The keys of the ``CONTROLLERS`` dict literal in ``source``, in order."""
    for node in ast.parse(source.read_text(encoding="utf-8")).body:
        if (isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name)
                and node.target.id == "CONTROLLERS" and isinstance(node.value, ast.Dict)):
            return tuple(ast.literal_eval(key) for key in node.value.keys if key is not None)
    raise LookupError(f"{source}: no CONTROLLERS: dict[...] = {{...}} literal")


#: The controller forms, for the help of every controller option.
CTRL_HELP = (", ".join(registered_names()) + "; a network file "
             "(FILE.json, FILE, FILE#K); a run directory RUN: its chapter-6 best "
             "(RUN/best/best_GGGG.evb, highest GGGG, written by `evbots best`) or, if none "
             "was selected, the training-fittest of its last generation; RUN@GEN: the same "
             "for generation GEN; RUN:fittest or RUN@GEN:fittest: always the "
             "training-fittest; python:FILE.py:Class: imports and runs FILE.py's code with "
             "your permissions (trust it as you would a script you run).")


def announce_network(prefix: str = "") -> Any:
    """An ``announce`` callback printing ``prefix`` and the network's one line."""

    def announce(network: Any) -> None:
        note(f"{prefix}{network.line()}")

    return announce
