"""Two microphones per robot hearing the goals (dissertation 7.3.3, homing on sound;
docs/tasks.md).

Dissertation 7.3.3 proposes Capture the Flag with goals "modified to emit a sound signal",
heard by the EvBotII's directional sound sensor arrays (7.3.1). This is that sensor, in
the simplest form that gives a direction: two directional microphones on the robot body.

**Geometry.** In the robot's frame (x forward along the heading, y to the left: headings
are counter-clockwise), the left microphone sits at ``(forward, +side)`` and the right
one at ``(forward, -side)``, their axes turned ``+angle`` (left) and ``-angle`` (right)
from the heading.

**Model.** A goal is a point source at its centre. Microphone ``m`` at distance ``r`` from
the source, whose direction makes the angle ``beta`` with the microphone's axis, reads

    I = I0 * (1 + cos beta) / 2 / (1 + (r / r0)^2)

the inverse-square law softened at the source (``I = I0`` at ``r = 0``, ``I0 / 2`` at
``r = r0``) times a cardioid pickup pattern (full on the axis, none from straight
behind). There is no attenuation through walls or robots, no echo and no delay: walls
are transparent to sound (a simplification, stated in docs/tasks.md). With ``I0 = 1``
every reading lies in ``[0, 1]``, louder = higher (the opposite sense of the video
inputs, where 1 means nothing seen).

**Inputs.** Four per robot, in team view (4.4), written after the video inputs
(indices ``150 .. 153`` with the defaults):

======  =============================
offset  reading
======  =============================
0       own goal, left microphone
1       own goal, right microphone
2       opponent goal, left microphone
3       opponent goal, right microphone
======  =============================

The constants are a :class:`~evbots.tasks.sound_model.SoundModel` (a light module,
so the task registry reads them without loading Numba). Kernels take the constants of
:func:`~evbots.tasks.sound_model.sound_consts` as plain scalars, so they compose in
the engine's compiled step (:mod:`evbots.game.step_rules`); :func:`sense_sound_reference`
is the plain twin that defines them, in Python's ``math`` (the C library, as the motion
reference), and the tests hold the two to the same numbers.
"""

from __future__ import annotations

import math

import numpy as np

from evbots._numba import inline_kernel, parallel_kernel, prange
from evbots.tasks.sound_model import N_SOUND_INPUTS, NO_SOUND, SoundModel, sound_consts

__all__ = ["N_SOUND_INPUTS", "SoundModel", "sense_robot_sound", "sense_sound_batch",
           "sense_sound_reference", "sound_consts", "NO_SOUND"]

@inline_kernel
def sense_robot_sound(poses_g, goals_g, r, i0, r0, forward, side, cos_a, sin_a,
                      out):  # pragma: no cover - compiled
    """The four sound readings of robot ``r`` of one game (``poses_g (R, 3)``, ``goals_g
    (2, 2)``) into the last four entries of its input row ``out`` (module docstring)."""
    base = out.shape[0] - 4
    x = poses_g[r, 0]
    y = poses_g[r, 1]
    c = math.cos(poses_g[r, 2])
    s = math.sin(poses_g[r, 2])
    team = r % 2
    for m in range(2):  # 0 left, 1 right
        sgn = 1.0 if m == 0 else -1.0
        mx = x + forward * c - sgn * side * s
        my = y + forward * s + sgn * side * c
        ax = c * cos_a - sgn * s * sin_a  # the microphone's axis
        ay = s * cos_a + sgn * c * sin_a
        for q in range(2):  # 0 own goal, 1 opponent goal
            goal = team if q == 0 else 1 - team
            dx = goals_g[goal, 0] - mx
            dy = goals_g[goal, 1] - my
            d = math.sqrt(dx * dx + dy * dy)
            cos_b = (dx * ax + dy * ay) / d if d > 0.0 else 1.0
            u = d / r0
            out[base + 2 * q + m] = i0 * (0.5 * (1.0 + cos_b)) / (1.0 + u * u)


@parallel_kernel
def sense_sound_batch(poses, goals, active, n, i0, r0, forward, side, cos_a, sin_a,
                      out):  # pragma: no cover - compiled
    """The sound readings of every robot of every active game into the last four entries
    of ``out (G, R, n_inputs)`` (nothing when ``n`` is 0)."""
    if n == 0:
        return
    for g in prange(poses.shape[0]):
        if active[g]:
            for r in range(poses.shape[1]):
                sense_robot_sound(poses[g], goals[g], r, i0, r0, forward, side, cos_a, sin_a,
                                  out[g, r])


def sense_sound_reference(poses: np.ndarray, goals: np.ndarray, active: np.ndarray,
                          model: SoundModel, out: np.ndarray) -> np.ndarray:
    """The plain twin of :func:`sense_sound_batch` (the definition, module docstring),
    robot by robot in Python's ``math``; returns ``out``."""
    n, i0, r0, forward, side, cos_a, sin_a = sound_consts(model)
    for g in range(poses.shape[0]):
        if not active[g]:
            continue
        for r in range(poses.shape[1]):
            x, y, h = (float(v) for v in poses[g, r])
            c, s = math.cos(h), math.sin(h)
            team = r % 2
            for m, sgn in enumerate((1.0, -1.0)):
                mx, my = x + forward * c - sgn * side * s, y + forward * s + sgn * side * c
                ax, ay = c * cos_a - sgn * s * sin_a, s * cos_a + sgn * c * sin_a
                for q, goal in enumerate((team, 1 - team)):
                    dx = float(goals[g, goal, 0]) - mx
                    dy = float(goals[g, goal, 1]) - my
                    d = math.sqrt(dx * dx + dy * dy)
                    cos_b = (dx * ax + dy * ay) / d if d > 0.0 else 1.0
                    u = d / r0
                    out[g, r, out.shape[2] - n + 2 * q + m] = \
                        i0 * (0.5 * (1.0 + cos_b)) / (1.0 + u * u)
    return out
