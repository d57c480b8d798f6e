"""The simple named controllers (docs/controllers.md): the rule-based wanderer (3.1.2),
the random controller (3.1.4) and the idle controller.

All act on the same 150 inputs as evolved networks (see
:mod:`evbots.controllers.knowledge_based` for the layout) and return ``(left, right)`` wheel
commands in [-1, 1]. Each has a plain Python reference and compiled kernels that agree
exactly (tests check it).

=============  ======================================================================
controller     rule
=============  ======================================================================
``wanderer``   Rule 1: each wheel's speed is proportional to the sum of the wall readings
               on the opposite side: ``left = mean(wall[15:30])``, ``right =
               mean(wall[0:15])`` (readings are range / 60 in, so a near wall on the left
               slows the right wheel and the robot veers right, away from it; walls on
               both sides keep it centred in a corridor). Rule 2: if the sum of all 30
               wall readings is below ``WANDER_THRESHOLD`` (mean range under 15 in), the
               right wheel is driven backwards (``right = -right``): the robot spins out
               of corners.
``random``     ``left, right`` drawn independently each step from a normal distribution
               with mean ``RANDOM_MEAN`` and standard deviation ``RANDOM_SD`` (the mean and
               spread of the wanderer's wheel commands in ``maze``, measured with
               :func:`evbots.evaluation.strength.measure_wanderer`), clipped to [-1, 1];
               unrelated to the sensors.
               The normals are pre-drawn by the game engine from the game's seed.
``idle``       ``(0, 0)``: the robot never moves.
=============  ======================================================================

**Adaptation (3.1.2 to the 150 inputs).** The dissertation's wanderer read a fan of laser
range finders (3.1.1) spread over 180 degrees; here it reads the camera's 30 wall groups
(48 degrees) split into a left half (groups 0-14) and a right half (15-29). Only walls are
treated as obstacles, as the rule was written for matter-filled worlds without robots; the
threshold is expressed as a mean range (``WANDER_THRESHOLD`` / 30 x 60 in = 15 in).
"""

from __future__ import annotations

import numpy as np

from evbots._numba import kernel, parallel_kernel, prange

__all__ = [
    "WANDER_THRESHOLD",
    "RANDOM_MEAN",
    "RANDOM_SD",
    "wanderer_reference",
    "wanderer_act",
    "wanderer_act_batch",
    "random_reference",
    "random_act",
    "random_act_batch",
    "idle_act_batch",
]

N_GROUPS = 30
HALF = N_GROUPS // 2
#: Rule 2 of 3.1.2: below this sum of the 30 wall readings (a mean range of 15 in) the
#: right wheel goes backwards.
WANDER_THRESHOLD = 7.5
#: Mean wheel command of the random controller (3.1.4): the wanderer's mean command in
#: ``maze`` (both wheels pooled), measured by
#: :func:`evbots.evaluation.strength.measure_wanderer` (seed 0, 40 games of 400 steps, four
#: wanderers per game: mean 0.728, sd 0.265).
RANDOM_MEAN = 0.73
#: Standard deviation of the random controller's wheel commands (the wanderer's, pooled).
RANDOM_SD = 0.26


# ---------------------------------------------------------------- wanderer (3.1.2)


def wanderer_reference(inputs: np.ndarray) -> tuple[float, float]:
    """The rule-based wanderer for one robot (3.1.2, adapted; module docstring)."""
    left_sum = 0.0
    for g in range(HALF):
        left_sum += float(inputs[g])
    right_sum = 0.0
    for g in range(HALF, N_GROUPS):
        right_sum += float(inputs[g])
    left, right = right_sum / HALF, left_sum / HALF  # rule 1: the opposite side
    if left_sum + right_sum < WANDER_THRESHOLD:  # rule 2: escape from corners
        right = -right
    return left, right


@kernel
def wanderer_act(inputs_row: np.ndarray, out_row: np.ndarray) -> None:
    """One robot, compiled: :func:`wanderer_reference` written to ``out_row`` (2,)."""
    left_sum = 0.0
    for g in range(HALF):
        left_sum += inputs_row[g]
    right_sum = 0.0
    for g in range(HALF, N_GROUPS):
        right_sum += inputs_row[g]
    out_row[0] = right_sum / HALF
    out_row[1] = left_sum / HALF
    if left_sum + right_sum < WANDER_THRESHOLD:
        out_row[1] = -out_row[1]


@parallel_kernel
def wanderer_act_batch(inputs: np.ndarray, mask: np.ndarray, out: np.ndarray) -> None:
    """Rows of ``inputs`` (N, 150) with ``mask`` (N,) to commands in ``out`` (N, 2)."""
    for i in prange(inputs.shape[0]):
        if mask[i]:
            wanderer_act(inputs[i], out[i])


# ---------------------------------------------------------------- random (3.1.4)


def random_reference(normals: np.ndarray) -> tuple[float, float]:
    """The random controller for one robot from two standard normals (3.1.4)."""
    left = RANDOM_MEAN + RANDOM_SD * float(normals[0])
    right = RANDOM_MEAN + RANDOM_SD * float(normals[1])
    return min(1.0, max(-1.0, left)), min(1.0, max(-1.0, right))


@kernel
def random_act(normals_row: np.ndarray, out_row: np.ndarray) -> None:
    """One robot, compiled: :func:`random_reference` of two normals written to ``out_row``."""
    for k in range(2):
        v = RANDOM_MEAN + RANDOM_SD * normals_row[k]
        out_row[k] = min(1.0, max(-1.0, v))


@parallel_kernel
def random_act_batch(normals: np.ndarray, mask: np.ndarray, out: np.ndarray) -> None:
    """Rows of ``normals`` (N, 2) standard normals with ``mask`` to commands ``out`` (N, 2)."""
    for i in prange(normals.shape[0]):
        if mask[i]:
            random_act(normals[i], out[i])


# ---------------------------------------------------------------- idle


@kernel
def idle_act_batch(mask: np.ndarray, out: np.ndarray) -> None:
    """Zero commands for the rows of ``out`` (N, 2) with ``mask``."""
    for i in range(mask.shape[0]):
        if mask[i]:
            out[i, 0] = 0.0
            out[i, 1] = 0.0

