"""The knowledge-based controller's decision, compiled: :func:`kb_act` (one robot) and
:func:`kb_act_batch` (many robots, parallel), the same step as
:func:`~evbots.controllers.knowledge_based.reference.kb_act_reference` bit for bit
(tests/controllers/test_knowledge_based.py).
"""

from __future__ import annotations

import numpy as np

from evbots._numba import inline_kernel, kernel, parallel_kernel, prange
from evbots.controllers.knowledge_based.avoidance import (
    _k_enemy,
    _k_extract,
    _k_own_goal,
    _k_teammate,
)
from evbots.controllers.knowledge_based.exploration import (
    _k_dead_reckon,
    _k_explore,
    _k_follow,
    _k_forward,
)
from evbots.controllers.knowledge_based.homing import _k_home
from evbots.controllers.knowledge_based.layout import (
    _BEARING,
    M_COOLDOWN,
    M_LAST_LEFT,
    M_LAST_RIGHT,
    NO_RULE,
    _k_nearest,
    _k_steps_to_contact,
)
from evbots.controllers.knowledge_based.rotation import _k_detect_stuck, _k_escape
from evbots.controllers.knowledge_based.thresholds import (
    FRONT_FIRST,
    FRONT_LAST,
    WALL_CLOSE,
    WALL_VERY_CLOSE,
)
from evbots.controllers.steering import SEEN


@kernel
def _k_act(x: np.ndarray, mem: np.ndarray, uniform: float, out: np.ndarray,
           bearing: np.ndarray) -> int:
    code = _k_decide(x, mem, uniform, out, bearing)
    mem[M_LAST_LEFT] = out[0]
    mem[M_LAST_RIGHT] = out[1]
    return code


@inline_kernel
def _k_front_clearance(x: np.ndarray) -> float:
    """The nearest thing the robot could collide with in the front sector."""
    clear = SEEN
    for g in range(FRONT_FIRST, FRONT_LAST + 1):
        v = _k_nearest(x, g)
        if v < clear:
            clear = v
    return clear


@kernel
def _k_decide(x: np.ndarray, mem: np.ndarray, uniform: float, out: np.ndarray,
              bearing: np.ndarray) -> int:
    """Table 6.1's rules in order of precedence, the first that applies acts (the package
    docstring's table); returns its behaviour code. Behaviour 9 is checked first: an
    escape under way pre-empts all, and the step's memory is kept before any rule acts."""
    wall_min, front_min = _k_detect_stuck(x, mem)
    mem[M_COOLDOWN] = max(0.0, mem[M_COOLDOWN] - 1.0)
    _k_dead_reckon(mem, uniform)
    code, rotating = _k_escape(mem, uniform, out)
    if code != NO_RULE:
        return code
    cap = _k_steps_to_contact(_k_front_clearance(x))
    wall_close = front_min < WALL_CLOSE or wall_min < WALL_VERY_CLOSE
    code = _k_home(x, mem, out, bearing)
    if code == NO_RULE:
        code = _k_explore(x, mem, uniform, out, bearing, rotating)
    if code == NO_RULE:
        code = _k_own_goal(x, mem, out, bearing, cap, wall_close)
    if code == NO_RULE:
        code = _k_teammate(x, mem, out, bearing, cap, wall_close)
    if code == NO_RULE:
        code = _k_enemy(x, mem, out, bearing, cap, wall_close)
    if code == NO_RULE:
        code = _k_extract(x, mem, out, wall_close)
    if code == NO_RULE:
        code = _k_follow(x, mem, out, bearing, wall_min, front_min, cap)
    if code == NO_RULE:
        code = _k_forward(x, mem, out, bearing, cap)
    return code


@kernel
def kb_act(inputs_row: np.ndarray, memory_row: np.ndarray, uniform: float,
           out_row: np.ndarray) -> None:
    """One robot, compiled: the same step as :func:`kb_act_reference`, written to ``out_row``.

    Args:
        inputs_row: ``(150,)`` float64 inputs.
        memory_row: ``(MEMORY_SIZE,)`` float64 memory, updated in place.
        uniform: this step's pre-drawn uniform in [0, 1).
        out_row: ``(2,)`` float64, receives ``(left, right)``.
    """
    _k_act(inputs_row, memory_row, uniform, out_row, _BEARING)


@parallel_kernel
def kb_act_batch(inputs: np.ndarray, memory: np.ndarray, uniforms: np.ndarray,
                 mask: np.ndarray, out: np.ndarray) -> None:
    """Many robots at once (parallel over robots): :func:`kb_act` on every row with ``mask``.

    Args:
        inputs: ``(N, 150)`` float64.
        memory: ``(N, MEMORY_SIZE)`` float64, rows with ``mask`` updated in place.
        uniforms: ``(N,)`` float64 in [0, 1), one per robot for this step.
        mask: ``(N,)`` bool, which rows this controller drives this step.
        out: ``(N, 2)`` float64, rows with ``mask`` receive the commands; others untouched.
    """
    for i in prange(inputs.shape[0]):
        if mask[i]:
            _k_act(inputs[i], memory[i], uniforms[i], out[i], _BEARING)
