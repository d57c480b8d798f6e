"""Rotations in place: behaviour 9's escape (Table 6.1: "immobilised on out-of-view objects:
rotations of random degree") and exploration's turns to the chosen opening.

A rotation is planned into the robot's memory (back-up steps, spin steps, the spin
command, whether behaviour 1 may pre-empt it) and then played one step at a time. Plain
Python twins and compiled ones (``_k_...``) agree exactly.
"""

from __future__ import annotations

import math

import numpy as np

from evbots._numba import inline_kernel, kernel
from evbots.controllers.knowledge_based.layout import (
    B_ESCAPE,
    M_BACKUP_LEFT,
    M_BLOCK,
    M_ESCAPE_SPIN,
    M_PREV_MOMENT,
    M_PREV_SUM,
    M_SCAN_STEP,
    M_SOFT,
    M_SPIN_DIR,
    M_SPIN_LEFT,
    M_UNCHANGED,
    N_GROUPS,
    NO_RULE,
    OPP_GOAL,
    OWN_GOAL,
    WALL,
)
from evbots.controllers.knowledge_based.thresholds import (
    DEG,
    ESCAPE_BACKUP_STEPS,
    ESCAPE_MAX_DEG,
    ESCAPE_MIN_DEG,
    ESCAPE_STEP_DEG,
    FRONT_FIRST,
    FRONT_LAST,
    SPIN_PER_RADIAN_SIN,
    UNCHANGED_STEPS,
    UNCHANGED_TOL,
)
from evbots.controllers.steering import SEEN


def _plan_rotation(memory: np.ndarray, angle: float, direction: float, backup_steps: int,
                   soft: bool) -> None:
    """Plan an in-place rotation of ``angle`` degrees (``direction`` +1 left, -1 right) in
    steps of at most ``ESCAPE_STEP_DEG``, after ``backup_steps`` steps backing up. A soft
    rotation (exploration) gives way to behaviour 1; an escape (behaviour 9) does not."""
    n_spin = math.ceil(angle / ESCAPE_STEP_DEG)
    memory[M_BACKUP_LEFT] = float(backup_steps)
    memory[M_SPIN_LEFT] = float(n_spin)
    memory[M_ESCAPE_SPIN] = direction * SPIN_PER_RADIAN_SIN * math.sin(angle / n_spin * DEG)
    memory[M_SOFT] = 1.0 if soft else 0.0


def _random_rotation(memory: np.ndarray, v: float) -> None:
    """Behaviour 9's rotation of random degree from ``v`` in [0, 1): its half picks the
    direction (left below 0.5), its place inside that half the angle."""
    direction = 1.0 if v < 0.5 else -1.0
    frac = 2.0 * v if v < 0.5 else 2.0 * v - 1.0
    angle = ESCAPE_MIN_DEG + (ESCAPE_MAX_DEG - ESCAPE_MIN_DEG) * frac
    _plan_rotation(memory, angle, direction, ESCAPE_BACKUP_STEPS, False)


def _rotation_step(memory: np.ndarray) -> tuple[float, float]:
    """One step of the planned rotation (backing up first)."""
    if memory[M_BACKUP_LEFT] > 0.0:
        memory[M_BACKUP_LEFT] -= 1.0
        return -1.0, -1.0
    memory[M_SPIN_LEFT] -= 1.0
    c = memory[M_ESCAPE_SPIN]
    return -c, c


@kernel
def _k_plan_rotation(mem: np.ndarray, angle: float, direction: float, backup_steps: int,
                     soft: bool) -> None:
    n_spin = math.ceil(angle / ESCAPE_STEP_DEG)
    mem[M_BACKUP_LEFT] = float(backup_steps)
    mem[M_SPIN_LEFT] = float(n_spin)
    mem[M_ESCAPE_SPIN] = direction * SPIN_PER_RADIAN_SIN * math.sin(angle / n_spin * DEG)
    mem[M_SOFT] = 1.0 if soft else 0.0


@kernel
def _k_rotation_step(mem: np.ndarray, out: np.ndarray) -> None:
    if mem[M_BACKUP_LEFT] > 0.0:
        mem[M_BACKUP_LEFT] -= 1.0
        out[0] = -1.0
        out[1] = -1.0
        return
    mem[M_SPIN_LEFT] -= 1.0
    c = mem[M_ESCAPE_SPIN]
    out[0] = -c
    out[1] = c


@inline_kernel
def _k_random_rotation(mem: np.ndarray, v: float) -> None:
    """Compiled :func:`_random_rotation`: behaviour 9's rotation of random degree."""
    direction = 1.0 if v < 0.5 else -1.0
    frac = 2.0 * v if v < 0.5 else 2.0 * v - 1.0
    angle = ESCAPE_MIN_DEG + (ESCAPE_MAX_DEG - ESCAPE_MIN_DEG) * frac
    _k_plan_rotation(mem, angle, direction, ESCAPE_BACKUP_STEPS, False)


@inline_kernel
def _k_detect_stuck(x: np.ndarray, mem: np.ndarray) -> tuple[float, float]:
    """Behaviour 9's detection (Table 6.1, "immobilised on out-of-view objects"): count
    the steps the static readings (walls and goals: their sum, the walls' moment) stayed
    within ``UNCHANGED_TOL``. Returns (nearest wall, nearest wall in the front sector),
    read off the same loop, for behaviours 6 and 7."""
    static_sum = 0.0
    for i in range(WALL, WALL + N_GROUPS):
        static_sum += x[i]
    for i in range(OWN_GOAL, OPP_GOAL + N_GROUPS):
        static_sum += x[i]
    moment = 0.0
    wall_min = SEEN
    front_min = SEEN
    for g in range(N_GROUPS):
        v = x[WALL + g]
        moment += g * v
        if v < wall_min:
            wall_min = v
        if FRONT_FIRST <= g <= FRONT_LAST and v < front_min:
            front_min = v
    static_seen = static_sum < 3.0 * N_GROUPS
    unchanged = (abs(static_sum - mem[M_PREV_SUM]) <= UNCHANGED_TOL
                 and abs(moment - mem[M_PREV_MOMENT]) <= UNCHANGED_TOL)
    if unchanged and static_seen:
        mem[M_UNCHANGED] = mem[M_UNCHANGED] + 1.0
    else:
        mem[M_UNCHANGED] = 0.0
    mem[M_PREV_SUM] = static_sum
    mem[M_PREV_MOMENT] = moment
    return wall_min, front_min


@inline_kernel
def _k_escape(mem: np.ndarray, uniform: float, out: np.ndarray) -> tuple[int, bool]:
    """Behaviour 9's response (Table 6.1, "rotations of random degree"): after
    ``UNCHANGED_STEPS`` unchanged steps start an escape (unless one is under way), and play
    a step of an escape under way (nothing pre-empts it). Returns (``B_ESCAPE`` if it
    acted else ``NO_RULE``, whether a rotation, escape or exploration turn, is planned)."""
    rotating = mem[M_BACKUP_LEFT] > 0.0 or mem[M_SPIN_LEFT] > 0.0
    if mem[M_UNCHANGED] >= UNCHANGED_STEPS and not (rotating and mem[M_SOFT] == 0.0):
        _k_random_rotation(mem, uniform)
        mem[M_UNCHANGED] = 0.0
        mem[M_SCAN_STEP] = 0.0
        rotating = True
    if rotating and mem[M_SOFT] == 0.0:
        mem[M_SPIN_DIR] = 0.0
        mem[M_BLOCK] = 0.0
        _k_rotation_step(mem, out)
        return B_ESCAPE, rotating
    return NO_RULE, rotating
