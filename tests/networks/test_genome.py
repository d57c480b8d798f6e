"""The Network dataclass: validation, immutability and counts (docs/networks.md)."""

from __future__ import annotations

import numpy as np
import pytest

from evbots.networks import LINEAR, RADIAL, SIGMOID, Network, NetworkError, initial_network
from evbots.networks.initial import possible_connections


def small() -> Network:
    return initial_network(np.random.default_rng(0), n_inputs=3, n_internal=2)


def test_possible_connections_exclude_inputs_and_split_at_the_diagonal():
    ff, fb = possible_connections(212, 150)
    assert ff.sum() == 11191  # sum over n = 150..211 of n
    assert fb.sum() == 1953  # sum over n = 150..211 of 212 - n
    assert not ff[:150].any() and not fb[:150].any()
    assert fb[150, 150] and not ff[150, 150]  # self connection is feedback
    assert not (ff & fb).any()


def test_arrays_are_read_only_and_independent_of_the_callers_arrays():
    net = small()
    for name in ("types", "delays", "outputs", "birth", "weights", "mask"):
        with pytest.raises(ValueError):
            getattr(net, name)[0] = 1
    weights = net.weights.copy()
    other = net.replace(weights=weights)
    weights[4, 0] = 123.0  # the caller's array stays writeable and unshared
    assert other.weights[4, 0] == net.weights[4, 0] != 123.0


@pytest.mark.parametrize(
    "change, message",
    [
        (lambda a: a.update(delays=a["delays"][:-1]), "delays must have shape"),
        (lambda a: a.update(weights=a["weights"][:, :-1]), "weights must have shape"),
        (lambda a: a["types"].__setitem__(0, SIGMOID), "type 'input'"),
        (lambda a: a["types"].__setitem__(4, 9), "invalid type codes"),
        (lambda a: a["delays"].__setitem__(4, 6), "delays must be in 0..5"),
        (lambda a: a["delays"].__setitem__(0, 1), "input neurons must have delay 0"),
        (lambda a: a.update(outputs=np.array([5, 5])), "two distinct"),
        (lambda a: a.update(outputs=np.array([1, 5])), "two distinct"),
        (lambda a: a["weights"].__setitem__((4, 0), np.nan), "finite"),
        (lambda a: a["mask"].__setitem__((0, 1), True), "input neurons cannot"),
        (lambda a: a["mask"].__setitem__((4, 7), False), "outside the connection mask"),
        (lambda a: a.update(n_inputs=7), "0 < n_inputs < n_neurons"),
    ],
)
def test_invalid_networks_are_rejected_with_a_clear_message(change, message):
    net = small()
    a = {
        "n_inputs": net.n_inputs,
        "types": net.types.copy(),
        "delays": net.delays.copy(),
        "outputs": net.outputs.copy(),
        "birth": net.birth.copy(),
        "weights": net.weights.copy(),
        "mask": net.mask.copy(),
    }
    change(a)
    with pytest.raises(NetworkError, match=message):
        Network(**a)


def test_counts_of_a_hand_made_network():
    # 2 inputs, neurons 2 (sigmoid), 3 (radial), 4 (linear); outputs 3 and 4
    mask = np.zeros((5, 6), dtype=bool)
    for n, j in [(2, 0), (2, 1), (3, 2), (3, 3), (4, 3), (2, 4)]:
        mask[n, j] = True
    mask[2, 5] = mask[4, 5] = True
    net = Network(
        n_inputs=2,
        types=[0, 0, SIGMOID, RADIAL, LINEAR],
        delays=[0, 0, 1, 0, 2],
        outputs=[3, 4],
        birth=[0, 0, 0, 3, 7],
        weights=np.where(mask, 0.5, 0.0),
        mask=mask,
    )
    s = net.summary()
    assert (s["inputs"], s["internal"], s["outputs"], s["neurons"]) == (2, 1, 2, 5)
    assert (s["connections"], s["feedforward"], s["feedback"], s["biases"]) == (6, 4, 2, 2)
    assert s["types"] == {"input": 2, "sigmoid": 1, "linear": 1, "step": 0, "radial": 1,
                              "bounded": 0, "nearness": 0}
    assert s["delays"] == {"0": 1, "1": 1, "2": 1}
    assert s["birth_generations"] == [0, 7]
    assert net.sources(2).tolist() == [0, 1, 4]


def test_replace_returns_a_new_validated_network_and_equals_compares_values():
    net = small()
    same = net.replace()
    assert same is not net and same.equals(net)
    other = net.replace(delays=np.r_[net.delays[:-1], 3])
    assert not other.equals(net) and net.delays[-1] == 0
    with pytest.raises(NetworkError):
        net.replace(outputs=np.array([0, 1]))
