"""The controllers a browser may pick (docs/controllers.md), by name only.

A request never hands the server a path or Python code. It names a controller as:

========================  =============================================================
name                      controller
========================  =============================================================
``kb``, ``random``, ...   a named controller of :data:`evbots.controllers.CONTROLLERS`
``run:ID``                the fittest network of the last finished generation of run ID
``run:ID@GEN``            the fittest network of generation GEN of run ID
``spec:K``                the K-th ``--controller CTRL`` given to ``evbots serve`` (any
                          controller spec of :mod:`evbots.controllers.spec`, chosen by
                          whoever started the server)
========================  =============================================================

Run networks are read from the run's database read-only (the best genome of a generation,
``best_genomes`` table), never through a connection that could write.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from evbots.web.runs import Catalogue, NotFound

__all__ = ["BadRequest", "Players"]


class BadRequest(ValueError):
    """A malformed request value (HTTP 400)."""


@dataclass
class Players:
    """Resolves controller names for one server."""

    catalogue: Catalogue
    specs: list[str] = field(default_factory=list)

    def named(self) -> list[str]:
        from evbots.controllers import CONTROLLERS

        return list(CONTROLLERS)

    def options(self) -> list[dict[str, str]]:
        """Every controller the page offers (runs' current bests included)."""
        out = [{"name": n, "label": n} for n in self.named()]
        out += [{"name": f"spec:{k}", "label": s} for k, s in enumerate(self.specs)]
        out += [{"name": f"run:{r.id}", "label": f"best of {r.label}"}
                for r in self.catalogue.runs()]
        return out

    def pin(self, name: str) -> str:
        """The name with a run's generation made explicit (``run:ID`` -> ``run:ID@GEN``),
        so that a cached game stays right while the run evolves."""
        name = self._check(name)
        if name.startswith("run:") and "@" not in name:
            entry = self.catalogue.run(name[4:])
            with entry.db() as db:
                last = db.last_generation()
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
            path = self.catalogue.run(run_id).path
            # the web serves a run's training-fittest network; ``:fittest`` keeps the spec
            # naming that network after a chapter-6 best is selected (docs/controllers.md)
            return f"{path}@{gen}:fittest" if gen else f"{path}:fittest"
        if name.startswith("spec:"):
            try:
                return self.specs[int(name[5:])]
            except (ValueError, IndexError):
                raise NotFound(f"no controller {name!r}") from None
        return name

    def _check(self, name: str) -> str:
        if not isinstance(name, str) or not name or len(name) > 300:
            raise BadRequest("controller: expected a controller name")
        return name

    def resolve(self, name: str) -> Any:
        """The controller object the engine takes."""
        name = self._check(name)
        named = self.named()
        if name in named:
            from evbots.controllers import CONTROLLERS

            return CONTROLLERS[name]
        if name.startswith("spec:"):
            try:
                k = int(name[5:])
            except ValueError:
                raise BadRequest(f"controller {name!r}: spec:K needs an integer K") from None
            if not 0 <= k < len(self.specs):
                raise NotFound(f"no controller {name!r}")
            from evbots.controllers.spec import load_controller

            return load_controller(self.specs[k])
        if name.startswith("run:"):
            run_id, at, gen = name[4:].partition("@")
            generation = None
            if at:
                try:
                    generation = int(gen)
                except ValueError:
                    raise BadRequest(f"controller {name!r}: @GEN needs an integer") from None
            return self.run_network(run_id, generation)
        raise NotFound(f"unknown controller {name!r}: expected one of {', '.join(named)}, "
                       "run:ID, run:ID@GEN or spec:K")

    def run_network(self, run_id: str, generation: int | None) -> Any:
        """The fittest network of a generation of a run, read-only."""
        from evbots.evolution.run import genome_ops_for, load_run_config

        entry = self.catalogue.run(run_id)
        with entry.db() as db:
            found = db.best_genome(generation)
        if found is None:
            which = "any generation" if generation is None else f"generation {generation}"
            raise NotFound(f"run {run_id}: no best genome for {which}")
        try:
            ops = genome_ops_for(load_run_config(entry.path))
            return ops.loads(found[1])[0]
        except Exception as exc:  # noqa: BLE001 - a damaged run is the user's to see
            raise NotFound(f"run {run_id}: unreadable genome ({exc})") from None
