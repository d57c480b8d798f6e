"""What every command says about controller specs (docs/controllers.md).

:data:`CTRL_HELP` is the help of every controller option; :func:`announce_network` is the
``announce`` callback of :meth:`evbots.evaluation.controller_spec.ControllerSpec.resolve` that
prints, on stderr, which network a run directory stood for.
"""

from __future__ import annotations

from typing import Any

from evbots.cli.errors import note

__all__ = ["CTRL_HELP", "announce_network"]

#: The controller forms, for the help of every controller option.
CTRL_HELP = ("kb, kb-table, kb-table-literal, random, wanderer, idle; a network file "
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
