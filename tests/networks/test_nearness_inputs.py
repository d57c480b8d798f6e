"""Nearness inputs (``network.inputs = "nearness"``, docs/networks.md "Nearness inputs"):
an input unit of type ``nearness`` holds ``1 - x`` for its sensor value ``x``, in the
reference and the compiled update alike (bit for bit), in both file formats, and in a
run's initial networks exactly where the task's inputs read 1.0 when nothing is sensed."""

from __future__ import annotations

import json

import numpy as np
import pytest
from network_cases import run_reference

from evbots.evolution.config import EvolutionConfig, NetworkConfig
from evbots.evolution.generation import genome_ops_for
from evbots.networks import (
    BOUNDED,
    INPUT,
    Network,
    NetworkError,
    initial_network,
    mutate,
    new_history,
    pack_population,
    random_network,
)
from evbots.networks import reference as ref
from evbots.networks.files import (
    NetworkFileError,
    load_population,
    network_from_json,
    network_to_json,
    save_population,
)
from evbots.networks.genome import NEARNESS
from evbots.networks.packed import robot_history
from evbots.tasks import get_task


def with_nearness(net: Network, inputs) -> Network:
    types = net.types.copy()
    types[list(inputs)] = NEARNESS
    return net.replace(types=types)


def test_a_nearness_input_holds_one_minus_the_reading_and_the_others_the_reading():
    plain = random_network(np.random.default_rng(1), 5, 7, delay_p=0.5)
    near = with_nearness(plain, [0, 3])
    xs = np.random.default_rng(2).random((30, 5))
    flipped = xs.copy()
    flipped[:, [0, 3]] = 1.0 - flipped[:, [0, 3]]
    h_near, h_plain = ref.new_history(near), ref.new_history(plain)
    for x, y in zip(xs, flipped, strict=True):
        a = ref.step(near, x, h_near)
        b = ref.step(plain, y, h_plain)
        assert np.array_equal(a, b)
        assert h_near[0, 0] == 1.0 - x[0] and h_near[0, 1] == x[1]
    assert np.array_equal(h_near, h_plain)
    # and the inputs really matter: reading distance gives other outputs
    h = ref.new_history(plain)
    assert not np.array_equal(ref.run(plain, xs, h), ref.run(near, xs))


@pytest.mark.parametrize("parallel", [True, False])
def test_the_compiled_update_equals_the_reference_exactly_with_nearness_inputs(parallel):
    rng = np.random.default_rng(3)
    base = [random_network(rng, 6, k, delay_p=0.6) for k in (4, 9, 0, 12, 6)]
    # a mix: none, one, the last input only, all, a middle run
    nets = [base[0], with_nearness(base[1], [2]), with_nearness(base[2], [5]),
            with_nearness(base[3], range(6)), with_nearness(base[4], [1, 2, 3])]
    counts = [9, 4, 1, 8, 3]  # the 8-, 4- and 1-wide paths
    robot_net = np.repeat(np.arange(len(nets)), counts)
    rng.shuffle(robot_net)
    xs = rng.random((25, robot_net.size, 6))
    want, want_hist = run_reference(nets, robot_net, xs)
    packed = pack_population(nets)
    assert packed.out_idx[:, 2].tolist() == [0, 3, 6, 6, 4]
    hist = new_history(packed, robot_net)
    for t, x in enumerate(xs):
        assert np.array_equal(packed.step(x, hist, robot_net, parallel=parallel), want[t])
    for r in range(robot_net.size):
        assert np.array_equal(robot_history(packed, hist, robot_net, r), want_hist[r])


def test_both_file_formats_keep_the_nearness_inputs(tmp_path):
    net = initial_network(np.random.default_rng(4), n_inputs=8, n_internal=3,
                          nearness=np.arange(8) < 5)
    assert net.types[:8].tolist() == [NEARNESS] * 5 + [INPUT] * 3
    obj = network_to_json(net)
    assert obj["nearness_inputs"] == [0, 1, 2, 3, 4]
    assert network_from_json(json.loads(json.dumps(obj))).equals(net)
    plain = initial_network(np.random.default_rng(4), n_inputs=8, n_internal=3)
    assert "nearness_inputs" not in network_to_json(plain)  # other files as before
    save_population(tmp_path / "p.evnet", [net, plain])
    back = load_population(tmp_path / "p.evnet")
    assert back[0].equals(net) and back[1].equals(plain)
    for bad in ([8], [-1], ["0"], 3, [True]):
        obj["nearness_inputs"] = bad
        with pytest.raises(NetworkFileError, match="nearness_inputs") as e:
            network_from_json(obj, "c.json")
        assert "\n" not in str(e.value) and "c.json" in str(e.value)


def test_only_input_neurons_may_be_nearness_units():
    net = random_network(np.random.default_rng(5), 3, 4)
    types = net.types.copy()
    types[4] = NEARNESS
    with pytest.raises(NetworkError, match="invalid type codes"):
        net.replace(types=types)
    with pytest.raises(NetworkError, match="mask of the 3 inputs"):
        initial_network(np.random.default_rng(5), n_inputs=3, nearness=np.ones(4, bool))


def test_the_random_draws_do_not_depend_on_the_input_type():
    a = initial_network(np.random.default_rng(6), n_inputs=151, output_type=BOUNDED)
    b = initial_network(np.random.default_rng(6), n_inputs=151, output_type=BOUNDED,
                        nearness=np.arange(151) < 150, drive_turn=False)
    assert np.array_equal(a.weights, b.weights) and np.array_equal(a.mask, b.mask)
    assert b.types[:151].tolist() == [NEARNESS] * 150 + [INPUT]


@pytest.mark.parametrize(("task", "near"), [("ctf", 150), ("ctf-stall", 150),
                                            ("ctf-trail", 150), ("sound", 150),
                                            ("forage", 180)])
def test_a_runs_initial_networks_read_nearness_where_the_task_rests_at_one(task, near):
    cfg = EvolutionConfig(task=task, network=NetworkConfig(inputs="nearness"))
    ops = genome_ops_for(cfg)
    net = ops.initial(np.random.default_rng(7))
    rest = get_task(task).nothing_sensed()
    n_in = net.n_inputs
    assert n_in == rest.size
    assert np.array_equal(net.types[:n_in] == NEARNESS, rest == 1.0)
    assert int((net.types[:n_in] == NEARNESS).sum()) == near
    # a child keeps its parent's input units (mutation never touches inputs)
    child = mutate(net, np.random.default_rng(8), generation=1)
    assert np.array_equal(child.types[:n_in], net.types[:n_in])
    # what a robot that senses nothing feeds its network: zeros on every input here
    h = ref.new_history(net)
    ref.step(net, rest, h)
    assert not h[0, :n_in].any()


def test_config_json_names_the_inputs_only_when_they_are_nearness():
    cfg = EvolutionConfig(task="ctf-stall", network=NetworkConfig(inputs="nearness"))
    assert cfg.to_json()["network"]["inputs"] == "nearness"
    assert "inputs" not in EvolutionConfig().to_json()["network"]
    assert EvolutionConfig.model_validate(json.loads(json.dumps(cfg.to_json()))) == cfg
    plain = genome_ops_for(EvolutionConfig(task="ctf-stall")).initial(np.random.default_rng(9))
    assert not (plain.types == NEARNESS).any()
