"""Differential-drive kinematics of the simulated EvBot (docs/motion.md, dissertation 4.3, eq 4.2).

Two models, each a pure function of one robot's wheel commands, heading and step length:

``nelson2003`` (code 0, default), eq 4.2 exactly as docs/motion.md states it::

    L = v_L·Δt,  R = v_R·Δt            (v = command · v_max)
    α = asin(clip((R − L) / w, −1, 1))
    β = (mean(R, L) / M) · α            M = whichever of R, L has the larger magnitude,
                                         with its sign; β = 0 when R = L = 0
    Δangle = α + β
    the robot moves the signed distance mean(R, L) in direction heading + α,
    then heading += Δangle

``exact`` (code 1), the exact arc of an ideal differential drive over Δt: the heading
turns by ω·Δt = (R − L) / w and the centre moves along the circular arc of length
mean(R, L), i.e. by the chord ``mean(R, L) · sinc(Δθ/2)`` in direction
``heading + Δθ/2`` (a straight line when R = L).

Headings are radians, counter-clockwise, 0 along +x (docs/motion.md), and every heading this
module returns is wrapped to the half-open interval **(−π, π]**.

Commands are clipped to [−1, 1] before use (the game counts out-of-range commands
separately, dissertation 5.1); a NaN command counts as 0 (stop), so a broken network output can
never put a NaN into a pose.

Each kernel here has a plain-Python twin (suffix ``_reference``) that defines the
behaviour; :mod:`tests.simulation.test_motion` checks that they agree bit for bit (both
use the C library's ``asin``/``sin``/``cos`` through ``math``).
"""

from __future__ import annotations

import math

from evbots._numba import kernel
from evbots.simulation.params import DT, V_MAX, WHEEL_BASE

__all__ = [
    "EXACT",
    "MODELS",
    "NELSON2003",
    "clip_command",
    "clip_command_reference",
    "model_code",
    "pose_delta",
    "pose_delta_reference",
    "step_pose",
    "wrap_angle",
    "wrap_angle_reference",
]

#: Integer code of the eq 4.2 model, as the compiled kernels take it.
NELSON2003 = 0
#: Integer code of the exact differential-drive arc model.
EXACT = 1
#: Model name → integer code for the kernels.
MODELS: dict[str, int] = {"nelson2003": NELSON2003, "exact": EXACT}

_PI = math.pi
_TWO_PI = 2.0 * math.pi


def model_code(model: str | int) -> int:
    """The kernel code of a motion model given by name (``"nelson2003"``, ``"exact"``).

    An integer that is already a valid code is returned unchanged.

    Raises:
        ValueError: for an unknown name or code.
    """
    if isinstance(model, bool):
        raise ValueError(f"unknown motion model {model!r}; choose one of {sorted(MODELS)}")
    if isinstance(model, int):
        if model in MODELS.values():
            return model
        raise ValueError(f"unknown motion model code {model}; codes are {MODELS}")
    if isinstance(model, str) and model in MODELS:
        return MODELS[model]
    raise ValueError(f"unknown motion model {model!r}; choose one of {sorted(MODELS)}")


# --------------------------------------------------------------------------- references


def wrap_angle_reference(angle: float) -> float:
    """``angle`` wrapped to (−π, π] (plain twin of :func:`wrap_angle`).

    Angles already in range are returned unchanged; one step out of range (the usual case:
    heading + Δangle) costs a single exact-as-possible ±2π; anything farther is reduced
    with ``floor``.
    """
    a = angle
    if a > _PI:
        a -= _TWO_PI
    elif a <= -_PI:
        a += _TWO_PI
    if a > _PI or a <= -_PI:
        a = a - _TWO_PI * math.floor((a + _PI) / _TWO_PI)
        if a > _PI:
            a -= _TWO_PI
        elif a <= -_PI:
            a += _TWO_PI
    return a


def clip_command_reference(command: float) -> float:
    """A wheel command clipped to [−1, 1]; NaN becomes 0 (docs/motion.md, dissertation 5.1)."""
    if math.isnan(command):
        return 0.0
    return min(max(command, -1.0), 1.0)


def pose_delta_reference(left: float, right: float, heading: float, model: int,
                         v_max: float, dt: float,
                         wheel_base: float) -> tuple[float, float, float, float]:
    """One move in free space: ``(dx, dy, dtheta, distance)`` (eq 4.2; docs/motion.md).

    Args:
        left, right: wheel commands, already clipped to [−1, 1].
        heading: current heading in radians.
        model: :data:`NELSON2003` or :data:`EXACT`.
        v_max: wheel speed at command 1 (in/s); dt: step length Δt (s);
        wheel_base: wheel-to-wheel width w (in).

    Returns:
        The centre's displacement ``(dx, dy)``, the heading change ``dtheta`` (not
        wrapped) and ``distance`` = |Δposition|, the length of the attempted displacement
        that the collision rule compares with one cell (|mean(R, L)| for ``nelson2003``,
        the chord length for ``exact``).
    """
    L_dist = left * v_max * dt
    R_dist = right * v_max * dt
    mean = 0.5 * (R_dist + L_dist)
    if model == NELSON2003:
        ratio = (R_dist - L_dist) / wheel_base
        alpha = math.asin(min(max(ratio, -1.0), 1.0))
        M = R_dist if abs(R_dist) >= abs(L_dist) else L_dist
        beta = 0.0 if M == 0.0 else (mean / M) * alpha
        d_angle = alpha + beta
        direction = heading + alpha
        return mean * math.cos(direction), mean * math.sin(direction), d_angle, abs(mean)
    # exact arc
    d_theta = (R_dist - L_dist) / wheel_base
    half = 0.5 * d_theta
    chord = mean if half == 0.0 else mean * (math.sin(half) / half)
    direction = heading + half
    return chord * math.cos(direction), chord * math.sin(direction), d_theta, abs(chord)


# --------------------------------------------------------------------------- kernels


@kernel
def wrap_angle(angle: float) -> float:
    """``angle`` wrapped to (−π, π] (compiled twin of :func:`wrap_angle_reference`)."""
    a = angle
    if a > _PI:
        a -= _TWO_PI
    elif a <= -_PI:
        a += _TWO_PI
    if a > _PI or a <= -_PI:
        a = a - _TWO_PI * math.floor((a + _PI) / _TWO_PI)
        if a > _PI:
            a -= _TWO_PI
        elif a <= -_PI:
            a += _TWO_PI
    return a


@kernel
def clip_command(command: float) -> float:
    """A wheel command clipped to [−1, 1]; NaN becomes 0 (compiled twin)."""
    if command != command:
        return 0.0
    return min(max(command, -1.0), 1.0)


@kernel
def pose_delta(left: float, right: float, heading: float, model: int, v_max: float,
               dt: float, wheel_base: float) -> tuple[float, float, float, float]:
    """Compiled twin of :func:`pose_delta_reference` (same operations in the same order)."""
    L_dist = left * v_max * dt
    R_dist = right * v_max * dt
    mean = 0.5 * (R_dist + L_dist)
    if model == 0:
        ratio = (R_dist - L_dist) / wheel_base
        alpha = math.asin(min(max(ratio, -1.0), 1.0))
        if abs(R_dist) >= abs(L_dist):
            M = R_dist
        else:
            M = L_dist
        if M == 0.0:
            beta = 0.0
        else:
            beta = (mean / M) * alpha
        d_angle = alpha + beta
        direction = heading + alpha
        return mean * math.cos(direction), mean * math.sin(direction), d_angle, abs(mean)
    d_theta = (R_dist - L_dist) / wheel_base
    half = 0.5 * d_theta
    if half == 0.0:
        chord = mean
    else:
        chord = mean * (math.sin(half) / half)
    direction = heading + half
    return chord * math.cos(direction), chord * math.sin(direction), d_theta, abs(chord)


# --------------------------------------------------------------------------- public


def step_pose(x: float, y: float, heading: float, left: float, right: float,
              model: str | int = "nelson2003", *, v_max: float = V_MAX, dt: float = DT,
              wheel_base: float = WHEEL_BASE) -> tuple[float, float, float]:
    """A robot's next pose in free space after one control step (eq 4.2; docs/motion.md).

    No collision is considered here (see :mod:`evbots.simulation.collisions`).

    Args:
        x, y: centre in inches; heading: radians, counter-clockwise, 0 along +x.
        left, right: wheel commands; clipped to [−1, 1] (NaN counts as 0).
        model: ``"nelson2003"`` (eq 4.2, default) or ``"exact"`` (exact arc), or its
            integer code.
        v_max: wheel speed at command 1 (default 4 in/s); dt: Δt (default 1 s);
        wheel_base: w (default 5 in).

    Returns:
        ``(x, y, heading)`` after the step, heading wrapped to (−π, π].

    Example:
        >>> step_pose(0.0, 0.0, 0.0, 1.0, 1.0)
        (4.0, 0.0, 0.0)
    """
    code = model_code(model)
    for name, value in (("v_max", v_max), ("dt", dt), ("wheel_base", wheel_base)):
        if not (math.isfinite(value) and value > 0.0):
            raise ValueError(f"{name} must be a positive finite number, got {value!r}")
    for name, value in (("x", x), ("y", y), ("heading", heading)):
        if not math.isfinite(value):
            raise ValueError(f"{name} must be finite, got {value!r}")
    left_c = clip_command_reference(float(left))
    right_c = clip_command_reference(float(right))
    dx, dy, d_theta, _ = pose_delta_reference(left_c, right_c, float(heading), code,
                                              float(v_max), float(dt), float(wheel_base))
    return float(x) + dx, float(y) + dy, wrap_angle_reference(float(heading) + d_theta)
