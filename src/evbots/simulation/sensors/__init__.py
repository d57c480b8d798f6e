"""The robots' sensors (docs/sensors.md; dissertation 4.2-4.4, 3.1.1, 3.2).

============================ ============================================================
module                       contents
============================ ============================================================
:mod:`.raycast`              exact ray casting against wall cells and discs (the
                             primitive), reference and compiled
:mod:`.wall_index`           per-world wall rectangles bucketed into tiles
:mod:`.video_reference`      video range-finder emulation, plain NumPy (the definition)
:mod:`.video_compiled`       the same, compiled: serial per-robot and parallel batched
:mod:`.reduction`            range vectors, team view, min-reduction to 150 inputs
:mod:`.whiskers`             five tactile whiskers (dissertation 3.2)
:mod:`.laser`                laser range fan (dissertation 3.1.1)
:mod:`.sound`                two microphones hearing the goals (the sound task, 7.3.3;
                             docs/tasks.md), reference and compiled
:mod:`.bench`                sensing benchmark (reference against compiled)
============================ ============================================================

Video sensor output per robot: ``dist[160]`` float64 inches (≤ 60) and ``kind[160]`` int8
(−1 none, 0 wall, 1 red robot, 2 green robot, 3 red goal, 4 green goal), rays left to
right; controller inputs float64 ``(150,)`` in ``(0, 1]``, layout in :mod:`.reduction`.
"""

from evbots.simulation.sensors.laser import laser, laser_reference
from evbots.simulation.sensors.reduction import (
    group_bounds,
    inputs_from_rays,
    rays_by_type,
    team_view,
)
from evbots.simulation.sensors.video_compiled import (
    observe,
    observe_rays,
    sense_inputs,
    sense_rays,
)
from evbots.simulation.sensors.video_reference import (
    observe_reference,
    sense_inputs_reference,
    sense_rays_reference,
)
from evbots.simulation.sensors.wall_index import WallIndex, build_wall_index
from evbots.simulation.sensors.whiskers import whiskers, whiskers_reference

__all__ = [
    "WallIndex", "build_wall_index", "group_bounds", "inputs_from_rays", "laser",
    "laser_reference", "observe", "observe_rays", "observe_reference", "rays_by_type",
    "sense_inputs",
    "sense_inputs_reference", "sense_rays", "sense_rays_reference", "team_view", "whiskers",
    "whiskers_reference",
]
