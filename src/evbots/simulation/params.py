"""Physical constants of the simulated EvBot world (4.3, Table 5.2).

See docs/motion.md and docs/sensors.md.

Units are inches and seconds (one control step is one video frame, Δt = 1 s).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

#: Robot body radius (EvBot: 5 in wide, 6.5 in long), docs/motion.md.
ROBOT_RADIUS = 3.0
#: Goal disc radius, docs/motion.md.
GOAL_RADIUS = 4.0
#: Wheel-to-wheel width w of eq 4.2.
WHEEL_BASE = 5.0
#: Wheel speed at command 1.0, in/s.
V_MAX = 4.0
#: Control step Δt of eq 4.2, s.
DT = 1.0
#: Range of the video range-finder emulation (Table 5.2), in.
SENSOR_RANGE = 60.0
#: Half field of view of the camera, radians (±24°, 4.3).
HALF_FOV = math.radians(24.0)
#: Rays per object type (160 camera columns, 4.2).
N_RAYS = 160
#: Groups per object type after min-reduction (4.2): 5 × 30 = 150 inputs.
N_GROUPS = 30
#: Object types of the range finder, in the order of the 150 inputs (world colours).
OBJECT_TYPES = ("wall", "red_robot", "green_robot", "red_goal", "green_goal")
#: Consecutive blocked steps after which a robot counts as immobilised (docs/motion.md, Decision).
IMMOBILISED_STEPS = 10
#: Robots per team and teams per game (5.1).
ROBOTS_PER_TEAM = 2
TEAMS = ("red", "green")


@dataclass(frozen=True)
class SimParams:
    """The simulator's physical parameters; the defaults are the dissertation's."""

    robot_radius: float = ROBOT_RADIUS
    goal_radius: float = GOAL_RADIUS
    wheel_base: float = WHEEL_BASE
    v_max: float = V_MAX
    dt: float = DT
    sensor_range: float = SENSOR_RANGE
    half_fov: float = HALF_FOV
    n_rays: int = N_RAYS
    n_groups: int = N_GROUPS
    immobilised_steps: int = IMMOBILISED_STEPS
