"""Top-down RGB frames of a game, rasterised with NumPy (no matplotlib per frame).

The walls are drawn once per world into a background image; each frame copies it and
fills the goal and robot discs (the colours of :mod:`evbots.figures.style`), with a dark
heading tick on every robot. Pixel row 0 is the top of the world (y up in the world).

Every task is drawn as the figures draw it (:mod:`evbots.figures.game`, docs/tasks.md): a
sound game's goals carry one-pixel rings in their team's colour, faint, where their sound
has fallen to 80, 50 and 20 % (:func:`evbots.tasks.sound_model.ring_radii`: 12, 24 and
48 in), drawn under the walls; a foraging game's food items are filled discs
(``FOOD_COLOUR`` of the figures) until eaten and then hollow, faint rings of the item's
radius; a flocking game's frames carry a faint one-pixel circle in each team's colour, of
the gathering radius (12 in), round the team's current centroid, drawn under the walls and
the robots. A Capture the Flag frame is the frame it always was, byte for byte.

The colours are those of the figures written as RGB (this module does not import
matplotlib, which takes 2 s); tests/envs/test_render_tasks.py checks they agree. A faint
colour is the figures' ``alpha`` over the white background.
"""

from __future__ import annotations

import os
import sys
import warnings
from typing import TYPE_CHECKING

import numpy as np

from evbots.simulation.params import GOAL_RADIUS, ROBOT_RADIUS
from evbots.tasks import DEFAULT_TASK, get_task
from evbots.tasks.sound_model import ring_radii
from evbots.worlds.world import World

if TYPE_CHECKING:
    from matplotlib.figure import Figure
    from matplotlib.image import AxesImage

__all__ = ["FrameRenderer", "HumanWindow", "display_available", "render_game"]

_BACKGROUND = (255, 255, 255)
_WALL = (68, 68, 68)
_ROBOT = ((214, 39, 40), (44, 160, 44))       # red, green team
_GOAL = ((255, 152, 150), (152, 223, 138))    # red, green goal
_TICK = (20, 20, 20)
_FOOD = (140, 86, 75)                         # evbots.figures.game.FOOD_COLOUR, #8c564b


def faint(colour: tuple[int, int, int], alpha: float) -> tuple[int, int, int]:
    """``colour`` drawn with ``alpha`` over the white background, as RGB."""
    return tuple(int(round(alpha * c + (1.0 - alpha) * b))  # type: ignore[return-value]
                 for c, b in zip(colour, _BACKGROUND, strict=True))


#: The sound rings, the figures' team colours at alpha 0.35 (red, green goal).
_RING = (faint(_ROBOT[0], 0.35), faint(_ROBOT[1], 0.35))
#: The gathering circles, the figures' team colours at alpha 0.5 (red, green team).
_GATHER = (faint(_ROBOT[0], 0.5), faint(_ROBOT[1], 0.5))
#: An eaten food item's ring, the figures' food colour at alpha 0.6.
_FOOD_EATEN = faint(_FOOD, 0.6)
#: Largest frame edge in pixels (bounds memory before allocating).
MAX_PIXELS = 4096


class FrameRenderer:
    """Frames of games of ``task`` in ``world`` at ``scale`` pixels per inch."""

    def __init__(self, world: World, scale: float = 3.0, task: str = DEFAULT_TASK) -> None:
        if not (np.isfinite(scale) and scale > 0):
            raise ValueError(f"render scale: expected pixels per inch > 0, got {scale}")
        self.world = world
        self.scale = float(scale)
        self.width = max(1, int(round(world.width * self.scale)))
        self.height = max(1, int(round(world.height * self.scale)))
        if max(self.width, self.height) > MAX_PIXELS:
            raise ValueError(f"render scale: a {self.width} x {self.height} frame is over "
                             f"{MAX_PIXELS} pixels wide")
        # Pixel (row, col) centre in world inches.
        self._px = (np.arange(self.width) + 0.5) / self.scale
        self._py = world.height - (np.arange(self.height) + 0.5) / self.scale
        c = world.cell_size
        ci = np.minimum((self._px / c).astype(np.int64), world.width_cells - 1)
        cj = np.minimum((self._py / c).astype(np.int64), world.height_cells - 1)
        walls = world.walls[cj[:, None], ci[None, :]]
        self._open = ~walls
        spec = get_task(task)
        self.task = spec.name
        #: Radii of the rings round each goal (inches; none without sound).
        self.rings = tuple(ring_radii(spec.sound)) if spec.sound is not None else ()
        self.food_radius = spec.food.radius if spec.food is not None else 0.0
        #: The gathering radius circled round each team's centroid (inches; 0: none).
        self.gather_radius = float(spec.gather_radius)
        self.background = np.empty((self.height, self.width, 3), dtype=np.uint8)
        self.background[:] = _BACKGROUND
        self.background[walls] = _WALL

    def _disc(self, frame: np.ndarray, x: float, y: float, r: float,
              colour: tuple[int, int, int]) -> None:
        cols = np.flatnonzero(np.abs(self._px - x) <= r)
        rows = np.flatnonzero(np.abs(self._py - y) <= r)
        if cols.size == 0 or rows.size == 0:
            return
        dx = self._px[cols][None, :] - x
        dy = self._py[rows][:, None] - y
        inside = dx * dx + dy * dy <= r * r
        block = frame[rows[0]:rows[-1] + 1, cols[0]:cols[-1] + 1]
        block[inside] = colour

    def _ring(self, frame: np.ndarray, x: float, y: float, r: float,
              colour: tuple[int, int, int], open_only: bool = False) -> None:
        """A one-pixel circle: the pixels whose centre lies within half a pixel of radius
        ``r``; only on open (not wall) pixels with ``open_only``."""
        half = 0.5 / self.scale
        cols = np.flatnonzero(np.abs(self._px - x) <= r + half)
        rows = np.flatnonzero(np.abs(self._py - y) <= r + half)
        if cols.size == 0 or rows.size == 0:
            return
        dx = self._px[cols][None, :] - x
        dy = self._py[rows][:, None] - y
        on = np.abs(np.sqrt(dx * dx + dy * dy) - r) <= half
        rs, cs = slice(rows[0], rows[-1] + 1), slice(cols[0], cols[-1] + 1)
        if open_only:
            on &= self._open[rs, cs]
        frame[rs, cs][on] = colour

    def _tick(self, frame: np.ndarray, x: float, y: float, heading: float, r: float) -> None:
        t = np.linspace(0.0, r, max(2, int(np.ceil(2 * r * self.scale))))
        cols = np.floor((x + t * np.cos(heading)) * self.scale).astype(np.int64)
        rows = np.floor((self.world.height - (y + t * np.sin(heading))) * self.scale)
        rows = rows.astype(np.int64)
        ok = (cols >= 0) & (cols < self.width) & (rows >= 0) & (rows < self.height)
        frame[rows[ok], cols[ok]] = _TICK

    def frame(self, poses: np.ndarray, goals: np.ndarray, food: np.ndarray | None = None,
              eaten: np.ndarray | None = None) -> np.ndarray:
        """uint8 ``(H, W, 3)`` frame of one game: ``poses (R, 3)`` (move order, team k %
        2; R is 8 in the flocking task, else 4), ``goals (2, 2)`` red then green; in the
        foraging task ``food (F, 2)`` and ``eaten (F,)`` (the step each item was eaten
        at, 0 while uneaten: the stepper's ``food`` and ``eaten``)."""
        out = self.background.copy()
        for k in range(2):
            for radius in self.rings:
                self._ring(out, float(goals[k, 0]), float(goals[k, 1]), radius, _RING[k],
                           open_only=True)
        if self.gather_radius > 0.0:
            for k in range(2):
                cx, cy = (float(v) for v in poses[k::2, :2].mean(axis=0))
                self._ring(out, cx, cy, self.gather_radius, _GATHER[k], open_only=True)
        for k in range(2):
            self._disc(out, float(goals[k, 0]), float(goals[k, 1]), GOAL_RADIUS, _GOAL[k])
        if food is not None:
            self._food(out, food, np.zeros(len(food)) if eaten is None else eaten)
        for r in range(poses.shape[0]):
            x, y, h = (float(v) for v in poses[r])
            self._disc(out, x, y, ROBOT_RADIUS, _ROBOT[r % 2])
            self._tick(out, x, y, h, ROBOT_RADIUS)
        return out

    def _food(self, frame: np.ndarray, food: np.ndarray, eaten: np.ndarray) -> None:
        """Uneaten items filled, eaten ones hollow (the figures' ``draw_food``)."""
        for (x, y), at in zip(food, eaten, strict=True):
            if at == 0:
                self._disc(frame, float(x), float(y), self.food_radius, _FOOD)
            else:
                self._ring(frame, float(x), float(y), self.food_radius, _FOOD_EATEN)


def display_available() -> bool:
    """Whether a window can be opened: on Linux and other X11/Wayland systems an X or
    Wayland display must be named; macOS and Windows always have one."""
    if sys.platform in ("darwin", "win32"):
        return True
    return bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))


class HumanWindow:
    """``render_mode="human"``: every ``show(frame)`` draws the frame in a matplotlib
    window (``render_fps`` frames per second at most) and returns None.

    **Decision**: where no display exists (a headless server, CI), opening a window would
    fail, so the window is not opened, a ``UserWarning`` says once why, and ``show``
    returns None as PettingZoo's render API asks; use ``render_mode="rgb_array"`` for frames
    there. matplotlib picks its own interactive backend (TkAgg where Tk exists).
    """

    def __init__(self, title: str, fps: float) -> None:
        self.title = title
        self.pause = 1.0 / float(fps)
        self.figure: Figure | None = None
        self._image: AxesImage | None = None  # made with the figure
        self._warned = False

    def show(self, frame: np.ndarray) -> None:
        if not display_available():
            if not self._warned:
                warnings.warn("render_mode='human': no display (DISPLAY and WAYLAND_DISPLAY "
                              "unset), so no window is shown; use render_mode='rgb_array' "
                              "for frames", UserWarning, stacklevel=3)
                self._warned = True
            return None
        # local: matplotlib takes 2 s to import, needed only here
        import matplotlib.pyplot as plt

        if (self.figure is None or self._image is None
                or not plt.fignum_exists(self.figure.number)):
            plt.ion()
            self.figure = plt.figure(self.title)
            ax = self.figure.add_axes((0, 0, 1, 1))
            ax.set_axis_off()
            self._image = ax.imshow(frame)
        else:
            self._image.set_data(frame)
        self.figure.canvas.draw_idle()
        plt.pause(self.pause)
        return None

    def close(self) -> None:
        if self.figure is not None:
            # local: matplotlib takes 2 s to import, needed only here
            import matplotlib.pyplot as plt

            plt.close(self.figure)
            self.figure = None


def render_game(renderer: FrameRenderer | None, window: HumanWindow | None,
                stepper) -> np.ndarray | None:
    """An environment's ``render()``: the frame of the stepper's game 0 (``"rgb_array"``),
    shown in ``window`` and None (``"human"``), or None without a renderer. The food is
    the stepper's (none outside the foraging task)."""
    if renderer is None:
        return None
    if stepper.n_games == 0:
        raise RuntimeError("render() before reset()")
    frame = renderer.frame(stepper.poses[0], stepper.goals[0], stepper.food[0],
                           stepper.eaten[0])
    if window is not None:
        window.show(frame)
        return None
    return frame
