"""The compiled sensor and motor noise (evbots.game.noise) against the NumPy functions of
the step API (apply_sensor_noise, apply_motor_noise): the same values bit for bit, the
generators left in the same state, for every NumPy bit generator and the ziggurat's tail
and wedge branches; and the fallback for generators the kernels cannot draw from."""

from __future__ import annotations

import copy
from types import SimpleNamespace

import numpy as np
import pytest

from evbots.game.noise import (
    BIT_GENERATORS,
    apply_motor_noise,
    apply_sensor_noise,
    motor_noise_batch,
    noise_handles,
    sensor_noise_batch,
)
from evbots.game.stepper import Stepper
from evbots.game.types import GameOptions
from evbots.worlds import load_world, random_placement

#: numpy's ziggurat: |z| beyond this comes from the tail branch (idx 0).
ZIGGURAT_R = 3.6541528853610088


def twins(cls, seeds):
    """Two lists of generators in the same states (one advanced by a few draws first)."""
    a = [np.random.Generator(cls(int(s))) for s in seeds]
    for r in a:
        r.standard_normal(int(r.integers(0, 5)))
    return a, copy.deepcopy(a)


def states(rngs):
    return [repr(r.bit_generator.state) for r in rngs]


def readings(rng, shape):
    """Sensor readings in (0, 1] with a share of exact 1.0 ("nothing seen")."""
    x = rng.uniform(1e-7, 1.0, shape)
    x[rng.random(shape) < 0.4] = 1.0
    return x


@pytest.mark.parametrize("cls", BIT_GENERATORS, ids=lambda c: c.__name__)
def test_compiled_sensor_noise_is_numpys_bit_for_bit_and_leaves_the_same_states(cls):
    rng = np.random.default_rng(1)
    seeds = rng.integers(0, 2**63, 24)
    a, b = twins(cls, seeds)
    running = rng.random(seeds.size) < 0.7
    for sigma in (0.15, 0.6, 3.0):  # 3.0: both clips often
        x = readings(rng, (seeds.size, 4, 150))
        y = x.copy()
        sensor_noise_batch(x, running, noise_handles(a), sigma)
        apply_sensor_noise(y, running, b, sigma)
        assert np.array_equal(x.view(np.uint64), y.view(np.uint64))
        assert states(a) == states(b)
        assert (x[running] != readings_unchanged(y, running)).any()
    assert x.min() == 1e-6 and x.max() == 1.0
    # Python draws on from where the kernel stopped
    assert all(
        np.array_equal(p.standard_normal(3), q.standard_normal(3))
        for p, q in zip(a, b, strict=True)
    )


def readings_unchanged(y, running):
    return np.where(y[running] < 1.0, -1.0, y[running])


@pytest.mark.parametrize("cls", BIT_GENERATORS, ids=lambda c: c.__name__)
def test_compiled_motor_noise_is_numpys_bit_for_bit_with_runaway_commands(cls):
    rng = np.random.default_rng(2)
    seeds = rng.integers(0, 2**63, 40)
    a, b = twins(cls, seeds)
    running = rng.random(seeds.size) < 0.8
    for _ in range(30):
        c = rng.uniform(-1.5, 1.5, (seeds.size, 4, 2))
        c[rng.random(c.shape) < 0.05] = np.inf
        c[rng.random(c.shape) < 0.05] = -np.inf
        c[rng.random(c.shape) < 0.05] = np.nan
        before = c.copy()
        x = motor_noise_batch(c, running, noise_handles(a), 0.15)
        y = apply_motor_noise(c, running, b, 0.15)
        assert np.array_equal(x.view(np.uint64), y.view(np.uint64))
        assert np.array_equal(c, before, equal_nan=True)  # the raw commands stay
        assert states(a) == states(b)


def test_millions_of_normals_through_the_ziggurats_tail_and_wedges_match_numpy():
    seeds = range(8)
    a, b = twins(np.random.PCG64, seeds)
    twin = copy.deepcopy(b)
    shape = (len(seeds), 4, 40_000)  # 1.28 million draws
    x = np.full(shape, 0.5)  # every reading seen: 0.5 (1 + z)
    y = x.copy()
    sensor_noise_batch(x, np.ones(len(seeds), dtype=bool), noise_handles(a), 1.0)
    apply_sensor_noise(y, np.ones(len(seeds), dtype=bool), b, 1.0)
    assert np.array_equal(x.view(np.uint64), y.view(np.uint64))
    assert states(a) == states(b)
    z = np.stack([r.standard_normal(shape[1:]) for r in twin])
    assert (np.abs(z) > ZIGGURAT_R).sum() > 100  # the tail branch, drawn hundreds of times
    # the wedges (rejection tests against exp): about 1.2 % of draws leave the rectangles
    assert np.abs(z).max() > 4.5


@pytest.mark.parametrize("cls", [np.random.PCG64, np.random.MT19937], ids=lambda c: c.__name__)
def test_unseen_readings_draw_their_normals_unused_leaving_numpys_states_tails_included(cls):
    # a reading of 1.0 stays exact, but its normal is drawn (tails and wedges in full)
    seeds = range(8)
    a, b = twins(cls, seeds)
    x = np.ones((len(seeds), 4, 40_000))  # nothing seen: 1.28 million normals unused
    x[:, :, ::7] = 0.5  # and a few seen among them
    y = x.copy()
    sensor_noise_batch(x, np.ones(len(seeds), dtype=bool), noise_handles(a), 1.0)
    apply_sensor_noise(y, np.ones(len(seeds), dtype=bool), b, 1.0)
    assert np.array_equal(x.view(np.uint64), y.view(np.uint64))
    assert states(a) == states(b)
    assert (x[:, :, 1::7] == 1.0).all() and (x[:, :, ::7] != 0.5).mean() > 0.99


def test_generators_the_kernels_cannot_draw_from_fall_back_to_numpy():
    class Foreign:  # a bit generator that is not one of NumPy's C ones
        pass

    assert (
        noise_handles([np.random.default_rng(1), SimpleNamespace(bit_generator=Foreign())]) is None
    )
    assert noise_handles([np.random.default_rng(1)]).shape == (1, 4)


def test_the_stepper_remakes_its_handles_when_its_generators_change():
    w = load_world("train1")
    pls = [random_placement(w, np.random.default_rng(k)) for k in range(3)]
    st = Stepper(w, 10, options=GameOptions(sensor_noise=0.1, motor_noise=0.1))
    st.reset(pls, [1, 2, 3])
    h = st.noise_handles()
    assert h is st.noise_handles()  # kept while the generators are the same
    st.reset([pls[0]], [9], games=[1])
    h2 = st.noise_handles()
    assert h2 is not h and np.array_equal(h2[[0, 2]], h[[0, 2]])
    assert h2[1, 0] == st.rngs[1].bit_generator.ctypes.state_address
    assert Stepper(w, 10, backend="reference").noise_handles() is None
