"""Sensors and controllers of the chapter-3 experiments (3.1-3.2, 3.1.1).

See docs/sensors.md, docs/controllers.md and docs/chapter3.md.

Every controller acts through the same interface (:class:`~.single_robot.Controller`):
readings of ``n`` robots ``(n, k)`` in, wheel commands ``(n, 2)`` (left, right) out. The
rule-based wanderer reads the world only through the laser fan, like the trained network
that imitates it.

Sensors (batched over non-interacting robots, poses ``(n, 3)``):

=====================  ===========  =======================================================
sensor                 readings     meaning
=====================  ===========  =======================================================
:func:`laser_sensor`   (n, 7) f64   laser ranges (dissertation 3.1.1) divided by the 60-in range, so
                                    in (0, 1]; order of the angles, **right to left**
                                    (−90° … +90°, :func:`~evbots.simulation.sensors.fan.
                                    laser_angles`)
:func:`whisker_sensor` (n, 5) f64   whiskers (3.2), 0.0 or 1.0, at −60°, −30°, 0°,
                                    30°, 60° (right to left)
=====================  ===========  =======================================================

**Decision**: the laser readings are scaled to (0, 1] (as the 150 video inputs are,
docs/sensors.md), so that the network inputs and the rule's sums have no units.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from evbots.networks.genome import Network
from evbots.networks.packed import PackedPopulation, new_history, pack_population
from evbots.simulation.params import SENSOR_RANGE
from evbots.simulation.sensors.fan import laser_angles
from evbots.simulation.sensors.laser import laser
from evbots.simulation.sensors.whiskers import whiskers
from evbots.worlds.world import World

__all__ = [
    "RULE_GAIN",
    "RULE_REVERSE",
    "RULE_THRESHOLD",
    "NeuralController",
    "RandomController",
    "RuleBasedWanderer",
    "laser_sensor",
    "whisker_sensor",
]

#: Rule 1 gain: a wheel's command is ``RULE_GAIN`` × the mean of the scaled readings on the
#: opposite side, so a robot with nothing in range on either side drives at full speed.
RULE_GAIN = 1.0
#: Rule 2 threshold on the sum of all scaled readings (7 sensors: 0 … 7): below it the
#: right wheel is driven backwards. Chosen by simulation in `maze` and `aggregate`
#: (60-200 robots × 1000 steps for thresholds 1.0 … 5.0, docs/chapter3.md): it fires when
#: the mean reading is under about 26 in.
RULE_THRESHOLD = 3.0
#: Rule 2's right-wheel command is ``-RULE_REVERSE`` (full reverse).
RULE_REVERSE = 1.0


class _LaserSensor:
    def __init__(self, n: int, max_range: float) -> None:
        self.n = n
        self.max_range = max_range
        self.angles = laser_angles(n)

    def __call__(self, world: World, poses: np.ndarray) -> np.ndarray:
        ranges = laser(world, poses, n=self.n, max_range=self.max_range)
        return ranges[:, 0, :] / self.max_range


def laser_sensor(n: int = 7, max_range: float = SENSOR_RANGE) -> _LaserSensor:
    """The laser fan of dissertation 3.1.1 for single robots, readings scaled to (0, 1].

    The returned sensor has ``angles`` (radians, right to left) and is called as
    ``sensor(world, poses (n, 3)) -> (n, k)``.
    """
    return _LaserSensor(n, max_range)


def whisker_sensor(world: World, poses: np.ndarray) -> np.ndarray:
    """The five whiskers of dissertation 3.2 of single robots: float64 (n, 5) of 0.0 / 1.0."""
    poses = np.asarray(poses, dtype=np.float64)
    n = poses.shape[0]
    out = whiskers(world, poses[:, None, :], np.zeros((n, 0, 2)))
    return out[:, 0, :].astype(np.float64)


@dataclass
class RuleBasedWanderer:
    """The knowledge-based wanderer of 3.1.2, on the laser fan.

    * **Rule 1**: each wheel's command is proportional to the sum of the readings on the
      opposite side: ``left = gain · mean(readings at angles < 0)`` (right side) and
      ``right = gain · mean(readings at angles > 0)`` (left side); the straight-ahead
      sensor belongs to neither side. A wall close on the left slows the right wheel, so
      the robot veers right, away from it, and stays centred in corridors.
    * **Rule 2**: if the sum of all readings is below ``threshold``, the right wheel gets
      the negative command ``-reverse`` (left keeps its rule-1 value): the robot backs
      away turning clockwise, out of corners and away from walls ahead.

    Why rule 2 must fire well before a corner: under the collision rule of docs/motion.md a
    blocked robot neither moves nor turns, and a purely reactive controller then sees the
    same readings again, so any forward command into a wall is a dead end. Facing a wall
    head-on the side sensors still read far, so the sum falls only a little; hence the
    high :data:`RULE_THRESHOLD`. **Decisions**: the text gives no numbers; a full reverse
    (rather than a spin in place, ``right = -left``, which spins forever in corridors at
    any threshold high enough to fire at walls) escaped best in our sweeps. The fan covers
    only the front half, so the robot can still back into a wall it cannot see: about
    one robot in five ends blocked for good within 1000 steps in `maze`, one in ten in
    `aggregate` (docs/chapter3.md) -- "sufficient to keep robot agents from getting
    stuck ... in most environments" (3.1.2). In the narrow corridors of `maze` rule 2
    fires on most steps.

    Args:
        angles: the body angles of the readings (radians; right negative).
        gain: :data:`RULE_GAIN`; threshold: :data:`RULE_THRESHOLD`;
        reverse: :data:`RULE_REVERSE`.
    """

    angles: np.ndarray
    gain: float = RULE_GAIN
    threshold: float = RULE_THRESHOLD
    reverse: float = RULE_REVERSE

    def reset(self, n: int) -> None:
        """No memory: a purely reactive controller (eq 3.1)."""

    def __call__(self, readings: np.ndarray) -> np.ndarray:
        r = np.asarray(readings, dtype=np.float64)
        a = np.asarray(self.angles)
        left = self.gain * r[:, a < 0].mean(axis=1)
        right = self.gain * r[:, a > 0].mean(axis=1)
        corner = r.sum(axis=1) < self.threshold
        right = np.where(corner, -self.reverse, right)
        return np.stack([left, right], axis=1)


@dataclass
class RandomController:
    """The nominal random controller of 3.1.4: wheel commands unrelated to the sensors.

    Each robot's two wheel rates are drawn from N(mean, std) when a run starts
    (:meth:`reset`) and kept for the whole run; ``mean`` is the rule-based wanderer's mean
    speed command in `maze`. **Decisions**: the text gives neither the spread nor how often
    the rates change; we use the standard deviation of the wanderer's wheel commands there,
    and rates fixed per run, the reading under which "the random controller caused the
    robot agents to become stuck or ensnared very quickly" (3.1.5): a robot on a fixed arc
    either circles in free space or runs into a wall and stays blocked (rates redrawn every
    step would make a random walk that the collision rule almost never blocks for good).
    Draws come from ``rng`` only: ``n × 2`` normals per run, robot by robot.
    """

    mean: float
    std: float
    rng: np.random.Generator
    _rates: np.ndarray | None = None

    def reset(self, n: int) -> None:
        """Draw the wheel rates of ``n`` robots for the run."""
        self._rates = self.mean + self.std * self.rng.standard_normal((n, 2))

    def __call__(self, readings: np.ndarray) -> np.ndarray:
        if self._rates is None or self._rates.shape[0] != np.asarray(readings).shape[0]:
            raise RuntimeError("reset(n) before the first step")
        return self._rates.copy()


class NeuralController:
    """Robots driven by networks (docs/networks.md), through the compiled population update.

    Robot ``r`` runs ``networks[robot_net[r]]`` with its own history, which
    :meth:`reset` zeroes. The network's raw outputs are the commands (the movers clip them
    to [-1, 1]), as in 3.1.4: "the resulting network output values were applied to the
    wheel motors".
    """

    def __init__(self, networks: Network | Sequence[Network],
                 robot_net: np.ndarray | None = None) -> None:
        nets = [networks] if isinstance(networks, Network) else list(networks)
        self.packed: PackedPopulation = pack_population(nets)
        self.robot_net = None if robot_net is None else np.asarray(robot_net, dtype=np.int64)
        self.history: np.ndarray | None = None
        self._map: np.ndarray | None = None

    def reset(self, n: int) -> None:
        rn = np.zeros(n, dtype=np.int64) if self.robot_net is None else self.robot_net
        if rn.shape != (n,):
            raise ValueError(f"robot_net has {rn.shape[0]} robots, the run has {n}")
        self._map = rn
        self.history = new_history(self.packed, rn)

    def __call__(self, readings: np.ndarray) -> np.ndarray:
        if self.history is None or self._map is None:
            raise RuntimeError("reset(n) before the first step")
        return self.packed.step(np.asarray(readings, dtype=np.float64), self.history,
                                self._map)
