"""The ordered update of eq 4.8: hand-worked cases, and reference == compiled, exactly.

Agreement is checked with exact equality (``np.array_equal``): the compiled kernels do the
reference's operations in the reference's order (see evbots.networks.reference).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from network_cases import mixed_population, run_reference

from evbots.networks import (
    LINEAR,
    RADIAL,
    SIGMOID,
    STEP,
    Network,
    NetworkError,
    initial_network,
    mutate,
    new_history,
    pack_population,
    random_network,
)
from evbots.networks import reference as ref
from evbots.networks.compiled import EMPTY, step_network
from evbots.networks.lane_ir import LANES
from evbots.networks.packed import robot_history


def chain(delay2: int = 0, kind1: int = LINEAR) -> Network:
    """1 input; y1 = f(x + 10 * y2 [feedback]); y2 = y1 + 0.5 * y2 [self]."""
    mask = np.zeros((3, 4), dtype=bool)
    w = np.zeros((3, 4))
    for n, j, v in [(1, 0, 1.0), (1, 2, 10.0), (2, 1, 1.0), (2, 2, 0.5)]:
        mask[n, j], w[n, j] = True, v
    return Network(
        n_inputs=1,
        types=[0, kind1, LINEAR],
        delays=[0, 0, delay2],
        outputs=[1, 2],
        birth=[0, 0, 0],
        weights=w,
        mask=mask,
    )


def test_ordered_update_sees_new_values_before_and_old_values_from_itself_on():
    net = chain()
    h = ref.new_history(net)
    outs = [ref.step(net, np.array([x]), h).tolist() for x in (1.0, 0.0, 0.0)]
    # t0: y1 = 1, y2 = 1; t1: y1 = 10, y2 = 10 + 0.5; t2: y1 = 105, y2 = 105 + 5.25
    assert outs == [[1.0, 1.0], [10.0, 10.5], [105.0, 110.25]]


def test_a_delay_shifts_the_whole_view_into_the_past():
    net = chain(delay2=2)
    xs = [1.0, 2.0, 0.0, 3.0, 0.0, 0.0, 1.0]
    h = ref.new_history(net)
    got = np.array([ref.step(net, np.array([x]), h) for x in xs])
    y1, y2 = {}, {}
    for t, x in enumerate(xs):  # tau(2) = 2: y1 from 2 steps ago, y2 from 3 steps ago
        y1[t] = x + 10 * y2.get(t - 1, 0.0)
        y2[t] = y1.get(t - 2, 0.0) + 0.5 * y2.get(t - 3, 0.0)
    assert got.tolist() == [[y1[t], y2[t]] for t in range(len(xs))]


def test_history_rows_hold_past_activations_inputs_included():
    net = chain()
    h = ref.new_history(net)
    assert h.shape == (7, 3)
    for x in (1.0, 2.0, 3.0):
        ref.step(net, np.array([x]), h)
    assert h[:4, 0].tolist() == [3.0, 2.0, 1.0, 0.0]
    ref.reset(h)
    assert not h.any()


def test_sigmoid_step_and_radial_units_follow_eq_4_4_and_4_5():
    mask = np.zeros((5, 6), dtype=bool)
    w = np.zeros((5, 6))
    for n, j, v in [(2, 0, 0.3), (2, 1, -0.7), (3, 0, 0.3), (3, 1, -0.7), (4, 0, 0.4), (4, 1, 0.9)]:
        mask[n, j], w[n, j] = True, v
    mask[2:, 5] = True
    w[2:, 5] = [0.2, 0.2, 5.0]  # the radial unit's bias (5.0) is unused
    net = Network(
        n_inputs=2,
        types=[0, 0, SIGMOID, STEP, RADIAL],
        delays=[0] * 5,
        outputs=[2, 4],
        birth=[0] * 5,
        weights=w,
        mask=mask,
    )
    x = np.array([0.5, 0.25])
    h = ref.new_history(net)
    ref.step(net, x, h)
    u = 0.3 * 0.5 - 0.7 * 0.25 + 0.2
    assert h[0, 2] == pytest.approx(1 / (1 + math.exp(-u)), rel=1e-15)
    assert u > 0 and h[0, 3] == 1.0
    d2 = (0.4 - 0.5) ** 2 + (0.9 - 0.25) ** 2
    assert h[0, 4] == pytest.approx(math.exp(-d2), rel=1e-15)


@pytest.mark.parametrize("parallel", [True, False])
def test_compiled_population_equals_reference_exactly_for_all_unit_types(population, parallel):
    rng = np.random.default_rng(0)
    # robot counts per net cover the 8-, 4- and 1-wide paths of the kernel
    counts = [13, 4, 1, 9, 3, 8, 2, 5]
    robot_net = np.repeat(np.arange(len(counts)), counts)
    rng.shuffle(robot_net)
    xs = rng.random((40, robot_net.size, 6))
    want, want_hist = run_reference(population, robot_net, xs)
    packed = pack_population(population)
    hist = new_history(packed, robot_net)
    for t, x in enumerate(xs):
        got = packed.step(x, hist, robot_net, parallel=parallel)
        assert np.array_equal(got, want[t]), f"step {t}"
    for r in range(robot_net.size):
        assert np.array_equal(robot_history(packed, hist, robot_net, r), want_hist[r])
    assert np.isfinite(want).all() and np.ptp(want) > 0


def test_batched_equals_one_robot_at_a_time():
    nets = mixed_population(12)
    packed = pack_population(nets)
    robot_net = np.repeat(np.arange(len(nets)), 9)
    rng = np.random.default_rng(1)
    xs = rng.random((25, robot_net.size, 6))
    h_batch = new_history(packed, robot_net)
    # one history block per robot, the robot alone in lane 0
    h_one = [new_history(packed, robot_net[r : r + 1]) for r in range(robot_net.size)]
    lanes = np.full((robot_net.size, LANES), EMPTY, dtype=np.int64)
    lanes[:, 0] = np.arange(robot_net.size)
    out_one = np.zeros((robot_net.size, 2))
    for x in xs:
        out_batch = packed.step(x, h_batch, robot_net)
        for r in range(robot_net.size):
            step_network(*packed.kernel_args(), robot_net[r], lanes[r], 0, x, h_one[r], out_one)
        assert np.array_equal(out_batch, out_one)
    for r in range(robot_net.size):
        assert np.array_equal(
            robot_history(packed, h_batch, robot_net, r),
            robot_history(packed, h_one[r], robot_net[r : r + 1], 0),
        )


def test_results_do_not_depend_on_robot_order_or_batch_composition():
    nets = mixed_population(13)
    rng = np.random.default_rng(2)
    robot_net = rng.integers(0, len(nets), size=30)
    xs = rng.random((15, 30, 6))
    packed = pack_population(nets)
    h = new_history(packed, robot_net)
    outs = np.array([packed.step(x, h, robot_net) for x in xs])
    perm = rng.permutation(30)
    hp = new_history(packed, robot_net)
    outs_p = np.array([packed.step(x[perm], hp, robot_net[perm]) for x in xs])
    assert np.array_equal(outs_p, outs[:, perm])
    # a population of other networks around the same ones changes nothing
    extra = [*nets, *mixed_population(14)]
    hx = new_history(pack_population(extra), robot_net)
    outs_x = np.array([pack_population(extra).step(x, hx, robot_net) for x in xs])
    assert np.array_equal(outs_x, outs)


def test_inactive_robots_are_skipped_and_keep_their_history():
    nets = mixed_population(15)
    packed = pack_population(nets)
    robot_net = np.arange(len(nets)).repeat(2)
    rng = np.random.default_rng(3)
    h = new_history(packed, robot_net)
    packed.step(rng.random((robot_net.size, 6)), h, robot_net)
    before = h.copy()
    active = np.arange(robot_net.size) % 2 == 0
    out = packed.step(rng.random((robot_net.size, 6)), h, robot_net, active)

    def same(r):
        return np.array_equal(
            robot_history(packed, h, robot_net, r), robot_history(packed, before, robot_net, r)
        )

    assert all(same(r) for r in np.flatnonzero(~active))
    assert not all(same(r) for r in np.flatnonzero(active))
    assert np.all(out[~active] == 0.0)


def test_table_5_2_population_and_mutants_agree_with_reference_over_many_steps():
    rng = np.random.default_rng(4)
    nets = [initial_network(rng, generation=0) for _ in range(3)]
    for g in range(15):
        nets.append(mutate(nets[-1], rng, generation=g + 1))
    nets = nets[::4]
    robot_net = np.repeat(np.arange(len(nets)), [8, 1, 5, 2, 4][: len(nets)])
    xs = rng.random((30, robot_net.size, 150))
    want, _ = run_reference(nets, robot_net, xs)
    packed = pack_population(nets)
    h = new_history(packed, robot_net)
    got = np.array([packed.step(x, h, robot_net) for x in xs])
    assert np.array_equal(got, want)


def test_the_step_wrapper_rejects_bad_shapes():
    nets = mixed_population(16)
    packed = pack_population(nets)
    robot_net = np.zeros(3, dtype=np.int64)
    h = new_history(packed, robot_net)
    with pytest.raises(NetworkError, match="inputs must have shape"):
        packed.step(np.zeros((3, 5)), h, robot_net)
    with pytest.raises(NetworkError, match="robot_net"):
        packed.step(np.zeros((3, 6)), h, np.array([0, 1, 99]))
    with pytest.raises(NetworkError, match="history"):
        packed.step(np.zeros((3, 6)), h[:, :3], robot_net)
    with pytest.raises(NetworkError, match="same number of inputs"):
        pack_population([nets[0], initial_network(np.random.default_rng(0), n_inputs=4)])


@settings(deadline=None, max_examples=15)
@given(
    seed=st.integers(0, 2**32 - 1),
    sizes=st.lists(st.integers(0, 12), min_size=1, max_size=4),
    n_robots=st.integers(1, 20),
)
def test_any_random_population_agrees_with_the_reference(seed, sizes, n_robots):
    rng = np.random.default_rng(seed)
    nets = [random_network(rng, 3, k, delay_p=0.7) for k in sizes]
    robot_net = rng.integers(0, len(nets), size=n_robots)
    xs = rng.random((12, n_robots, 3))
    want, _ = run_reference(nets, robot_net, xs)
    packed = pack_population(nets)
    h = new_history(packed, robot_net)
    got = np.array([packed.step(x, h, robot_net) for x in xs])
    assert np.array_equal(got, want)


def test_results_do_not_depend_on_the_thread_count():
    import numba

    nets = mixed_population(17)
    packed = pack_population(nets)
    robot_net = np.repeat(np.arange(len(nets)), 5)
    xs = np.random.default_rng(5).random((10, robot_net.size, 6))
    runs = []
    before = numba.get_num_threads()
    try:
        for threads in (1, numba.config.NUMBA_NUM_THREADS):
            numba.set_num_threads(threads)
            h = new_history(packed, robot_net)
            runs.append(np.array([packed.step(x, h, robot_net) for x in xs]))
    finally:
        numba.set_num_threads(before)
    assert np.array_equal(runs[0], runs[1])


def test_a_reset_history_replays_a_fresh_game():
    from evbots.networks.packed import reset_history

    nets = mixed_population(18)
    packed = pack_population(nets)
    robot_net = np.arange(len(nets))
    xs = np.random.default_rng(6).random((8, robot_net.size, 6))
    h = new_history(packed, robot_net)
    first = np.array([packed.step(x, h, robot_net) for x in xs])
    reset_history(packed, h, robot_net, robot_net[:3])
    again = np.array([packed.step(x, h, robot_net) for x in xs])
    assert np.array_equal(again[:, :3], first[:, :3])
    assert not np.array_equal(again[:, 3:], first[:, 3:])  # the others went on from their state


def test_one_network_run_by_many_robots_is_split_into_blocks_with_the_same_results():
    nets = mixed_population(19)[:2]
    robot_net = np.r_[np.zeros(12 * LANES + 5, dtype=np.int64), 1]
    xs = np.random.default_rng(7).random((10, robot_net.size, 6))
    want, _ = run_reference(nets, robot_net, xs)
    packed = pack_population(nets)
    for parallel in (True, False):
        h = new_history(packed, robot_net)
        got = np.array([packed.step(x, h, robot_net, parallel=parallel) for x in xs])
        assert np.array_equal(got, want)
