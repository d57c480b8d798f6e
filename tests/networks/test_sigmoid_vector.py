"""The vector sigmoid (evbots.networks.sigmoid): every lane is ``1 / (1 + math.exp(-u))``
bit for bit, lanes off exp's main path fall back to ``math.exp``, and the platform check's
probes tell the fused glibc exp from the unfused one."""

from __future__ import annotations

import math
import struct
from fractions import Fraction

import numba
import numpy as np
import pytest

from evbots.networks import SIGMOID, Network, new_history, pack_population
from evbots.networks import reference as ref
from evbots.networks import sigmoid as sg

needs_fused_exp = pytest.mark.skipif(
    not sg.VECTOR_SIGMOID, reason="this platform's exp is not glibc's fused one: the "
    "kernels call exp lane by lane")

_s4 = sg.sigmoid_lanes[4]
_s8 = sg.sigmoid_lanes[8]


@numba.njit
def _lanes(u, b, width, out, ok):
    hb = np.full((1, 1, 8), -7.0)  # one history row of one neuron
    for i in range(u.shape[0]):
        a = (u[i, 0], u[i, 1], u[i, 2], u[i, 3], u[i, 4], u[i, 5], u[i, 6], u[i, 7])
        hb[0, 0, :] = -7.0
        if width == 8:
            ok[i] = _s8(a, b[i], sg.EXP_TAB, hb, 0, 0)
        else:
            ok[i] = _s4(a, b[i], sg.EXP_TAB, hb, 0, 0)
        for k in range(8):
            out[i, k] = hb[0, 0, k]


def _run(u, b, width):
    out = np.zeros_like(u)
    ok = np.zeros(u.shape[0])
    _lanes(u, b, width, out, ok)
    return out, ok


@needs_fused_exp
@pytest.mark.parametrize("width", [4, 8])
def test_every_lane_equals_the_scalar_sigmoid_bit_for_bit(width):
    rng = np.random.default_rng(11)
    u = np.concatenate([rng.uniform(-40.0, 40.0, (60_000, 8)), rng.normal(0.0, 3.0, (60_000, 8)),
                        rng.uniform(-500.0, 500.0, (5_000, 8))])
    b = rng.uniform(-1.0, 1.0, u.shape[0])
    out, ok = _run(u, b, width)
    assert ok.sum() == u.shape[0]  # all on the main path
    want = 1.0 / (1.0 + np.array([[math.exp(-(x + bb)) for x in row[:width]]
                                  for row, bb in zip(u, b, strict=True)]))
    assert np.array_equal(out[:, :width].view(np.uint64), want.view(np.uint64))
    assert (out[:, width:] == -7.0).all()  # lanes past the width are not written


@pytest.mark.parametrize("width", [4, 8])
def test_a_lane_off_the_main_path_flags_its_block(width):
    base = np.full(8, 0.3)
    rows = []
    for x in (600.0, -520.0, 1e-17, 0.0, np.inf, -np.inf, np.nan):
        r = base.copy()
        r[width - 1] = x
        rows.append(r)
    u = np.array(rows)
    out, ok = _run(u, np.zeros(len(rows)), width)
    assert ok.tolist() == [0.0] * len(rows)
    assert (out == -7.0).all()  # nothing stored
    out, ok = _run(np.full((1, 8), 0.3), np.zeros(1), width)
    assert ok.tolist() == [1.0] and out[0, 0] == 1.0 / (1.0 + math.exp(-0.3))


def _two_sigmoids() -> Network:
    """Inputs 0, 1; neuron 2 = sigmoid(x0 + x1), neuron 3 = sigmoid(0.5 x0); outputs 2, 3."""
    mask = np.zeros((4, 5), dtype=bool)
    w = np.zeros((4, 5))
    for n, j, v in [(2, 0, 1.0), (2, 1, 1.0), (3, 0, 0.5)]:
        mask[n, j], w[n, j] = True, v
    return Network(n_inputs=2, types=[0, 0, SIGMOID, SIGMOID], delays=[0] * 4,
                   outputs=[2, 3], birth=[0] * 4, weights=w, mask=mask)


@pytest.mark.parametrize("robots", [8, 4])
def test_a_block_with_overflowing_and_tiny_lanes_equals_the_reference(robots):
    """One lane's -u beyond 709 (exp overflows: sigmoid 0.0), one at 1e-300 (tiny), the
    others ordinary: the block takes the lane-by-lane path and equals the reference."""
    net = _two_sigmoids()
    packed = pack_population([net])
    robot_net = np.zeros(robots, dtype=np.int64)
    x = np.zeros((robots, 2))
    x[:, 0] = np.linspace(-3.0, 3.0, robots)
    x[0, 0] = -800.0
    x[1, 0], x[1, 1] = 1e-300, 0.0
    hist = new_history(packed, robot_net)
    got = packed.step(x, hist, robot_net)
    want = np.array([ref.step(net, x[r], ref.new_history(net)) for r in range(robots)])
    assert np.array_equal(got, want)
    assert got[0, 0] == 0.0 and got[1, 0] == 0.5


# An exact model of the algorithm (fma by exact rational arithmetic), both variants.

def _bits(x: float) -> int:
    return struct.unpack("<Q", struct.pack("<d", x))[0]


def _double(u: int) -> float:
    return struct.unpack("<d", struct.pack("<Q", u % 2**64))[0]


def _fma(a: float, b: float, c: float) -> float:
    return float(Fraction(a) * Fraction(b) + Fraction(c))


def _model(x: float, fused: bool) -> float:
    tab = [int(v) for v in sg.EXP_TAB]
    f = _fma if fused else (lambda a, b, c: a * b + c)
    kd = f(x, sg.INV_LN2_N, sg.SHIFT)
    ki = _bits(kd)
    kd -= sg.SHIFT
    if fused:
        r = _fma(kd, sg.NEG_LN2_LO_N, _fma(kd, sg.NEG_LN2_HI_N, x))
    else:
        r = x + kd * sg.NEG_LN2_HI_N + kd * sg.NEG_LN2_LO_N
    i = 2 * (ki % 128)
    tail, scale = _double(tab[i]), _double(tab[i + 1] + (ki << 45))
    r2 = r * r
    if fused:
        tmp = _fma(r2 * r2, _fma(r, sg.C5, sg.C4), _fma(_fma(r, sg.C3, sg.C2), r2, r + tail))
        return _fma(scale, tmp, scale)
    tmp = tail + r + r2 * (sg.C2 + r * sg.C3) + r2 * r2 * (sg.C4 + r * sg.C5)
    return scale + scale * tmp


def test_the_probes_tell_the_fused_exp_from_the_unfused_one():
    for xs, ys in sg.PROBES:
        x, y = float.fromhex(xs), float.fromhex(ys)
        assert _model(x, fused=True) == y
        assert _model(x, fused=False) != y


@needs_fused_exp
def test_the_model_is_this_platforms_exp():
    rng = np.random.default_rng(5)
    xs = np.concatenate([rng.uniform(-40.0, 40.0, 1500), rng.uniform(-500.0, 500.0, 500)])
    assert all(_model(float(x), fused=True) == math.exp(float(x)) for x in xs)
