"""Rotations in place: behaviour 9's escape (Table 6.1: "immobilised on out-of-view objects:
rotations of random degree") and exploration's turns to the chosen opening.

A rotation is planned into the robot's memory (back-up steps, spin steps, the spin
command, whether behaviour 1 may pre-empt it) and then played one step at a time. Plain
Python twins and compiled ones (``_k_...``) agree exactly.
"""

from __future__ import annotations

import math

import numpy as np

from evbots._numba import kernel
from evbots.controllers.knowledge_based.layout import (
    M_BACKUP_LEFT,
    M_ESCAPE_SPIN,
    M_SOFT,
    M_SPIN_LEFT,
)
from evbots.controllers.knowledge_based.thresholds import (
    DEG,
    ESCAPE_BACKUP_STEPS,
    ESCAPE_MAX_DEG,
    ESCAPE_MIN_DEG,
    ESCAPE_STEP_DEG,
    SPIN_PER_RADIAN_SIN,
)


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
