"""Kinematics of eq 4.2 and the exact arc (docs/motion.md): values, twins agree, wrapping."""

from __future__ import annotations

import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import evbots.motion as public_motion
from evbots.simulation.motion import (
    EXACT,
    MODELS,
    NELSON2003,
    clip_command,
    clip_command_reference,
    model_code,
    pose_delta,
    pose_delta_reference,
    step_pose,
    wrap_angle,
    wrap_angle_reference,
)

commands = st.floats(-1.0, 1.0, allow_nan=False)
headings = st.floats(-math.pi, math.pi, allow_nan=False)
models = st.sampled_from([NELSON2003, EXACT])
step_lengths = st.sampled_from([1.0, 0.5, 0.25, 0.125, 0.0625, 0.3])


def test_public_module_reexports_step_pose() -> None:
    assert public_motion.step_pose is step_pose
    assert public_motion.MODELS == {"nelson2003": 0, "exact": 1}


def test_model_codes_map_names_and_reject_unknown_names() -> None:
    assert model_code("nelson2003") == NELSON2003 == 0
    assert model_code("exact") == EXACT == 1
    assert model_code(1) == 1
    assert set(MODELS) == {"nelson2003", "exact"}
    for bad in ("Nelson2003", "arc", "", 2, -1, True, None, 1.0):
        with pytest.raises(ValueError, match="unknown motion model"):
            model_code(bad)  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="unknown motion model"):
        step_pose(0.0, 0.0, 0.0, 1.0, 1.0, model="ideal")


def test_full_speed_straight_moves_v_max_dt_along_heading() -> None:
    assert step_pose(0.0, 0.0, 0.0, 1.0, 1.0) == (4.0, 0.0, 0.0)
    assert step_pose(10.0, 5.0, 0.0, -1.0, -1.0) == (6.0, 5.0, 0.0)
    assert step_pose(0.0, 0.0, 0.0, 1.0, 1.0, "exact") == (4.0, 0.0, 0.0)
    x, y, h = step_pose(1.0, 2.0, math.pi / 2, 0.5, 0.5)
    assert (x, y, h) == pytest.approx((1.0, 4.0, math.pi / 2), abs=1e-15)


def test_nelson2003_turning_forward_follows_eq_4_2() -> None:
    # L = 2, R = 4: alpha = asin(2/5), M = R = 4, beta = (3/4) alpha, move 3 along alpha.
    alpha = math.asin(0.4)
    x, y, h = step_pose(0.0, 0.0, 0.0, 0.5, 1.0)
    assert x == pytest.approx(3.0 * math.cos(alpha), abs=1e-15)
    assert y == pytest.approx(3.0 * math.sin(alpha), abs=1e-15)
    assert h == pytest.approx(1.75 * alpha, abs=1e-15)


def test_nelson2003_backward_uses_signed_larger_magnitude_wheel() -> None:
    # L = -4, R = -2: alpha = asin(2/5), M = L = -4, mean = -3, beta = (-3/-4) alpha.
    alpha = math.asin(0.4)
    x, y, h = step_pose(0.0, 0.0, 0.0, -1.0, -0.5)
    assert (x, y) == pytest.approx((-3.0 * math.cos(alpha), -3.0 * math.sin(alpha)), abs=1e-15)
    assert h == pytest.approx(1.75 * alpha, abs=1e-15)


def test_nelson2003_clips_asin_argument_for_opposite_wheels() -> None:
    # L = -2, R = 4: (R - L)/w = 1.2 → clip 1 → alpha = pi/2; mean 1, M = 4, beta = pi/8.
    x, y, h = step_pose(0.0, 0.0, 0.0, -0.5, 1.0)
    assert (x, y) == pytest.approx((0.0, 1.0), abs=1e-15)
    assert h == pytest.approx(math.pi / 2 + math.pi / 8, abs=1e-15)


def test_spin_in_place_turns_without_moving() -> None:
    assert step_pose(3.0, 4.0, 0.0, -1.0, 1.0) == (3.0, 4.0, math.pi / 2)
    assert step_pose(3.0, 4.0, 0.0, 1.0, -1.0) == (3.0, 4.0, -math.pi / 2)
    # exact arc: the heading turns by (R - L)/w = 8/5 rad.
    assert step_pose(3.0, 4.0, 0.0, -1.0, 1.0, "exact") == (3.0, 4.0, 1.6)


def test_stopped_robot_does_not_move_and_beta_is_zero() -> None:
    for model in (NELSON2003, EXACT):
        assert pose_delta_reference(0.0, 0.0, 1.0, model, 4.0, 1.0, 5.0) == (0.0, 0.0, 0.0, 0.0)
        assert pose_delta(0.0, 0.0, 1.0, model, 4.0, 1.0, 5.0) == (0.0, 0.0, 0.0, 0.0)


def test_commands_are_clipped_and_nan_means_stop() -> None:
    assert step_pose(0.0, 0.0, 0.0, 7.0, 1.5) == step_pose(0.0, 0.0, 0.0, 1.0, 1.0)
    assert step_pose(0.0, 0.0, 0.0, -3.0, 2.0) == step_pose(0.0, 0.0, 0.0, -1.0, 1.0)
    assert step_pose(2.0, 2.0, 0.5, math.nan, math.nan) == (2.0, 2.0, 0.5)
    for c, want in ((2.0, 1.0), (-2.0, -1.0), (0.3, 0.3), (math.nan, 0.0), (-math.inf, -1.0)):
        assert clip_command_reference(c) == want
        assert clip_command(c) == want


def test_keyword_overrides_scale_the_move() -> None:
    assert step_pose(0.0, 0.0, 0.0, 1.0, 1.0, v_max=2.0) == (2.0, 0.0, 0.0)
    assert step_pose(0.0, 0.0, 0.0, 1.0, 1.0, dt=0.5) == (2.0, 0.0, 0.0)
    # a wider wheel base turns less: asin(8/10) instead of the clipped pi/2
    assert step_pose(0.0, 0.0, 0.0, -1.0, 1.0, wheel_base=10.0)[2] == pytest.approx(
        math.asin(0.8), abs=1e-15)
    with pytest.raises(ValueError, match="v_max"):
        step_pose(0.0, 0.0, 0.0, 1.0, 1.0, v_max=0.0)
    with pytest.raises(ValueError, match="heading"):
        step_pose(0.0, 0.0, math.inf, 1.0, 1.0)


@settings(deadline=None, max_examples=200)
@given(left=commands, right=commands, heading=headings)
def test_exact_model_matches_closed_form_arc(left: float, right: float, heading: float) -> None:
    L, R = 4.0 * left, 4.0 * right
    omega = (R - L) / 5.0
    v = 0.5 * (R + L)
    x, y, h = step_pose(0.0, 0.0, heading, left, right, "exact")
    if abs(omega) > 1e-6:
        want_x = v / omega * (math.sin(heading + omega) - math.sin(heading))
        want_y = -v / omega * (math.cos(heading + omega) - math.cos(heading))
    else:
        want_x, want_y = v * math.cos(heading + omega / 2), v * math.sin(heading + omega / 2)
    assert x == pytest.approx(want_x, abs=1e-9)
    assert y == pytest.approx(want_y, abs=1e-9)
    assert math.cos(h) == pytest.approx(math.cos(heading + omega), abs=1e-12)
    assert math.sin(h) == pytest.approx(math.sin(heading + omega), abs=1e-12)


def test_exact_model_is_continuous_at_straight_motion() -> None:
    straight = step_pose(0.0, 0.0, 0.3, 0.5, 0.5, "exact")
    nearly = step_pose(0.0, 0.0, 0.3, 0.5, 0.5 + 1e-12, "exact")
    assert nearly == pytest.approx(straight, abs=1e-11)


@settings(deadline=None, max_examples=300)
@given(left=commands, right=commands, heading=headings)
def test_nelson2003_displacement_length_is_abs_mean_of_wheels(left: float, right: float,
                                                              heading: float) -> None:
    dx, dy, d_theta, distance = pose_delta_reference(left, right, heading, NELSON2003,
                                                     4.0, 1.0, 5.0)
    assert distance == abs(0.5 * (4.0 * left + 4.0 * right))
    assert math.hypot(dx, dy) == pytest.approx(distance, abs=1e-12)
    assert abs(d_theta) <= math.pi + 1e-12  # |alpha| ≤ pi/2 and |beta| ≤ |alpha|


@settings(deadline=None, max_examples=400)
@given(left=commands, right=commands, heading=headings, model=models, dt=step_lengths)
def test_compiled_pose_delta_equals_reference_bit_for_bit(left: float, right: float,
                                                          heading: float, model: int,
                                                          dt: float) -> None:
    want = pose_delta_reference(left, right, heading, model, 4.0, dt, 5.0)
    got = pose_delta(left, right, heading, model, 4.0, dt, 5.0)
    assert got == want


@settings(deadline=None, max_examples=400)
@given(angle=st.floats(-1e6, 1e6, allow_nan=False))
def test_wrap_angle_lands_in_half_open_interval_and_twins_agree(angle: float) -> None:
    a = wrap_angle_reference(angle)
    assert -math.pi < a <= math.pi
    assert wrap_angle(angle) == a
    assert math.cos(a) == pytest.approx(math.cos(angle), abs=1e-9)
    assert math.sin(a) == pytest.approx(math.sin(angle), abs=1e-9)


def test_wrap_angle_edges() -> None:
    for f in (wrap_angle_reference, wrap_angle):
        assert f(math.pi) == math.pi
        assert f(-math.pi) == math.pi
        assert f(0.0) == 0.0
        assert f(1.0) == 1.0  # in range: unchanged, bit for bit
        assert f(math.pi + 0.5) == pytest.approx(-math.pi + 0.5, abs=1e-15)
        assert f(3 * math.pi) == pytest.approx(math.pi, abs=1e-12)
    # a heading near pi turned further wraps into the negative half
    h = step_pose(0.0, 0.0, math.pi - 0.1, -1.0, 1.0)[2]
    assert h == pytest.approx(-math.pi + math.pi / 2 - 0.1, abs=1e-12)
