"""A population of differently sized networks packed into flat arrays (CSR-like).

The compiled kernels (:mod:`evbots.networks.compiled`) take these arrays directly; the
layout is the contract between them, the game engine and this module.

Index layout (P networks, G = sum of N_i neurons, C = sum of connections)
==================  ==============  ======================================================
array               shape / dtype   meaning
==================  ==============  ======================================================
``neuron_ptr``      (P + 1,) int64  neurons of network i are the global rows
                                    ``neuron_ptr[i] .. neuron_ptr[i+1]-1``; local neuron
                                    index n of network i is global row ``neuron_ptr[i]+n``
``types``           (G,) int8       unit type code (shared table ``UNIT_NAMES``, genome)
``delays``          (G,) int8       tau(n)
``bias``            (G,) float64    bias of the neuron (0.0 if it has none)
``conn_ptr``        (G + 1,) int64  incoming connections of global neuron g are entries
                                    ``conn_ptr[g] .. conn_ptr[g+1]-1`` (empty for inputs)
``conn_split``      (G,) int64      first entry of g that is feedback (source >= n);
                                    entries before it are feedforward
``conn_src``        (C,) uint16     the *local* source j as the byte offset ``64 * j`` of
                    (uint32 if      its LANES activations in a history row (ascending
                    N > 1023)       within a neuron; unsigned, so indexing needs no
                                    negative-index check; an offset saves the kernels'
                                    inner loop a shift per connection; 2 bytes: less
                                    memory traffic per connection)
``conn_w``          (C,) float64    weight of j -> n
``out_idx``         (P, 3) int64    local indices of the left and right output neurons,
                                    then 1 + the highest index of an input of type
                                    ``nearness`` (0: none; the kernels turn those inputs
                                    into ``1 - x`` below it, docs/networks.md)
``n_neurons``       (P,) int64      N_i
==================  ==============  ======================================================

All networks of a population share the number of inputs L (``n_inputs``).

History layout (group-major, robots innermost, rows in a ring)
    :func:`new_history` gives float64 zeros of shape ``(B, D, max_neurons + 1, LANES)``,
    C-contiguous, ``D = rows = max tau_max + 2``, ``LANES = 8``. The robots of network i,
    in ascending robot order, fill *blocks* of LANES lanes (the last block of a network may
    be part empty); blocks of network 0 come first, then those of network 1, and so on, so
    ``B = sum_i ceil(K_i / LANES)`` with K_i the robots running network i. The k-th robot
    of network i is lane ``k % LANES`` of block ``sum_{i' < i} ceil(K_i' / 8) + k // 8``
    (:func:`robot_slots`). The D rows of a block are a ring: ``p = history[b, 0,
    max_neurons, 0]`` (the block's phase, a small whole number) says that the reference's
    row k (row 0 = latest activations, row k = k steps ago) is physical row ``(p + k) %
    D``; a step turns the ring by one (p -> p - 1 mod D) and writes the new row 0 over the
    oldest row, instead of copying every row down. So robot r's reference ``(D, N_i)``
    history is ``history[b, (p + arange(D)) % D, :N_i, lane]`` (:func:`robot_history`).
    The activations of one source neuron j in one row for all robots of a block are
    adjacent in memory: for a connection j -> n the kernels load ``history[b, row, j,
    0:8]`` (one cache line, one vector load) instead of gathering 8 far-apart values.
    The layout depends on ``robot_net``: a history goes with the ``robot_net`` it was made
    for (the one the step functions are then given).
"""

from __future__ import annotations

import weakref
from dataclasses import dataclass
from typing import Any

import numpy as np

from evbots.networks.genome import Network, NetworkError
from evbots.networks.reference import history_rows

__all__ = [
    "PackedPopulation",
    "pack_population",
    "precision_dtypes",
    "aligned_zeros",
    "new_history",
    "reset_history",
    "robot_slots",
    "robot_history",
]


@dataclass(frozen=True, eq=False)
class PackedPopulation:
    """Flat arrays of a population (layout in the module docstring)."""

    n_networks: int
    n_inputs: int
    rows: int
    max_neurons: int
    neuron_ptr: np.ndarray
    types: np.ndarray
    delays: np.ndarray
    bias: np.ndarray
    conn_ptr: np.ndarray
    conn_split: np.ndarray
    conn_src: np.ndarray
    conn_w: np.ndarray
    out_idx: np.ndarray
    n_neurons: np.ndarray

    def kernel_args(self, precision: str = "exact") -> tuple:
        """The arrays in the order the compiled kernels take them (before ``n_inputs``); in
        the ``fast`` precision the biases and weights as float32 (:func:`precision_dtypes`)."""
        if precision != "exact":
            _, ftype = precision_dtypes(precision)
            args = self.kernel_args()
            return (*args[:3], args[3].astype(ftype), *args[4:7], args[7].astype(ftype),
                    *args[8:])
        return (
            self.neuron_ptr,
            self.types,
            self.delays,
            self.bias,
            self.conn_ptr,
            self.conn_split,
            self.conn_src,
            self.conn_w,
            self.out_idx,
            self.n_inputs,
        )

    def check(self, robot_net: np.ndarray, inputs: np.ndarray, history: np.ndarray) -> None:
        """Validate the per-robot arrays once, at the boundary (the kernels trust them)."""
        R = robot_net.shape[0]
        bad = R > 0 and (robot_net.min() < 0 or robot_net.max() >= self.n_networks)
        if robot_net.ndim != 1 or bad:
            raise NetworkError(f"robot_net must be 1-d with values in 0..{self.n_networks - 1}")
        if inputs.shape != (R, self.n_inputs):
            raise NetworkError(f"inputs must have shape ({R}, {self.n_inputs}), got {inputs.shape}")
        shape = history_shape(self, robot_net)
        if history.shape != shape or history.dtype != np.float64:
            raise NetworkError(
                f"history must be float64 of shape {shape} (new_history), "
                f"got {history.dtype} {history.shape}"
            )
        if not history.flags.c_contiguous:
            raise NetworkError("history must be C-contiguous")

    def step(
        self,
        inputs: np.ndarray,
        history: np.ndarray,
        robot_net: np.ndarray,
        active: np.ndarray | None = None,
        parallel: bool = True,
    ) -> np.ndarray:
        """Advance every active robot by one step; return raw outputs, shape (R, 2).

        Robot r runs network ``robot_net[r]`` on ``inputs[r]`` (shape (R, L)) with its own
        history (in ``history`` = ``new_history(self, robot_net)``, updated in place).
        Inactive robots keep their history and get output 0.0. ``parallel`` picks the
        prange kernel (default) or the serial one.
        """
        # local: it loads the compiled network (0.06 s), needed only here
        from evbots.networks.compiled import step_population, step_population_serial

        robot_net = np.ascontiguousarray(robot_net, dtype=np.int64)
        inputs = np.ascontiguousarray(inputs, dtype=np.float64)
        self.check(robot_net, inputs, history)
        R = robot_net.shape[0]
        act = (
            np.ones(R, dtype=np.bool_)
            if active is None
            else np.ascontiguousarray(active, dtype=np.bool_)
        )
        if act.shape != (R,):
            raise NetworkError(f"active must have shape ({R},), got {act.shape}")
        out = np.zeros((R, 2))
        fn = step_population if parallel else step_population_serial
        fn(*self.kernel_args(), robot_net, inputs, history, out, act)
        return out


#: Each network's part of the packed arrays (:func:`_network_part`), kept while the
#: (immutable) network lives: in evolution the survivors and the elite of a generation are
#: packed again in the next one, and only the new offspring are converted.
_PARTS: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()


def _network_part(net: Network) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray,
                                         np.ndarray]:
    """(incoming count per neuron, feedforward count per neuron, source offsets, weights,
    biases) of one network, cached for its lifetime (a network is immutable). The source
    offsets are uint16 when the network's own offsets fit (N <= 1023), else uint32."""
    part = _PARTS.get(net)
    if part is None:
        # local: it loads the compiled network (0.06 s), needed only here
        from evbots.networks.compiled import sparse_rows

        count, split, src, w = sparse_rows(net.mask, net.weights)
        if (net.n_neurons + 1) * 64 <= 2**16:
            src = src.astype(np.uint16)
        part = (count, split, src, w, np.ascontiguousarray(net.weights[:, -1]))
        _PARTS[net] = part
    return part


def precision_dtypes(precision: str) -> tuple[type[np.floating], type[np.floating]]:
    """``(history dtype, biases' and weights' dtype)`` of a precision (docs/speed.md, "Fast
    precision"): float64 for ``exact``, float32 for ``fast``."""
    if precision == "exact":
        return np.float64, np.float64
    if precision == "fast":
        return np.float32, np.float32
    raise ValueError(f"precision must be 'exact' or 'fast', got {precision!r}")


def pack_population(networks: list[Network]) -> PackedPopulation:
    """Pack networks (all with the same number of inputs) into a :class:`PackedPopulation`."""
    if not networks:
        raise NetworkError("cannot pack an empty population")
    L = networks[0].n_inputs
    if any(net.n_inputs != L for net in networks):
        raise NetworkError("all networks of a population must have the same number of inputs")
    sizes = np.array([net.n_neurons for net in networks], dtype=np.int64)
    neuron_ptr = np.zeros(len(networks) + 1, dtype=np.int64)
    np.cumsum(sizes, out=neuron_ptr[1:])
    parts = [_network_part(net) for net in networks]
    count = np.concatenate([p[0] for p in parts])
    conn_ptr = np.zeros(count.size + 1, dtype=np.int64)
    np.cumsum(count, out=conn_ptr[1:])
    # uint16 offsets (2 bytes a connection) while every source fits, else uint32
    src_type = np.uint16 if (sizes.max() + 1) * 64 <= 2**16 else np.uint32
    return PackedPopulation(
        n_networks=len(networks),
        n_inputs=L,
        rows=max(history_rows(net.tau_max) for net in networks),
        max_neurons=int(sizes.max()),
        neuron_ptr=neuron_ptr,
        types=np.concatenate([net.types for net in networks]),
        delays=np.concatenate([net.delays for net in networks]),
        bias=np.concatenate([p[4] for p in parts]),
        conn_ptr=conn_ptr,
        conn_split=conn_ptr[:-1] + np.concatenate([p[1] for p in parts]),
        conn_src=np.concatenate([p[2] for p in parts], dtype=src_type),
        conn_w=np.concatenate([p[3] for p in parts]),
        out_idx=np.stack([[*net.outputs, _nearness_end(net)] for net in networks]),
        n_neurons=sizes,
    )


def _nearness_end(net: Network) -> int:
    """1 + the highest input of type ``nearness`` of ``net`` (0 if it has none)."""
    near = net.nearness_inputs()
    return int(near[-1]) + 1 if near.size else 0


def history_shape(packed: PackedPopulation, robot_net: np.ndarray) -> tuple[int, int, int, int]:
    """``(B, rows, max_neurons + 1, LANES)``: the shape of the history of these robots."""
    # local: it loads the compiled network (0.06 s), needed only here
    from evbots.networks.lane_ir import LANES

    rn = np.asarray(robot_net, dtype=np.int64).reshape(-1)
    counts = np.bincount(rn, minlength=packed.n_networks) if rn.size else np.zeros(1, int)
    blocks = int(((counts + LANES - 1) // LANES).sum())
    return (blocks, packed.rows, packed.max_neurons + 1, LANES)


def new_history(packed: PackedPopulation, robot_net: np.ndarray) -> np.ndarray:
    """Zero histories for the R robots of ``robot_net``, shape (B, rows, max_neurons + 1,
    8) float64, C-contiguous (layout in the module docstring), its data 64-byte aligned so
    that each row of a block (8 lanes) is one cache line."""
    return aligned_zeros(history_shape(packed, robot_net))


def aligned_zeros(shape: tuple[int, ...], dtype: Any = np.float64) -> np.ndarray:
    """Zeros of ``shape`` (float64, or ``dtype``: float32 for the fast precision),
    C-contiguous, the data 64-byte aligned (a history row of a block, LANES float64, is
    then one cache line)."""
    size = int(np.prod(shape))
    item = np.dtype(dtype).itemsize
    buf = np.zeros(size + 64 // item, dtype=dtype)
    off = (-buf.ctypes.data % 64) // item
    return buf[off : off + size].reshape(shape)


def robot_slots(packed: PackedPopulation, robot_net: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``(block, lane)``, each shape (R,) int64: where robot r's history lives."""
    # local: it loads the compiled network (0.06 s), needed only here
    from evbots.networks.compiled import robot_blocks

    rn = np.ascontiguousarray(robot_net, dtype=np.int64)
    R = rn.shape[0]
    block = np.full(R, -1, dtype=np.int64)
    lane = np.full(R, -1, dtype=np.int64)
    if R:
        _, lanes = robot_blocks(rn, packed.n_networks)
        b, ln = np.nonzero(lanes >= 0)
        block[lanes[b, ln]] = b
        lane[lanes[b, ln]] = ln
    return block, lane


def robot_history(
    packed: PackedPopulation, history: np.ndarray, robot_net: np.ndarray, robot: int
) -> np.ndarray:
    """Robot ``robot``'s history as the reference's ``(D, N)`` array (a copy; row 0 =
    latest)."""
    block, lane = robot_slots(packed, robot_net)
    b = block[robot]
    N = int(packed.n_neurons[int(np.asarray(robot_net)[robot])])
    D = history.shape[1]
    phase = int(history[b, 0, packed.max_neurons, 0])
    return history[b, (phase + np.arange(D)) % D, :N, lane[robot]]


def reset_history(
    packed: PackedPopulation,
    history: np.ndarray,
    robot_net: np.ndarray,
    robots: np.ndarray | slice | None = None,
) -> None:
    """Zero the histories of some robots (all if None) in place, e.g. at game start."""
    if robots is None:
        history[...] = 0.0
        return
    block, lane = robot_slots(packed, robot_net)
    history[block[robots], :, : packed.max_neurons, lane[robots]] = 0.0
