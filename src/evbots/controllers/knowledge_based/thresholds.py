"""The knowledge-based controller's thresholds and gains, behaviour by behaviour
(dissertation Table 6.1; the package docstring says how each is used, and why the
exploration constants were chosen)."""

from __future__ import annotations

import math

# ---------------------------------------------------------------- thresholds (Table 6.1)
#: SEEN (a reading below it means the object type is seen) is the shared one of
#: :mod:`evbots.controllers.steering`.
#: Behaviour 1: wheel-difference gain on the heading error (see the module docstring).
TURN_GAIN = 0.6
#: Largest wheel-command difference used when steering while moving.
MAX_TURN_DIFF = 1.2
#: Behaviour 1: forward speed (command) when homing on the opponent goal.
HOME_SPEED = 1.0
#: Behaviour 1: obstacle points nearer than the goal are passed at least this far (in)
#: from the robot's centre line (robot radius 3 in + 1.5 in).
PASS_MARGIN_IN = 4.5
#: Behaviour 2: own goal nearer than this (x 60 in = 24 in) makes the robot turn away.
OWN_GOAL_RANGE = 0.4
#: Behaviours 2 and 5: aim this far (radians, 35 deg) past the object, on its far side.
AWAY_ANGLE = math.radians(35.0)
#: Behaviours 2, 3 and 5: forward speed while steering around an object.
AVOID_SPEED = 0.8
#: Behaviour 3: teammate nearer than this (24 in) is avoided.
TEAMMATE_RANGE = 0.4
#: Behaviour 3: aim this far (radians, 30 deg) to the right of the teammate.
PASS_ANGLE = math.radians(30.0)
#: Behaviour 4: enemy robot nearer than this (15 in) is blocked (driven at).
ENEMY_CLOSE = 0.25
#: Behaviour 4: at most this many consecutive blocking steps...
BLOCK_STEPS = 6
#: ...then this many steps during which close enemies are avoided instead (behaviour 5).
BLOCK_COOLDOWN = 25
#: Behaviour 5: enemy robot nearer than this (36 in) is avoided.
ENEMY_AVOID_RANGE = 0.6
#: Behaviour 6: groups ``FRONT_FIRST..FRONT_LAST`` (about +-11 deg) form the front sector.
FRONT_FIRST, FRONT_LAST = 8, 21
#: Behaviour 6: a wall in the front sector nearer than this (7.2 in from the centre,
#: 4.2 in from the body) triggers extraction...
WALL_CLOSE = 0.12
#: ...as does a wall anywhere in view nearer than this (4.8 in from the centre).
WALL_VERY_CLOSE = 0.08
#: Behaviour 6: spin command (turns asin(1.6 x 0.5) = 53 deg per step).
SPIN_CMD = 0.5
#: Behaviour 7: forward speed is the front clearance divided by this, capped at 1.
CLEAR_SPEED_SCALE = 0.4
#: Behaviour 7: slowest forward speed while following walls.
MIN_SPEED = 0.3
#: Every moving behaviour: the forward speed is capped so that one step ends at least
#: ``CONTACT_IN`` inches (robot radius 3 in plus a margin) from the nearest wall, robot or
#: own goal in the front sector: ``cap = (clearance x 60 in - CONTACT_IN) / 4 in``.
CONTACT_IN = 3.5
RANGE_IN = 60.0
STEP_IN = 4.0
#: Behaviour 9: static readings unchanged for this many steps means immobilised...
UNCHANGED_STEPS = 3
#: ...where "unchanged" means a change of the sums of at most this much.
UNCHANGED_TOL = 1e-6
#: Behaviour 9: steps backing up (command -1, -1) before the random rotation.
ESCAPE_BACKUP_STEPS = 1
#: Behaviour 9: the random rotation's angle range, degrees.
ESCAPE_MIN_DEG = 60.0
ESCAPE_MAX_DEG = 270.0
#: Behaviour 9: largest rotation per step (a spin of command 0.625 turns 90 deg).
ESCAPE_STEP_DEG = 90.0
#: Behaviours 7 and 8 (exploration): every ``RUN_STEPS`` steps of moving, the robot looks
#: around: ``SCAN_VIEWS`` views ``SCAN_STEP_DEG`` apart, spinning in place between them. A
#: quick look beats a complete one: against the 40 unevolved networks in ``test3`` (seed-2
#: positions, used for tuning only) 8 x 45 deg won 76.8 % of the games, 6 x 60 deg 75.9 %,
#: 5 x 72 deg 80.5 %. In each view every window of
#: ``OPENING_GROUPS`` neighbouring groups (8 deg) is an opening as deep as its nearest
#: wall, robot or own goal; the robot then turns to the best opening seen (score below)
#: and drives on through it.
RUN_STEPS = 15
SCAN_VIEWS = 5
SCAN_STEP_DEG = 72.0
OPENING_GROUPS = 5
#: Every opening scores up to ``SCAN_NOISE`` (x 60 in) more at random (the step's
#: uniform), so that equal openings are chosen at random.
SCAN_NOISE = 0.05
#: Between look-arounds the robot holds the course of the chosen opening (behaviours 7
#: and 8) while it is within ``HOLD_MAX`` (radians, 20 deg) of straight ahead and clear for
#: ``HOLD_CLEAR_IN`` inches; otherwise it follows the open space.
HOLD_MAX = 20.0 * math.pi / 180.0
HOLD_CLEAR_IN = 12.0
#: Turns to the chosen opening smaller than this (radians, 2 deg) are skipped.
MIN_TURN = 2.0 * math.pi / 180.0
#: Exploration heading: the robot keeps its own heading by dead reckoning (eq 4.2 on its
#: own last commands, skipped when its readings show it did not move), and a preferred
#: direction, drawn at random every ``PREF_STEPS`` steps. A view scores its depth plus
#: ``PREF_WEIGHT`` x cos(view heading - preferred direction), so each robot pushes on
#: through the maze in its own direction instead of bouncing inside one room.
PREF_STEPS = 80
PREF_WEIGHT = 0.5
#: Wheel base and wheel speed of eq 4.2 (docs/motion.md), for the dead reckoning.
WHEEL_BASE_IN = 5.0
#: Spin command turning ``phi`` radians in place: asin(8 c / 5) = phi (eq 4.2).
SPIN_PER_RADIAN_SIN = 5.0 / 8.0
#: Radians per degree (one multiplication, the same in Python and in the kernels).
DEG = math.pi / 180.0
