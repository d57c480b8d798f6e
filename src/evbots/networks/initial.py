"""Builders of networks: Table 5.2, the perceptron of Fig 3.3, the time-delay nets of 3.2.1.

Every builder returns an ordinary :class:`~evbots.networks.genome.Network`, so all of them
run on the same reference and compiled update (docs/networks.md, "built with the same machinery").

* :func:`initial_network` -- the initial population member of Table 5.2: 150 inputs,
  60 internal sigmoid neurons, 2 linear outputs (the last two neurons), every possible
  feedforward connection present with probability 0.6, every possible feedback
  connection with probability 0.2, a bias on every non-input neuron, all weights
  U(-1, 1), all delays 0. Possible connections are the rows n >= L of W (see
  :mod:`~evbots.networks.genome`): 11,191 feedforward and 1,953 feedback pairs, so about
  6,715 + 391 connections and 62 biases, about 7,170 weights.
* :func:`perceptron` -- Fig 3.3: inputs, one fully connected sigmoid hidden layer, two
  linear outputs (eq 3.2-3.4); no biases by default, as eq 3.2 has none.
* :func:`time_delay_network` -- 3.2.1: 1-3 hidden sigmoid layers, every connection
  duplicated at delays 1..T, optional recurrence (see the function for the exact layout).
* :func:`random_network` -- arbitrary mixed-type, delayed, recurrent networks, for tests
  and benchmarks of the generalised architecture.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from evbots.networks.genome import (
    BOUNDED,
    INPUT,
    LINEAR,
    NEARNESS,
    RADIAL,
    SIGMOID,
    STEP,
    TAU_MAX,
    Network,
    NetworkError,
)

__all__ = [
    "TABLE_5_2",
    "initial_network",
    "perceptron",
    "time_delay_network",
    "TimeDelayNetwork",
    "random_network",
    "possible_connections",
]

#: Parameters of the initial networks (Table 5.2).
TABLE_5_2 = {
    "n_inputs": 150,
    "n_internal": 60,
    "feedforward_p": 0.6,
    "feedback_p": 0.2,
    "weight_range": 1.0,
}


def possible_connections(n_neurons: int, n_inputs: int) -> tuple[np.ndarray, np.ndarray]:
    """Boolean (N, N) masks of the possible feedforward and feedback connections.

    Row n, column j stands for j -> n. Feedforward: n >= L and j < n. Feedback: n >= L
    and j >= n (self included). Nothing enters an input neuron.
    """
    n = np.arange(n_neurons)[:, None]
    j = np.arange(n_neurons)[None, :]
    rows = n >= n_inputs
    return rows & (j < n), rows & (j >= n)


def initial_network(
    rng: np.random.Generator,
    n_inputs: int = 150,
    n_internal: int = 60,
    feedforward_p: float = 0.6,
    feedback_p: float = 0.2,
    weight_range: float = 1.0,
    generation: int = 0,
    tau_max: int = TAU_MAX,
    output_type: int = LINEAR,
    drive_turn: bool = False,
    nearness: np.ndarray | None = None,
) -> Network:
    """An initial network of Table 5.2 (defaults are the table's values).

    Order: inputs ``0..L-1``, internal sigmoid neurons ``L..L+n_internal-1``, then the two
    outputs (left, right wheel), linear as in Table 5.2 or of ``output_type`` (``BOUNDED``
    for commands produced in range; the random draws do not depend on it). Connection
    draws: one uniform number per (n, j) pair of the non-input rows, then one U(-w, w)
    per entry of W; biases on every non-input neuron; delays 0; birth = ``generation``.

    ``drive_turn`` (not the dissertation's: docs/networks.md, "Drive and turn"): two more
    neurons of ``output_type`` before the outputs, *drive* ``D`` and *turn* ``T``, drawn
    as the outputs are drawn otherwise (the network is drawn with ``n_internal + 2``
    internal neurons and those two rows become ``D`` and ``T``); each output then has
    exactly two connections and no bias: left = ``D - T``, right = ``D + T`` (weights
    +1, -1 and +1, +1), so one unit's sign steers either way. Mutation treats them as any
    internal neuron and connection.

    ``nearness`` (not the dissertation's: docs/networks.md, "Nearness inputs"): a bool
    ``(n_inputs,)`` mask of the inputs given the unit type ``nearness`` (they hold
    ``1 - x`` for the sensor value ``x``); the random draws do not depend on it.
    """
    if drive_turn:
        net = initial_network(rng, n_inputs, n_internal + 2, feedforward_p, feedback_p,
                              weight_range, generation, tau_max, output_type,
                              nearness=nearness)
        return _drive_turn(net, output_type)
    n = n_inputs + n_internal + 2
    ff, fb = possible_connections(n, n_inputs)
    draw = rng.random((n, n))
    conn = (ff & (draw < feedforward_p)) | (fb & (draw < feedback_p))
    mask = np.zeros((n, n + 1), dtype=bool)
    mask[:, :n] = conn
    mask[n_inputs:, n] = True
    weights = rng.uniform(-weight_range, weight_range, size=(n, n + 1)) * mask
    types = np.full(n, SIGMOID, dtype=np.int8)
    types[:n_inputs] = INPUT
    if nearness is not None:
        near = np.asarray(nearness, dtype=bool)
        if near.shape != (n_inputs,):
            raise NetworkError(f"nearness must be a mask of the {n_inputs} inputs")
        types[:n_inputs][near] = NEARNESS
    if output_type not in (LINEAR, BOUNDED):
        raise NetworkError("output_type must be LINEAR or BOUNDED")
    types[-2:] = output_type
    return Network(
        n_inputs=n_inputs,
        types=types,
        delays=np.zeros(n, dtype=np.int8),
        outputs=np.array([n - 2, n - 1]),
        birth=np.full(n, generation, dtype=np.int32),
        weights=np.where(mask, weights, 0.0),
        mask=mask,
        tau_max=tau_max,
    )


def _drive_turn(net: Network, output_type: int) -> Network:
    """``net`` with its last two internal neurons made drive and turn units of
    ``output_type`` and its outputs wired to them alone (:func:`initial_network`)."""
    n = net.n_neurons
    d, t = n - 4, n - 3
    types = net.types.copy()
    types[[d, t]] = output_type
    mask = net.mask.copy()
    mask[n - 2:, :] = False
    mask[n - 2:, [d, t]] = True
    weights = np.where(mask, net.weights, 0.0)
    weights[n - 2, [d, t]] = 1.0, -1.0  # left wheel: drive - turn
    weights[n - 1, [d, t]] = 1.0, 1.0  # right wheel: drive + turn
    return net.replace(types=types, mask=mask, weights=weights)


@dataclass(frozen=True, eq=False)
class TimeDelayNetwork:
    """A layered time-delay network (3.2.1) and the labels eq 3.11-3.14 need.

    ``layer[k]`` is the layer of neuron k (0 inputs, 1..M hidden and output layers, -1 a
    delay-line unit). For every entry of W (shape (N, N + 1)): ``level_m`` the layer m of
    the receiving neuron, ``level_t`` the delay level t, ``level_s`` the recurrence level
    s (0 feedforward), all -1 where no connection exists; ``evolvable`` is True for the
    weights of eq 3.12 (False for the fixed unit weights feeding delay-line units).
    """

    network: Network
    layer: np.ndarray
    level_m: np.ndarray
    level_t: np.ndarray
    level_s: np.ndarray
    evolvable: np.ndarray


def time_delay_network(
    rng: np.random.Generator,
    n_inputs: int,
    hidden: Sequence[int],
    n_delays: int = 2,
    recurrence: int = 0,
    output_type: int = LINEAR,
    bias: bool = True,
    weight_scale: Callable[[int, int, int], float] | None = None,
    generation: int = 0,
    tau_max: int = TAU_MAX,
) -> TimeDelayNetwork:
    """A layered time-delay network of 3.2.1 (eq 3.8-3.11), as a generalised network.

    Layers: 0 the inputs, 1..M-1 the ``hidden`` sigmoid layers (1-3 in 3.2.1), M the two
    outputs (``output_type`` sigmoid or linear). Every feedforward connection from layer
    m-1 to layer m exists at delay level t = 0 (the source's current value) and is
    duplicated at levels t = 1..T (``n_delays``), seeing the source t steps ago. With
    ``recurrence`` S >= 1, layer m also receives feedback from layer m + s - 1 for
    s = 1..S (s = 1: its own layer, self included, as in Elman nets; s = 2: the next
    layer, e.g. outputs to the last hidden layer as in Jordan nets), at levels t = 0..T,
    seeing the source t + 1 steps ago (one step is the least delay of a loop).

    **Representation decision.** A neuron of docs/networks.md has one delay, so a connection is
    duplicated at lag k through a *delay-line unit*: a linear neuron with one fixed
    unit-weight connection from the source and no bias, placed in a block right after
    the inputs, with delay tau = k for an input source (it reads the input k rows back)
    and tau = k - 1 for a hidden or output source (that source comes later in the update
    order, so eq 4.8 reads it one row further back). The consumer reads the delay-line
    unit's current value. Lags need ``tau <= tau_max``. Delay-line units are shared by all
    consumers of the same (source, lag); their weights are not evolvable.

    Weights follow eq 3.11, ``w = R * weight_scale(m, t, s)`` with R ~ U(-1, 1) (the
    default scale is 1, i.e. U(-1, 1)); biases use ``weight_scale(m, 0, 0)``.
    """
    hidden = [int(h) for h in hidden]
    if not hidden or min(hidden) < 1:
        raise NetworkError("time_delay_network needs at least one non-empty hidden layer")
    if n_delays < 0 or recurrence < 0:
        raise NetworkError("n_delays and recurrence must be >= 0")
    if output_type not in (SIGMOID, LINEAR):
        raise NetworkError("output_type must be SIGMOID or LINEAR (3.2.1)")
    if n_delays > tau_max:
        raise NetworkError(f"n_delays={n_delays} exceeds tau_max={tau_max}")
    scale = weight_scale or (lambda m, t, s: 1.0)
    sizes = [n_inputs, *hidden, 2]
    n_layers = len(sizes) - 1  # M

    # (consumer layer m, source layer l, delay level t, recurrence level s, lag)
    links: list[tuple[int, int, int, int, int]] = []
    for m in range(1, n_layers + 1):
        for t in range(n_delays + 1):
            links.append((m, m - 1, t, 0, t))
            for s in range(1, recurrence + 1):
                if m + s - 1 <= n_layers:
                    links.append((m, m + s - 1, t, s, t + 1))
    # Delay-line units needed: one per (source layer, lag >= 1), one per source neuron.
    lags = sorted({(l, lag) for (_, l, _, _, lag) in links if lag >= 1})
    n_lines = sum(sizes[l] for (l, _) in lags)
    first: dict[int, int] = {0: 0}
    pos = n_inputs + n_lines
    for l in range(1, n_layers + 1):
        first[l] = pos
        pos += sizes[l]
    n = pos
    line_first: dict[tuple[int, int], int] = {}
    p = n_inputs
    for key in lags:
        line_first[key] = p
        p += sizes[key[0]]

    types = np.full(n, SIGMOID, dtype=np.int8)
    types[:n_inputs] = INPUT
    types[n_inputs : n_inputs + n_lines] = LINEAR
    types[first[n_layers] :] = output_type
    delays = np.zeros(n, dtype=np.int8)
    layer = np.full(n, -1, dtype=np.int8)
    layer[:n_inputs] = 0
    for l in range(1, n_layers + 1):
        layer[first[l] : first[l] + sizes[l]] = l
    mask = np.zeros((n, n + 1), dtype=bool)
    weights = np.zeros((n, n + 1))
    lm, lt, ls = (np.full((n, n + 1), -1, dtype=np.int8) for _ in range(3))
    evolvable = np.zeros((n, n + 1), dtype=bool)

    for (l, lag), start in line_first.items():
        for i in range(sizes[l]):
            d, src = start + i, first[l] + i
            delays[d] = lag if l == 0 else lag - 1
            mask[d, src] = True
            weights[d, src] = 1.0
    for m, l, t, s, lag in links:
        for a in range(sizes[m]):
            dst = first[m] + a
            for b in range(sizes[l]):
                src = first[l] + b
                if lag >= 1 and not (s >= 1 and t == 0 and src >= dst):
                    src = line_first[(l, lag)] + b
                mask[dst, src] = True
                weights[dst, src] = rng.uniform(-1.0, 1.0) * scale(m, t, s)
                lm[dst, src], lt[dst, src], ls[dst, src] = m, t, s
                evolvable[dst, src] = True
    if bias:
        for m in range(1, n_layers + 1):
            for a in range(sizes[m]):
                dst = first[m] + a
                mask[dst, n] = True
                weights[dst, n] = rng.uniform(-1.0, 1.0) * scale(m, 0, 0)
                lm[dst, n], lt[dst, n], ls[dst, n] = m, 0, 0
                evolvable[dst, n] = True
    if max(delays.tolist()) > tau_max:
        raise NetworkError(f"lags up to {n_delays + 1} need tau_max >= {int(delays.max())}")
    net = Network(
        n_inputs=n_inputs,
        types=types,
        delays=delays,
        outputs=np.array([first[n_layers], first[n_layers] + 1]),
        birth=np.full(n, generation, dtype=np.int32),
        weights=weights,
        mask=mask,
        tau_max=tau_max,
    )
    return TimeDelayNetwork(net, layer, lm, lt, ls, evolvable)


def perceptron(
    rng: np.random.Generator,
    n_inputs: int,
    n_hidden: int,
    bias: bool = False,
    weight_range: float = 1.0,
    generation: int = 0,
) -> Network:
    """The single-hidden-layer perceptron of Fig 3.3 (eq 3.2-3.4).

    Every input feeds every sigmoid hidden neuron, every hidden neuron feeds both linear
    outputs; weights U(-weight_range, weight_range) ("small random numbers", 3.1.3 --
    pass a small ``weight_range``); no biases unless ``bias`` (eq 3.2 has none). This is
    :func:`time_delay_network` with one hidden layer, T = 0 and no recurrence.
    """
    return time_delay_network(
        rng,
        n_inputs,
        [n_hidden],
        n_delays=0,
        recurrence=0,
        output_type=LINEAR,
        bias=bias,
        weight_scale=lambda m, t, s: weight_range,
        generation=generation,
    ).network


def random_network(
    rng: np.random.Generator,
    n_inputs: int,
    n_internal: int,
    feedforward_p: float = 0.6,
    feedback_p: float = 0.2,
    type_p: Sequence[float] = (0.4, 0.2, 0.2, 0.2),
    delay_p: float = 0.5,
    bias_p: float = 0.8,
    tau_max: int = TAU_MAX,
    generation: int = 0,
) -> Network:
    """An arbitrary generalised network: mixed types, random delays, feedback, outputs.

    Non-input types are drawn from (sigmoid, linear, step, radial) with ``type_p``; each
    non-input neuron gets a delay U{1..tau_max} with probability ``delay_p`` (else 0) and
    a bias with probability ``bias_p``; the two outputs are two random non-input neurons.
    """
    n = n_inputs + n_internal + 2
    ff, fb = possible_connections(n, n_inputs)
    draw = rng.random((n, n))
    mask = np.zeros((n, n + 1), dtype=bool)
    mask[:, :n] = (ff & (draw < feedforward_p)) | (fb & (draw < feedback_p))
    mask[n_inputs:, n] = rng.random(n - n_inputs) < bias_p
    weights = np.where(mask, rng.uniform(-1.0, 1.0, size=(n, n + 1)), 0.0)
    types = np.full(n, INPUT, dtype=np.int8)
    codes = np.array([SIGMOID, LINEAR, STEP, RADIAL], dtype=np.int8)
    p = np.asarray(type_p, dtype=float)
    types[n_inputs:] = rng.choice(codes, size=n - n_inputs, p=p / p.sum())
    delays = np.zeros(n, dtype=np.int8)
    if tau_max > 0:
        has = rng.random(n - n_inputs) < delay_p
        delays[n_inputs:] = np.where(has, rng.integers(1, tau_max + 1, size=n - n_inputs), 0)
    outputs = rng.choice(np.arange(n_inputs, n), size=2, replace=False)
    return Network(
        n_inputs=n_inputs,
        types=types,
        delays=delays,
        outputs=outputs,
        birth=np.full(n, generation, dtype=np.int32),
        weights=weights,
        mask=mask,
        tau_max=tau_max,
    )
