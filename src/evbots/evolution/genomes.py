"""What evolution needs from a genome, and the adapter for the real networks (docs/networks.md).

The GA, the run loop and the checkpoints handle genomes only through a :class:`GenomeOps`:
build an initial genome, mutate one (returning counts of what changed), measure it, and
turn a list of genomes into bytes and back. :class:`NetworkOps` implements it for
:class:`evbots.networks.Network` with the rates of the run's configuration; tests may pass
a lighter implementation.
"""

from __future__ import annotations

import io
import tempfile
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Protocol

import numpy as np

from evbots.networks import files
from evbots.networks import mutation as mu
from evbots.networks.genome import UNIT_CODES, Network, NetworkError
from evbots.networks.initial import initial_network
from evbots.networks.mutation import MutationRates
from evbots.networks.protection import mutate_protected

__all__ = ["GenomeOps", "NetworkOps", "GenomeFormatError"]


class GenomeFormatError(ValueError):
    """Serialised genomes could not be read back."""


class GenomeOps(Protocol):
    """Genome operations used by evolution."""

    def initial(self, rng: np.random.Generator) -> Any:
        """A generation-0 genome drawn from ``rng``."""
        ...

    def mutate(self, genome: Any, rng: np.random.Generator, generation: int,
               inactive: np.ndarray | None = None) -> tuple[Any, dict[str, int]]:
        """A mutated child (birth generation ``generation``) and counts of each mutation.

        Genomes that support activity-based protection (``mutation.protect_inactive``,
        7.3.4) also take ``inactive=`` (the parent's inactive neurons) and add counts of
        the discarded mutations under keys starting with ``discarded_``; the others are
        only called without it."""
        ...

    def n_neurons(self, genome: Any) -> int: ...

    def n_connections(self, genome: Any) -> int: ...

    def birth(self, genome: Any) -> np.ndarray:
        """Birth generations of the genome's evolvable (non-input) neurons."""
        ...

    def dumps(self, genomes: Sequence[Any]) -> bytes:
        """Genomes as the bytes of a population file (snapshots, best genomes)."""
        ...

    def loads(self, data: bytes) -> list[Any]: ...

    def pack(self, genome: Any) -> bytes:
        """One genome as compact bytes (checkpoints; fast, exact)."""
        ...

    def unpack(self, data: bytes) -> Any:
        """The genome of :meth:`pack`; :class:`GenomeFormatError` if malformed."""
        ...

    def equals(self, a: Any, b: Any) -> bool: ...


def _nearness(inputs: str, n_inputs: int, rest: np.ndarray | None) -> tuple[bool, ...]:
    """Per input, whether ``network.inputs`` makes it a nearness unit (``()``: none)."""
    if inputs == "distance":
        return ()
    if rest is None:
        raise ValueError('network.inputs = "nearness" needs the task\'s rest row')
    row = np.asarray(rest)
    if row.shape != (n_inputs,):
        raise ValueError(f"rest: {row.shape} values for {n_inputs} inputs")
    return tuple(bool(v) for v in row == 1.0)


@dataclass(frozen=True)
class NetworkOps:
    """:class:`GenomeOps` for :class:`evbots.networks.Network` (Table 5.2, eq 4.10).

    Mutation is :func:`evbots.networks.mutation.mutate_counted`: the child of
    :func:`~evbots.networks.mutation.mutate` and what each stage did: ``weights``
    (weights and biases whose value changed), ``connections_added``,
    ``connections_removed``, ``neurons_added``, ``neurons_removed``, ``delays_changed``
    (a test checks child and counts against the four stages run one by one).
    """

    n_inputs: int = 150
    n_internal: int = 60
    feedforward_p: float = 0.6
    feedback_p: float = 0.2
    weight_range: float = 1.0
    tau_max: int = 5
    rates: Any = field(default=None)
    output_unit: str = "linear"
    steering: str = "wheels"
    #: Per input, whether the initial networks make it a ``nearness`` unit (empty: all
    #: read the sensor value, as in the dissertation).
    nearness: tuple[bool, ...] = ()

    @classmethod
    def from_config(cls, network: Any, mutation: Any, n_inputs: int = 150,
                    rest: np.ndarray | None = None) -> NetworkOps:
        """From :class:`~evbots.evolution.config.NetworkConfig` and ``MutationConfig``;
        ``rest`` is the task's input row when nothing is sensed
        (:meth:`evbots.tasks.Task.nothing_sensed`): with ``network.inputs = "nearness"``
        the inputs that read 1.0 there become nearness units."""
        rates = MutationRates(weight_p=mutation.weight_p, weight_range=mutation.weight_range,
                              connection_p=mutation.connection_p, neuron_p=mutation.neuron_p,
                              delay_p=mutation.delay_p, feedforward_p=network.feedforward_p,
                              feedback_p=network.feedback_p,
                              new_type_p=tuple(mutation.new_type_p),
                              weight_reading=mutation.weight_reading)
        return cls(n_inputs=n_inputs, n_internal=network.n_internal,
                   feedforward_p=network.feedforward_p, feedback_p=network.feedback_p,
                   weight_range=network.weight_range, tau_max=network.tau_max, rates=rates,
                   output_unit=network.output_unit, steering=network.steering,
                   nearness=_nearness(network.inputs, n_inputs, rest))

    def _rates(self) -> Any:
        return self.rates if self.rates is not None else MutationRates()

    def initial(self, rng: np.random.Generator) -> Any:
        return initial_network(rng, n_inputs=self.n_inputs, n_internal=self.n_internal,
                               feedforward_p=self.feedforward_p, feedback_p=self.feedback_p,
                               weight_range=self.weight_range, generation=0,
                               tau_max=self.tau_max,
                               output_type=UNIT_CODES[self.output_unit],
                               drive_turn=self.steering == "drive_turn",
                               nearness=np.array(self.nearness) if self.nearness else None)

    def mutate(self, genome: Any, rng: np.random.Generator, generation: int,
               inactive: np.ndarray | None = None) -> tuple[Any, dict[str, int]]:
        """The child and its mutation counts; with ``inactive`` (the parent's inactive
        neurons, 7.3.4) the mutations touching them are drawn and then discarded
        (:func:`evbots.networks.protection.mutate_protected`), the counts are those of the
        mutations kept, and the ``discarded_*`` counts say what was discarded."""
        rates = self._rates()
        if inactive is not None:
            return mutate_protected(genome, rng, inactive, rates, generation)
        return mu.mutate_counted(genome, rng, rates, generation)

    def n_neurons(self, genome: Any) -> int:
        return int(genome.n_neurons)

    def n_connections(self, genome: Any) -> int:
        return int(genome.n_connections)

    def birth(self, genome: Any) -> np.ndarray:
        return np.asarray(genome.birth[genome.n_inputs:])

    def dumps(self, genomes: Sequence[Any]) -> bytes:
        """The bytes of a binary population file of :mod:`evbots.networks.files`
        (``docs/file-formats-networks.md``), so snapshots load with ``load_population``."""
        buf = io.BytesIO()
        # numeric arrays only (as files.save_population writes them)
        np.savez_compressed(buf, allow_pickle=False, **files._population_arrays(list(genomes)))
        return buf.getvalue()

    def loads(self, data: bytes) -> list[Any]:
        """Read :meth:`dumps` bytes back, with every check of ``load_population``."""
        with tempfile.TemporaryDirectory() as tmp:
            path = Path(tmp) / "genomes.evnet"
            path.write_bytes(data)
            try:
                return files.load_population(path)
            except (files.NetworkFileError, ValueError) as exc:
                why = getattr(exc, "fault", None) or (exc.args[0] if exc.args else exc)
                raise GenomeFormatError(f"malformed genome data: {why}") from None

    def parameters(self, genome: Any) -> np.ndarray:
        """The values of the genome's existing weights and biases, (n,) float64, in the
        mask's row-major order (the order :meth:`pack` writes them; ``optimizer = "es"``,
        :mod:`evbots.evolution.es`)."""
        return np.array(genome.weights[genome.mask], dtype=np.float64)

    def with_parameters(self, genome: Any, values: np.ndarray) -> Any:
        """``genome`` with ``values`` (as :meth:`parameters` returns them) as its weights
        and biases: topology, types, delays, outputs and births unchanged."""
        values = np.asarray(values, dtype=np.float64)
        if values.shape != (int(genome.mask.sum()),):
            raise ValueError(f"{values.shape} values for {int(genome.mask.sum())} weights")
        weights = np.zeros(genome.weights.shape)
        weights[genome.mask] = values
        return genome.replace(weights=weights)

    def pack(self, genome: Any) -> bytes:
        """Raw little-endian layout: int64 (n_inputs, tau_max, N), int8 types[N],
        int8 delays[N], int64 outputs[2], int32 birth[N], the (N, N + 1) mask as packed
        bits, then float64 weights at the mask's entries (row-major)."""
        g = genome
        n = g.n_neurons
        return b"".join((
            np.array([g.n_inputs, g.tau_max, n], dtype="<i8").tobytes(),
            np.asarray(g.types, dtype="<i1").tobytes(),
            np.asarray(g.delays, dtype="<i1").tobytes(),
            np.asarray(g.outputs, dtype="<i8").tobytes(),
            np.asarray(g.birth, dtype="<i4").tobytes(),
            np.packbits(g.mask, axis=None).tobytes(),
            np.asarray(g.weights.reshape(-1)[np.flatnonzero(g.mask)], dtype="<f8").tobytes(),
        ))

    def unpack(self, data: bytes) -> Any:
        try:
            n_inputs, tau_max, n = (int(v) for v in np.frombuffer(data, "<i8", 3))
            if not 0 < n <= 1 << 14:
                raise ValueError(f"bad neuron count {n}")
            pos = 24
            types = np.frombuffer(data, "<i1", n, pos)
            delays = np.frombuffer(data, "<i1", n, pos + n)
            outputs = np.frombuffer(data, "<i8", 2, pos + 2 * n)
            birth = np.frombuffer(data, "<i4", n, pos + 2 * n + 16)
            pos += 2 * n + 16 + 4 * n
            n_bits = n * (n + 1)
            n_bytes = (n_bits + 7) // 8
            mask = np.unpackbits(np.frombuffer(data, np.uint8, n_bytes, pos),
                                 count=n_bits).astype(bool).reshape(n, n + 1)
            pos += n_bytes
            k = int(mask.sum())
            if len(data) != pos + 8 * k:
                raise ValueError("length does not match the mask")
            weights = np.zeros((n, n + 1))
            weights[mask] = np.frombuffer(data, "<f8", k, pos)
            return Network(n_inputs=n_inputs, tau_max=tau_max, types=types, delays=delays,
                           outputs=outputs, birth=birth, weights=weights, mask=mask)
        except (ValueError, NetworkError) as exc:
            raise GenomeFormatError(f"malformed genome data: {exc}") from None

    def equals(self, a: Any, b: Any) -> bool:
        return bool(a.equals(b))

