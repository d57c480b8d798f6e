"""The genome of the generalised evolvable network (4.5.1, eq 4.3-4.9; docs/networks.md).

A :class:`Network` is the chromosome ``C = [W : N']`` of eq 4.9 kept as NumPy arrays:

=============  ======================  ===================================================
field          shape / dtype           meaning
=============  ======================  ===================================================
``n_inputs``   int                     L, the first L neurons are the inputs (sensors)
``types``      ``(N,)`` int8           unit type code per neuron (table below)
``delays``     ``(N,)`` int8           input delay tau(n) in ``0..tau_max`` (0 for inputs)
``outputs``    ``(2,)`` int64          indices of the left and right wheel neurons
``birth``      ``(N,)`` int32          generation in which each neuron was created (7.3.1)
``weights``    ``(N, N + 1)`` float64  W; ``weights[n, j]`` is the weight of j -> n,
                                       ``weights[n, N]`` the bias of n (constant-1 input)
``mask``       ``(N, N + 1)`` bool     which entries of W exist (connections and biases)
``tau_max``    int                     largest allowed delay (5 by default)
=============  ======================  ===================================================

**Representation decision.** W is dense (about 212 x 213 doubles = 360 kB for a Table 5.2
network) with a boolean mask of existing entries; entries outside the mask are exactly
0.0. Dense-plus-mask makes mutation (eq 4.10) a few array operations, and the compiled
evaluator works on a packed sparse (CSR) copy instead (:mod:`evbots.networks.packed`).

**Possible connections.** Nothing enters an input neuron (inputs are identity units
holding the sensor values, 4.5.1). Into every non-input neuron n, every neuron j may
connect: j < n is *feedforward*, j >= n (self included; such j are non-inputs
automatically) is *feedback*. Every non-input neuron may have a bias. So the possible
connections are exactly the rows ``n >= L`` of W.

Unit types (the activation-id table shared by the reference, the compiled kernels and the
file formats; eq 4.4, 4.5, 3.3, 3.4):

====  ==========  =====================================================
code  name        activation of ``u``
====  ==========  =====================================================
0     input       the sensor value (identity, no incoming connections)
1     sigmoid     ``1 / (1 + exp(-u))``, ``u = sum w*i + bias`` (eq 3.3, 4.4)
2     linear      ``u`` (eq 3.4)
3     step        ``1 if u > 0 else 0``
4     radial      ``exp(-u**2)``, ``u`` = Euclidean distance between the connected
                  weights and the matching inputs (eq 4.5), the bias unused
5     bounded     ``min(1, max(-1, u))``, ``u = sum w*i + bias``: a linear unit that
                  saturates at the motors' range, for output neurons (see
                  docs/networks.md, "Bounded output units")
6     nearness    an input unit holding ``1 - x`` for the sensor value ``x`` (a range
                  reading read as nearness: 0 when nothing is seen; not the
                  dissertation's, docs/networks.md, "Nearness inputs")
====  ==========  =====================================================
"""

from __future__ import annotations

import functools
from dataclasses import dataclass
from typing import Any

import numpy as np

__all__ = [
    "INPUT",
    "SIGMOID",
    "LINEAR",
    "STEP",
    "RADIAL",
    "BOUNDED",
    "NEARNESS",
    "INPUT_TYPES",
    "UNIT_NAMES",
    "UNIT_CODES",
    "TAU_MAX",
    "N_OUTPUTS",
    "NetworkError",
    "Network",
]

#: Unit type codes (the shared activation-id table).
INPUT = 0
SIGMOID = 1
LINEAR = 2
STEP = 3
RADIAL = 4
BOUNDED = 5
NEARNESS = 6
#: The type codes an input neuron may have.
INPUT_TYPES = (INPUT, NEARNESS)
#: Name of each unit type code, indexed by code.
UNIT_NAMES: tuple[str, ...] = ("input", "sigmoid", "linear", "step", "radial", "bounded",
                               "nearness")
#: Code of each unit type name.
UNIT_CODES: dict[str, int] = {name: code for code, name in enumerate(UNIT_NAMES)}
#: Default largest input delay tau_max (docs/networks.md).
TAU_MAX = 5
#: Number of output neurons (left wheel, right wheel).
N_OUTPUTS = 2


class NetworkError(ValueError):
    """A network's arrays are inconsistent (wrong shapes, codes, delays or values)."""


def _frozen(a: np.ndarray) -> np.ndarray:
    """A read-only C-contiguous array; writeable inputs are copied, so the caller's array
    stays writeable and later changes to it cannot reach the network."""
    out = np.ascontiguousarray(a)
    if out.flags.writeable:
        out = out.copy()
        out.flags.writeable = False
    return out


@dataclass(frozen=True, eq=False)
class Network:
    """One evolvable network (eq 4.9). Immutable: every operator returns a new one.

    The arrays are made read-only on construction and validated (:meth:`validate`);
    an inconsistent network raises :class:`NetworkError`.
    """

    n_inputs: int
    types: np.ndarray
    delays: np.ndarray
    outputs: np.ndarray
    birth: np.ndarray
    weights: np.ndarray
    mask: np.ndarray
    tau_max: int = TAU_MAX

    def __post_init__(self) -> None:
        object.__setattr__(self, "n_inputs", int(self.n_inputs))
        object.__setattr__(self, "tau_max", int(self.tau_max))
        object.__setattr__(self, "types", _frozen(np.asarray(self.types, dtype=np.int8)))
        object.__setattr__(self, "delays", _frozen(np.asarray(self.delays, dtype=np.int8)))
        object.__setattr__(self, "outputs", _frozen(np.asarray(self.outputs, dtype=np.int64)))
        object.__setattr__(self, "birth", _frozen(np.asarray(self.birth, dtype=np.int32)))
        object.__setattr__(self, "weights", _frozen(np.asarray(self.weights, dtype=np.float64)))
        object.__setattr__(self, "mask", _frozen(np.asarray(self.mask, dtype=bool)))
        self.validate()

    # ------------------------------------------------------------------ validation
    def validate(self) -> None:
        """Check every invariant of a valid network; raise :class:`NetworkError` if broken.

        Invariants: 0 < L < N; ``types``, ``delays``, ``birth`` of shape (N,); W and mask
        of shape (N, N + 1); inputs are type ``input`` with delay 0, no incoming
        connections and no bias; every non-input has a non-input type; delays in
        ``0..tau_max``; two distinct outputs among the non-inputs; W finite and exactly
        0.0 outside the mask.
        """
        n = self.types.shape[0] if self.types.ndim == 1 else -1
        L = self.n_inputs
        if self.types.ndim != 1 or n < 1:
            raise NetworkError(f"types must be a non-empty 1-d array, got shape {self.types.shape}")
        if not 0 < L < n:
            raise NetworkError(f"need 0 < n_inputs < n_neurons, got n_inputs={L}, N={n}")
        if not 0 <= self.tau_max <= 127:
            raise NetworkError(f"tau_max must be in 0..127, got {self.tau_max}")
        for name in ("delays", "birth"):
            if getattr(self, name).shape != (n,):
                raise NetworkError(
                    f"{name} must have shape ({n},), got {getattr(self, name).shape}"
                )
        for name in ("weights", "mask"):
            if getattr(self, name).shape != (n, n + 1):
                raise NetworkError(
                    f"{name} must have shape ({n}, {n + 1}), got {getattr(self, name).shape}"
                )
        if self.outputs.shape != (N_OUTPUTS,):
            raise NetworkError(f"outputs must have shape (2,), got {self.outputs.shape}")
        if not np.isin(self.types[:L], INPUT_TYPES).all():
            raise NetworkError("the first n_inputs neurons must have type 'input' or "
                               "'nearness'")
        if np.any((self.types[L:] < SIGMOID) | (self.types[L:] > BOUNDED)):
            bad = sorted(set(self.types[L:].tolist()) - {SIGMOID, LINEAR, STEP, RADIAL,
                                                         BOUNDED})
            raise NetworkError(f"non-input neurons have invalid type codes {bad}")
        if np.any((self.delays < 0) | (self.delays > self.tau_max)):
            raise NetworkError(f"delays must be in 0..{self.tau_max}")
        if np.any(self.delays[:L] != 0):
            raise NetworkError("input neurons must have delay 0")
        o = self.outputs
        if o[0] == o[1] or np.any(o < L) or np.any(o >= n):
            raise NetworkError(
                f"outputs must be two distinct non-input neurons in {L}..{n - 1}, got {o.tolist()}"
            )
        if not np.all(np.isfinite(self.weights)):
            raise NetworkError("weights must be finite")
        if np.any(self.mask[:L]):
            raise NetworkError("input neurons cannot have incoming connections or biases")
        # elementwise, not by boolean indexing (a gather of the (N, N + 1) array that cost
        # over 1 ms per network, most of a mutation)
        if np.any((self.weights != 0.0) & ~self.mask):
            raise NetworkError("weights outside the connection mask must be 0.0")

    # ------------------------------------------------------------------ counts
    @property
    def n_neurons(self) -> int:
        """N, all neurons including the inputs."""
        return int(self.types.shape[0])

    @property
    def n_internal(self) -> int:
        """Non-input neurons that are not outputs ("internal" in Table 5.2)."""
        return self.n_neurons - self.n_inputs - N_OUTPUTS

    @functools.cached_property
    def n_connections(self) -> int:
        """Existing neuron-to-neuron connections (biases not counted; counted once, the
        network is immutable)."""
        return int(self.mask[:, :-1].sum())

    @property
    def n_feedforward(self) -> int:
        """Connections j -> n with j < n."""
        return int(np.tril(self.mask[:, :-1], k=-1).sum())

    @property
    def n_feedback(self) -> int:
        """Connections j -> n with j >= n (self connections included)."""
        return int(np.triu(self.mask[:, :-1], k=0).sum())

    @property
    def n_biases(self) -> int:
        """Neurons with a bias."""
        return int(self.mask[:, -1].sum())

    @property
    def n_weights(self) -> int:
        """All evolvable scalars: connections plus biases."""
        return int(self.mask.sum())

    def type_counts(self) -> dict[str, int]:
        """Number of neurons of each unit type, by name (all names present)."""
        counts = np.bincount(self.types.astype(np.int64), minlength=len(UNIT_NAMES))
        return {name: int(counts[c]) for c, name in enumerate(UNIT_NAMES)}

    def summary(self) -> dict[str, Any]:
        """Counts for ``evbots net info``: sizes, connections, unit types, delays."""
        return {
            "inputs": self.n_inputs,
            "internal": self.n_internal,
            "outputs": N_OUTPUTS,
            "neurons": self.n_neurons,
            "connections": self.n_connections,
            "feedforward": self.n_feedforward,
            "feedback": self.n_feedback,
            "biases": self.n_biases,
            "weights": self.n_weights,
            "types": self.type_counts(),
            "delays": {
                str(d): int(c)
                for d, c in enumerate(np.bincount(self.delays[self.n_inputs :], minlength=1))
                if c
            },
            "output_neurons": self.outputs.tolist(),
            "tau_max": self.tau_max,
            "birth_generations": [int(self.birth.min()), int(self.birth.max())],
        }

    # ------------------------------------------------------------------ helpers
    def replace(self, **changes: Any) -> Network:
        """A new network with some fields replaced (validated)."""
        fields: dict[str, Any] = {
            "n_inputs": self.n_inputs,
            "types": self.types,
            "delays": self.delays,
            "outputs": self.outputs,
            "birth": self.birth,
            "weights": self.weights,
            "mask": self.mask,
            "tau_max": self.tau_max,
        }
        fields.update(changes)
        return Network(**fields)

    def equals(self, other: Network) -> bool:
        """Exact equality of every field (arrays compared element by element)."""
        return (
            self.n_inputs == other.n_inputs
            and self.tau_max == other.tau_max
            and all(
                np.array_equal(getattr(self, f), getattr(other, f))
                for f in ("types", "delays", "outputs", "birth", "weights", "mask")
            )
        )

    def sources(self, n: int) -> np.ndarray:
        """Indices j of the existing connections j -> n, ascending."""
        return np.flatnonzero(self.mask[n, :-1])

    def nearness_inputs(self) -> np.ndarray:
        """Indices of the input neurons of type ``nearness``, ascending."""
        return np.flatnonzero(self.types[:self.n_inputs] == NEARNESS)
