"""The sound sensor's constants (dissertation 7.3.3; the model:
:mod:`evbots.simulation.sensors.sound`, docs/tasks.md), apart from its kernels so that the
task registry (:mod:`evbots.tasks`) and the configuration read them without loading
Numba."""

from __future__ import annotations

import math
from dataclasses import dataclass

__all__ = ["NO_SOUND", "N_SOUND_INPUTS", "RING_SHARES", "SoundModel", "ring_radii",
           "sound_consts"]

#: Sound inputs per robot (module table).
N_SOUND_INPUTS = 4
#: The drawings' rings round a sounding goal (the figures, the browser app; docs/tasks.md)
#: lie where its sound has fallen to these shares of its loudness at the source.
RING_SHARES = (0.8, 0.5, 0.2)


@dataclass(frozen=True)
class SoundModel:
    """The sound sensor's constants (module docstring); the defaults are evbots' choice:
    the microphones at the front corners of the EvBot's 5-inch-wide body, turned 45
    degrees outwards, and the intensity halved 24 inches (four robot lengths) from a
    goal."""

    i0: float = 1.0
    """Intensity at the source (the largest reading)."""
    r0: float = 24.0
    """Distance in inches at which the intensity has fallen to half (I0 / 2)."""
    mic_forward: float = 2.0
    """Microphones' distance ahead of the robot's centre, inches."""
    mic_side: float = 2.5
    """Microphones' distance to the left / right of the robot's centre line, inches."""
    mic_angle: float = 45.0
    """Angle of each microphone's axis from the heading, degrees (left +, right -)."""

    def __post_init__(self) -> None:
        if not (self.i0 > 0 and self.r0 > 0 and math.isfinite(self.i0)
                and math.isfinite(self.r0)):
            raise ValueError(f"sound: i0 and r0 must be finite and > 0, got {self.i0}, {self.r0}")
        if not (0.0 <= self.mic_angle <= 180.0):
            raise ValueError(f"sound: mic_angle must lie in [0, 180], got {self.mic_angle}")


def sound_consts(model: SoundModel | None) -> tuple:
    """The kernels' constants ``(n, i0, r0, forward, side, cos_angle, sin_angle)``; ``n``
    is :data:`N_SOUND_INPUTS`, or 0 (no sound: the kernels do nothing) for None."""
    if model is None:
        return NO_SOUND
    a = math.radians(model.mic_angle)
    return (N_SOUND_INPUTS, float(model.i0), float(model.r0), float(model.mic_forward),
            float(model.mic_side), math.cos(a), math.sin(a))


def ring_radii(model: SoundModel, shares: tuple[float, ...] = RING_SHARES) -> list[float]:
    """Distances in inches at which a goal's sound falls to ``shares`` of its loudness at
    the source: the softened inverse-square law ``1 / (1 + (r / r0)^2)`` (docs/tasks.md)
    solved for ``r`` (12, 24 and 48 in for ``r0`` 24 in); the cardioid pickup, a
    property of the microphone, not of the source, is left out."""
    return [model.r0 * math.sqrt(1.0 / s - 1.0) for s in shares]


#: :func:`sound_consts` of a task without sound.
NO_SOUND = (0, 0.0, 1.0, 0.0, 0.0, 1.0, 0.0)


