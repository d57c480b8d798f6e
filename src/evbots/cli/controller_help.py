"""What every command says about controller specs (docs/controllers.md).

:data:`CTRL_HELP` is the help of every controller option; :func:`announce_network` is the
``announce`` callback of :meth:`evbots.evaluation.controller_spec.ControllerSpec.resolve` that
prints, on stderr, which network a run directory stood for.

The named controllers in the help are :data:`CONTROLLER_NAMES`, the keys of
:data:`evbots.controllers.registry.CONTROLLERS` in its order, written here because the
registry imports every compiled kernel and ``--help`` imports no Numba
(tests/trust/test_cli_startup.py); tests/trust/test_controller_help.py fails when the two
differ, so a new registry entry cannot be missing from the help.
"""

from __future__ import annotations

from typing import Any

from evbots.cli.errors import note

__all__ = ["CONTROLLER_NAMES", "CTRL_HELP", "announce_network"]

#: The registry's controller names, in its order (module docstring).
CONTROLLER_NAMES = ("kb", "kb-table", "kb-table-literal", "random", "wanderer", "idle",
                    "sound-homer", "forager", "flocker")


#: The controller forms, for the help of every controller option.
CTRL_HELP = (", ".join(CONTROLLER_NAMES) + "; a network file "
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
