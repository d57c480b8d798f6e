"""Drive-and-turn initial networks (``network.steering = "drive_turn"``, docs/networks.md
"Drive and turn"): the wheels read two units alone, left = D - T and right = D + T, so a
turn's sign is one unit's; the rest of the network is Table 5.2's draw; the wiring comes
with every initial network of a run, and the default runs are unchanged."""

from __future__ import annotations

import json

import numpy as np
import pytest
from pydantic import ValidationError

from evbots import limits
from evbots.evolution.config import EvolutionConfig, NetworkConfig
from evbots.evolution.genomes import NetworkOps
from evbots.networks import BOUNDED, initial_network
from evbots.networks import reference as ref


def test_the_wheels_read_drive_minus_turn_and_drive_plus_turn_alone():
    net = initial_network(np.random.default_rng(3), n_inputs=151, output_type=BOUNDED,
                          drive_turn=True)
    net.validate()
    n = net.n_neurons
    assert n == 151 + 60 + 4 and net.outputs.tolist() == [n - 2, n - 1]
    assert net.types[n - 4:].tolist() == [BOUNDED] * 4
    assert [net.sources(k).tolist() for k in (n - 2, n - 1)] == [[n - 4, n - 3]] * 2
    assert net.weights[n - 2, [n - 4, n - 3]].tolist() == [1.0, -1.0]
    assert net.weights[n - 1, [n - 4, n - 3]].tolist() == [1.0, 1.0]
    assert not net.mask[n - 2:, n].any()  # the wheels have no bias
    # drive and turn drew their connections as wheel neurons do: from most of the network
    assert net.mask[n - 4, :n].sum() > 100 and net.mask[n - 3, :n].sum() > 100


def test_the_commands_are_the_clipped_sum_and_difference_of_drive_and_turn():
    net = initial_network(np.random.default_rng(4), n_inputs=12, n_internal=6,
                          output_type=BOUNDED, weight_range=3.0, drive_turn=True)
    h = ref.new_history(net)
    n = net.n_neurons
    for x in np.random.default_rng(5).random((40, 12)):
        left, right = ref.step(net, x, h)
        d, t = h[0, n - 4], h[0, n - 3]
        assert left == min(1.0, max(-1.0, d - t)) and right == min(1.0, max(-1.0, d + t))
    # the turn unit's sign alone says which way: its bias pushed up, then down
    turns = []
    for bias in (5.0, -5.0):
        w = net.weights.copy()
        w[n - 3, n] = bias
        hb = ref.new_history(net)
        left, right = ref.step(net.replace(weights=w), np.full(12, 0.5), hb)
        turns.append(right - left)
    assert turns[0] > 0 > turns[1]  # left turn (right wheel faster), then right turn


def test_the_rest_of_the_network_is_table_5_2s_draw_with_two_more_internal_neurons():
    a = initial_network(np.random.default_rng(6), n_inputs=20, n_internal=8,
                        output_type=BOUNDED, drive_turn=True)
    b = initial_network(np.random.default_rng(6), n_inputs=20, n_internal=10,
                        output_type=BOUNDED)
    n = a.n_neurons
    assert np.array_equal(a.weights[:n - 2], b.weights[:n - 2])
    assert np.array_equal(a.mask[:n - 2], b.mask[:n - 2])


def test_a_runs_initial_population_is_wired_so_and_the_default_config_json_is_unchanged():
    cfg = EvolutionConfig(network=NetworkConfig(steering="drive_turn"), task="ctf-stall")
    ops = NetworkOps.from_config(cfg.network, cfg.mutation, n_inputs=151)
    net = ops.initial(np.random.default_rng(7))
    n = net.n_neurons
    assert [net.sources(k).tolist() for k in net.outputs] == [[n - 4, n - 3]] * 2
    assert cfg.to_json()["network"]["steering"] == "drive_turn"
    assert "steering" not in EvolutionConfig().to_json()["network"]
    assert EvolutionConfig.model_validate(json.loads(json.dumps(cfg.to_json()))) == cfg
    wheels = NetworkOps.from_config(NetworkConfig(), cfg.mutation, n_inputs=151)
    assert len(wheels.initial(np.random.default_rng(7)).sources(n - 3)) > 2  # a wheel row


def test_the_neuron_bound_counts_drive_and_turn():
    room = limits.MAX_NEURONS - limits.NETWORK_INPUTS_AND_OUTPUTS - 60  # ctf, 60 internal
    EvolutionConfig(generations=room)  # fits exactly with Table 5.2's wiring
    with pytest.raises(ValidationError, match="could grow to"):
        EvolutionConfig(generations=room, network=NetworkConfig(steering="drive_turn"))
