"""Bounded output units (the ``network.output_unit = "bounded"`` reading): commands are
produced in [-1, 1], the compiled kernel equals the reference exactly, and the initial
networks differ from Table 5.2's only in the two output types."""

from __future__ import annotations

import numpy as np

from evbots.networks import BOUNDED, LINEAR, initial_network, new_history, pack_population
from evbots.networks import reference as ref
from evbots.networks.files import load_networks, save_networks


def _bounded_nets(seed: int) -> list:
    rng = np.random.default_rng(seed)
    nets = []
    for k in range(3):
        net = initial_network(rng, n_inputs=6, n_internal=5 + 3 * k, output_type=BOUNDED,
                              weight_range=4.0)  # large weights: the sums leave [-1, 1]
        nets.append(net)
    return nets


def test_bounded_outputs_saturate_at_the_motor_range_and_compiled_equals_reference():
    nets = _bounded_nets(0)
    robot_net = np.array([0, 1, 2, 0, 1, 2, 2, 2, 2, 2, 2])
    xs = np.random.default_rng(1).random((30, robot_net.size, 6))
    hist_ref = [ref.new_history(nets[i]) for i in robot_net]
    packed = pack_population(nets)
    hist = new_history(packed, robot_net)
    saturated = 0
    for x in xs:
        want = np.array([ref.step(nets[i], x[r], hist_ref[r]) for r, i in enumerate(robot_net)])
        got = packed.step(x, hist, robot_net, parallel=False)
        assert np.array_equal(got, want)
        assert np.all(np.abs(got) <= 1.0)
        saturated += int(np.sum(np.abs(got) == 1.0))
    assert saturated > 0  # the clip was exercised, not only in-range sums


def test_a_bounded_unit_is_the_clipped_linear_unit():
    rng = np.random.default_rng(3)
    lin = initial_network(rng, n_inputs=6, n_internal=0, weight_range=5.0)
    types = lin.types.copy()
    types[lin.outputs] = BOUNDED
    bnd = lin.replace(types=types)
    for x in np.random.default_rng(4).random((10, 6)):
        u = ref.step(lin, x, ref.new_history(lin))
        assert np.array_equal(ref.step(bnd, x, ref.new_history(bnd)), np.clip(u, -1.0, 1.0))


def test_initial_bounded_network_has_the_same_draws_as_table_5_2(tmp_path):
    a = initial_network(np.random.default_rng(7))
    b = initial_network(np.random.default_rng(7), output_type=BOUNDED)
    assert np.array_equal(a.weights, b.weights) and np.array_equal(a.mask, b.mask)
    assert list(a.types[a.outputs]) == [LINEAR, LINEAR]
    assert list(b.types[b.outputs]) == [BOUNDED, BOUNDED]
    save_networks(tmp_path / "b.evb", [b])
    (back,) = load_networks(tmp_path / "b.evb")
    assert list(back.types[back.outputs]) == [BOUNDED, BOUNDED]
