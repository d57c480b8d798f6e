"""Public face of the robot kinematics: ``from evbots.motion import step_pose``.

A thin re-export of :mod:`evbots.simulation.motion` (docs/motion.md, eq 4.2); collisions and the
batched move of whole games live in :mod:`evbots.simulation.collisions`.
"""

from __future__ import annotations

from evbots.simulation.motion import (
    EXACT,
    MODELS,
    NELSON2003,
    model_code,
    pose_delta,
    pose_delta_reference,
    step_pose,
    wrap_angle,
    wrap_angle_reference,
)

__all__ = [
    "EXACT",
    "MODELS",
    "NELSON2003",
    "model_code",
    "pose_delta",
    "pose_delta_reference",
    "step_pose",
    "wrap_angle",
    "wrap_angle_reference",
]
