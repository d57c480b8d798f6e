"""Drawings of games (Fig 4.4, 5.6-5.8): walls, goals, robots, paths, sensor fans; videos.

Every task is drawn (docs/tasks.md): a sound game's goals carry faint rings in their
team's colour where their sound has fallen to 80, 50 and 20 % of its loudness at the
source (:func:`evbots.tasks.sound_model.ring_radii`), and the title names the task; a
foraging game draws its food (items uneaten at the end filled, eaten ones hollow), the
teams' scores in the title and no goals (they lie outside the world), and its sensor fans
see the food left at the end; a flocking game draws, faint and dashed in each team's
colour, the gathering radius round the team's centroid at the end (a team wins when all
its robots lie within it, dissertation 7.3.3).

Every drawing is a pure function of a played game (:class:`~evbots.game.single.PlayedGame`)
and of who played it (:class:`Team`): ``make_*`` return the matplotlib ``Figure`` (tests read
the drawn artists, titles and legend back), ``draw_*`` write the PNG (docs/figures.md).
"""

from __future__ import annotations

import textwrap
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.artist import Artist
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Circle

from evbots.figures.style import TEAM_COLOURS, TYPE_COLOURS, draw_disc, draw_walls, save
from evbots.game.single import TEAM_NAMES, PlayedGame
from evbots.simulation.params import GOAL_RADIUS, ROBOT_RADIUS, SimParams
from evbots.simulation.sensors.fan import fan_angles
from evbots.simulation.sensors.food import KIND_FOOD
from evbots.simulation.sensors.video_compiled import observe, sense_rays
from evbots.simulation.sensors.wall_index import build_wall_index
from evbots.tasks import DEFAULT_TASK, get_task
from evbots.tasks.sound_model import ring_radii

KIND_NAMES = ("wall", "red_robot", "green_robot", "red_goal", "green_goal", "food")
#: The foraging task's food items (docs/tasks.md), in figures and in their fans.
FOOD_COLOUR = "#8c564b"
#: The label of the legend entry of the sound task's rings.
SOUND_LABEL = "goal emitting sound (sound task)"
#: The label of the legend entry of the flocking task's gathering circles.
GATHER_LABEL = "gathering radius round the team's centroid (flocking task)"


def draw_fans(ax, game: PlayedGame, step: int, alpha: float = 0.35) -> None:
    """The 160-ray sensor fan of every robot at ``step`` (Fig 4.4b), rays coloured by the
    type they meet (grey when they reach the range without meeting anything)."""
    poses = np.ascontiguousarray(game.record.poses[0, step][None])
    goals = np.ascontiguousarray(game.record.goals[:1])
    if game.food is None:
        dist, kind = sense_rays(build_wall_index(game.world), poses, goals)
    else:
        dist, kind = _food_rays(game, poses[0], step)
    angles = fan_angles()
    for r in range(poses.shape[1]):
        x, y, h = poses[0, r]
        for k in range(0, angles.size, 4):
            a = h + angles[k]
            d = dist[0, r, k]
            colour = _ray_colour(int(kind[0, r, k]))
            ax.plot([x, x + d * np.cos(a)], [y, y + d * np.sin(a)], color=colour, lw=0.5,
                    alpha=alpha, zorder=2)


def _food_rays(game: PlayedGame, poses: np.ndarray, step: int) -> tuple[np.ndarray,
                                                                        np.ndarray]:
    """The fans of a foraging game at ``step`` (``(1, R, n_rays)`` as :func:`sense_rays`):
    each robot sees the walls, the other robots and the food still uneaten then (kind 5);
    the goals lie outside the world (docs/tasks.md)."""
    assert game.food is not None and game.food_eaten_at is not None
    left = game.food[(game.food_eaten_at == 0) | (game.food_eaten_at > step)]
    food_radius = get_task(game.task).food.radius  # type: ignore[union-attr]
    idx = build_wall_index(game.world)
    rays = []
    for r in range(poses.shape[0]):
        ox, oy, orad, okind = _discs(poses, r, left, food_radius)
        x, y, h = (float(v) for v in poses[r])
        rays.append(observe(idx, x, y, h, ox, oy, orad, okind))
    return (np.stack([d for d, _ in rays])[None], np.stack([k for _, k in rays])[None])


def _discs(poses: np.ndarray, r: int, food: np.ndarray, food_radius: float) -> tuple[
        np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The discs robot ``r`` sees: the other robots (kind 1 red, 2 green) and ``food``."""
    others = [k for k in range(poses.shape[0]) if k != r]
    return (np.concatenate([poses[others, 0], food[:, 0]]),
            np.concatenate([poses[others, 1], food[:, 1]]),
            np.concatenate([np.full(len(others), ROBOT_RADIUS),
                            np.full(len(food), food_radius)]),
            np.array([1 + k % 2 for k in others] + [KIND_FOOD] * len(food)))


def draw_sound(ax: Axes, game: PlayedGame) -> None:
    """The sound task's goals as emitters: faint rings in the goal's team colour
    (:func:`~evbots.tasks.sound_model.ring_radii`), ``ax.patches`` labelled
    ``sound ring``."""
    model = get_task(game.task).sound
    assert model is not None
    for t, name in enumerate(TEAM_NAMES):
        x, y = game.record.goals[0, t]
        for radius in ring_radii(model):
            ax.add_patch(Circle((x, y), radius, facecolor="none", edgecolor=TEAM_COLOURS[name],
                                lw=0.8, alpha=0.35, zorder=1, label="sound ring"))


def team_centroids(poses: np.ndarray) -> np.ndarray:
    """``(2, 2)``: the centroid of each team's robots in one step's ``poses (R, 3)``
    (team ``k % 2``, as :mod:`evbots.simulation.gathering` reads them)."""
    return np.array([poses[t::2, :2].mean(axis=0) for t in range(2)])


def draw_gathering(ax: Axes, game: PlayedGame, step: int | None = None) -> None:
    """The flocking task's gathering radius as a faint dashed circle in each team's colour
    round its centroid at ``step`` (default: the end), ``ax.patches`` labelled
    ``gathering circle``."""
    radius = get_task(game.task).gather_radius
    poses = game.record.poses[0]
    centres = team_centroids(poses[-1 if step is None else step])
    for t, name in enumerate(TEAM_NAMES):
        ax.add_patch(Circle(tuple(centres[t]), radius, facecolor="none",
                            edgecolor=TEAM_COLOURS[name], lw=0.8, ls="--", alpha=0.5,
                            zorder=2, label="gathering circle"))


def draw_food(ax: Axes, game: PlayedGame, step: int | None = None) -> None:
    """The foraging task's food: items uneaten at ``step`` (default: the end) filled
    (``ax.patches`` labelled ``food uneaten``), eaten ones hollow and faint (``food
    eaten``)."""
    assert game.food is not None and game.food_eaten_at is not None
    radius = get_task(game.task).food.radius  # type: ignore[union-attr]
    step = game.steps if step is None else step
    for xy, at in zip(game.food, game.food_eaten_at, strict=True):
        if at == 0 or at > step:
            ax.add_patch(Circle(xy, radius, facecolor=FOOD_COLOUR, edgecolor="black", lw=0.4,
                                zorder=3, label="food uneaten"))
        else:
            ax.add_patch(Circle(xy, radius, facecolor="none", edgecolor=FOOD_COLOUR, lw=0.8,
                                alpha=0.6, zorder=3, label="food eaten"))


def _ray_colour(kind: int) -> str:
    """A fan ray's colour: the type it meets (food brown), grey when it meets nothing."""
    if kind < 0:
        return "#bbbbbb"
    return FOOD_COLOUR if KIND_NAMES[kind] == "food" else TYPE_COLOURS[KIND_NAMES[kind]]


@dataclass(frozen=True)
class Team:
    """Who plays one colour, for a game drawing's title and legend.

    Attributes:
        controller: what the team's controller is, e.g. ``kb (knowledge-based, Table 6.1)``
            or ``runs/p4: chapter-6 best of generation 450 (runs/p4/best/best_0450.evb)``
            (:func:`evbots.evaluation.provenance.describe_controller`).
        evolved: the controller is an evolved network.
    """

    controller: str
    evolved: bool = False


def outcome_text(game: PlayedGame) -> str:
    """``red won in 74 steps`` or ``draw after 400 steps``."""
    return (f"{TEAM_NAMES[game.winner]} won in {game.steps} steps" if game.winner >= 0
            else f"draw after {game.steps} steps")


def food_text(game: PlayedGame) -> str:
    """The foraging task's scores, ``food eaten: red 5, green 2 of 10`` (``""`` in the
    other tasks)."""
    if game.food_eaten is None or game.food is None:
        return ""
    red, green = (int(n) for n in game.food_eaten)
    return f"food eaten: red {red}, green {green} of {len(game.food)}"


def task_text(game: PlayedGame) -> str:
    """The task named in a title: ``""`` for Capture the Flag (its titles are what they
    were), else its title in lower case (``homing on sound``, ``group foraging``)."""
    return "" if game.task == DEFAULT_TASK else get_task(game.task).title.lower()


def _in_world(world: Any, point: Any) -> bool:
    """Whether ``point`` lies in the world's extent (a foraging game's goals do not: they
    are moved far outside, docs/tasks.md, and are not drawn)."""
    return bool(0.0 <= point[0] <= world.width and 0.0 <= point[1] <= world.height)


def draw_game_on(ax: Axes, game: PlayedGame, fans: bool = True) -> None:
    """Draw the whole game on ``ax``: walls, both goals (discs marked G), the sensor fans
    at the end, every robot's trail (the winner's bold), its start (hollow circle) and its
    end (filled disc with a heading tick). Trails are ``ax.lines`` labelled ``red0``,
    ``green0``, ``red1``, ``green1`` (the move order)."""
    w = game.world
    draw_walls(ax, w)
    poses = game.record.poses[0]
    goals = game.record.goals[0]
    for t, name in enumerate(TEAM_NAMES):
        if not _in_world(w, goals[t]):
            continue  # a foraging game's goals lie far outside (docs/tasks.md)
        draw_disc(ax, goals[t][0], goals[t][1], GOAL_RADIUS, TEAM_COLOURS[name], zorder=3,
                  alpha=0.6)
        ax.text(goals[t][0], goals[t][1], "G", ha="center", va="center", fontsize=8,
                zorder=5)
    if get_task(game.task).sound is not None:
        draw_sound(ax, game)
    if game.food is not None:
        draw_food(ax, game)
    if get_task(game.task).gather_radius > 0.0:
        draw_gathering(ax, game)
    if fans:
        draw_fans(ax, game, poses.shape[0] - 1)
    for r in range(poses.shape[1]):
        team = TEAM_NAMES[r % 2]
        bold = game.winner == r % 2
        ax.plot(poses[:, r, 0], poses[:, r, 1], color=TEAM_COLOURS[team],
                lw=2.6 if bold else 1.0, alpha=0.9, zorder=4, label=f"{team}{r // 2}")
        ax.add_patch(Circle(poses[0, r, :2], ROBOT_RADIUS, facecolor="none",
                            edgecolor=TEAM_COLOURS[team], lw=1.0, zorder=4))
        draw_disc(ax, poses[-1, r, 0], poses[-1, r, 1], ROBOT_RADIUS, TEAM_COLOURS[team],
                  heading=poses[-1, r, 2], zorder=5)


def task_handles(games: Sequence[PlayedGame]) -> list[Artist]:
    """The legend entries of what a task adds to the drawings of ``games`` (one task): the
    sound task's rings; the foraging task's food, uneaten and eaten (those drawn); the
    flocking task's gathering circles."""
    game = games[0]
    handles: list[Artist] = []
    if get_task(game.task).sound is not None:
        handles.append(Line2D([], [], marker="o", ms=11, mfc="none", mec="#777777", alpha=0.6,
                              ls="none", label=SOUND_LABEL))
    if get_task(game.task).gather_radius > 0.0:
        handles.append(Line2D([], [], color="#777777", lw=0.8, ls="--", alpha=0.7,
                              label=GATHER_LABEL))
    eaten = [g.food_eaten_at for g in games if g.food_eaten_at is not None]
    if any(np.any(at == 0) for at in eaten):
        handles.append(Line2D([], [], marker="o", ms=5, mfc=FOOD_COLOUR, mec="black",
                              ls="none", label="food item, uneaten at the end"))
    if any(np.any(at > 0) for at in eaten):
        handles.append(Line2D([], [], marker="o", ms=5, mfc="none", mec=FOOD_COLOUR,
                              ls="none", label="food item, eaten (hollow)"))
    return handles


def _has_goals(game: PlayedGame) -> bool:
    """Whether the game's goals lie in the world: a capture task's (the foraging and the
    flocking tasks move them far outside, docs/tasks.md)."""
    return get_task(game.task).end == "capture"


def legend_handles(teams: Sequence[Team] | None, winner: bool, fans: bool,
                   goals: bool = True, extra: Sequence[Artist] = ()) -> list[Artist]:
    """The legend of a game drawing: each team's trail and controller kind, the winner's
    bold trail, start circles, end discs, the two goals (with ``goals``), a task's
    entries (``extra``, :func:`task_handles`) and (with ``fans``) the rays."""
    handles: list[Artist] = []
    for k, name in enumerate(TEAM_NAMES):
        if teams is None:
            what = "trail"
        else:
            what = "evolved network" if teams[k].evolved else teams[k].controller
        handles.append(Line2D([], [], color=TEAM_COLOURS[name], lw=1.6,
                              label=f"{name} team: {what}"))
    if winner:
        handles.append(Line2D([], [], color="#555555", lw=2.6, label="the winners' trails (bold)"))
    handles.append(Line2D([], [], marker="o", ms=8, mfc="none", mec="#555555", ls="none",
                          label="start positions"))
    handles.append(Line2D([], [], marker="o", ms=8, mfc="#999999", mec="black", ls="none",
                          label="end positions (tick: heading)"))
    for k, name in enumerate(TEAM_NAMES if goals else ()):
        other = TEAM_NAMES[1 - k]
        handles.append(Line2D([], [], marker="o", ms=11, mfc=TEAM_COLOURS[name], alpha=0.6,
                              mec="black", ls="none",
                              label=f"G: {name} goal ({other} wins by reaching it)"))
    handles.extend(extra)
    if fans:
        handles.append(Line2D([], [], color="#bbbbbb", lw=1.0,
                              label="sensor rays at the end (coloured by what they meet)"))
    return handles


def game_title(game: PlayedGame, teams: Sequence[Team] | None = None,
               where: str | None = None, width: int = 72) -> str:
    """``test3, seed 0: red won in 74 steps`` and, with ``teams``, a line per team naming
    its controller (wrapped to ``width`` characters); a task other than Capture the Flag
    is named before the outcome (``test1, seed 3: homing on sound, red won in 17 steps``).
    """
    task = task_text(game)
    head = (f"{where or f'{game.world.name}, seed {game.seed}'}: "
            f"{task + ', ' if task else ''}{outcome_text(game)}")
    lines = textwrap.wrap(head, width) + ([food_text(game)] if food_text(game) else [])
    if teams is None:
        return "\n".join(lines)
    for k, name in enumerate(TEAM_NAMES):
        lines += textwrap.wrap(f"{name}: {teams[k].controller}", width,
                               subsequent_indent="    ")
    return "\n".join(lines)


def make_game_figure(game: PlayedGame, teams: Sequence[Team] | None = None,
                     fans: bool = True, title: str | None = None) -> Figure:
    """The whole game in one picture (Fig 5.6-5.7), with a legend below the world.

    Args:
        teams: who plays red and who plays green (:class:`Team`); named in the title and,
            by kind (evolved network or the controller's name), in the legend.
        fans: draw the 160-ray fans of every robot at the end.
        title: replaces the title's first line (``world, seed: outcome``).

    ``fig.axes[0]`` holds the drawing, ``fig.legends[0]`` the legend.
    """
    w = game.world
    size = 6.0 if w.width <= 200 else 9.0
    # in inches from the bottom: legend (1.25), the x axis' labels (0.45), the world
    # (square, 0.8 of the width), the title (1.0)
    side = 0.8 * size * min(1.0, w.height / w.width)
    height = 1.7 + side + 1.0
    fig = Figure(figsize=(size, height))
    ax = fig.add_axes((0.1, 1.7 / height, 0.8, side / height))
    draw_game_on(ax, game, fans)
    ax.set_title(game_title(game, teams, title), fontsize=9.5)
    ax.set_xlabel("x (in)")
    ax.set_ylabel("y (in)")
    handles = legend_handles(teams, game.winner >= 0, fans, _has_goals(game),
                             task_handles([game]))
    fig.legend(handles=handles, loc="upper center",
               ncols=2, fontsize=7.5, frameon=False, bbox_to_anchor=(0.5, 1.3 / height))
    return fig


def draw_game(game: PlayedGame, path: str | Path, fans: bool = True,
              title: str | None = None, teams: Sequence[Team] | None = None) -> None:
    """Write :func:`make_game_figure` to ``path`` (PNG)."""
    save(make_game_figure(game, teams, fans, title), path)


def make_strip_figure(games: Sequence[PlayedGame], panel_titles: Sequence[str],
                      teams: Sequence[Team] | None = None, title: str | None = None,
                      fans: bool = False) -> Figure:
    """Fig 5.8: games side by side, one panel per game (the same world and start), each
    titled ``(a) panel_titles[0]``, ``(b) …`` and the game's outcome; one legend below.

    ``fig.axes[k]`` is panel k.
    """
    if not games or len(games) != len(panel_titles):
        raise ValueError(f"{len(games)} games for {len(panel_titles)} panel titles")
    n = len(games)
    w = games[0].world
    panel = 3.4 if w.width <= 200 else 4.2
    height = panel + 1.9
    fig = Figure(figsize=(panel * n + 0.4, height))
    grid = fig.add_gridspec(1, n, left=0.03, right=0.97, top=1.0 - 1.15 / height,
                            bottom=0.6 / height, wspace=0.08)
    for k, (game, text) in enumerate(zip(games, panel_titles, strict=True)):
        ax = fig.add_subplot(grid[0, k])
        draw_game_on(ax, game, fans)
        lines = [part for line in f"({chr(ord('a') + k)}) {text}".splitlines()
                 for part in textwrap.wrap(line, int(panel * 11))]
        score = [food_text(game)] if food_text(game) else []
        ax.set_title("\n".join([*lines, outcome_text(game), *score]), fontsize=8)
        ax.set_xticks([])
        ax.set_yticks([])
    task = task_text(games[0])
    if title:
        title = f"{title} ({task})" if task else title
        fig.suptitle("\n".join(textwrap.wrap(title, int(fig.get_figwidth() * 13))),
                     fontsize=10)
    handles = legend_handles(teams, any(g.winner >= 0 for g in games), fans,
                             _has_goals(games[0]), task_handles(games))
    fig.legend(handles=handles,
               loc="lower center", ncols=min(4, max(2, n)), fontsize=7.5, frameon=False,
               bbox_to_anchor=(0.5, 0.0))
    return fig


def draw_strip(games: Sequence[PlayedGame], panel_titles: Sequence[str], path: str | Path,
               teams: Sequence[Team] | None = None, title: str | None = None) -> None:
    """Write :func:`make_strip_figure` to ``path`` (PNG)."""
    save(make_strip_figure(games, panel_titles, teams, title), path)


class MissingExtraError(RuntimeError):
    """An optional dependency (an extra of pyproject.toml) is not installed (one line)."""


def game_video(game: PlayedGame, path: str | Path, fps: int = 10, every: int = 1,
               progress: Callable[[int, int], None] | None = None) -> None:
    """An animation of the game: GIF (Pillow) or MP4 (ffmpeg through imageio-ffmpeg).

    ``progress(frames_done, frames)`` is called after each frame is drawn."""
    # local: imageio takes 0.3 s to import, needed only here
    import imageio.v3 as iio

    path = Path(path)
    if path.suffix.lower() == ".mp4":
        try:
            import imageio_ffmpeg  # noqa: F401
        except ImportError:
            raise MissingExtraError(f"{path}: MP4 needs the video extra (pip install "
                                    "'evbots[video]'); a .gif needs nothing") from None
    w = game.world
    poses = game.record.poses[0]
    goals = game.record.goals[0]
    frames = []
    steps = range(0, poses.shape[0], every)
    fig, ax = plt.subplots(figsize=(5, 5), dpi=80)
    for t in steps:
        ax.clear()
        draw_walls(ax, w)
        for k, name in enumerate(TEAM_NAMES):
            if _in_world(w, goals[k]):
                draw_disc(ax, goals[k][0], goals[k][1], GOAL_RADIUS, TEAM_COLOURS[name],
                          alpha=0.6)
        if get_task(game.task).sound is not None:
            draw_sound(ax, game)
        if game.food is not None:
            draw_food(ax, game, t)
        if get_task(game.task).gather_radius > 0.0:
            draw_gathering(ax, game, t)
        for r in range(poses.shape[1]):
            colour = TEAM_COLOURS[TEAM_NAMES[r % 2]]
            ax.plot(poses[: t + 1, r, 0], poses[: t + 1, r, 1], color=colour, lw=0.8)
            draw_disc(ax, poses[t, r, 0], poses[t, r, 1], ROBOT_RADIUS, colour,
                      heading=poses[t, r, 2])
        ax.set_title(f"{w.name}: step {t}/{game.steps}")
        ax.set_xticks([])
        ax.set_yticks([])
        fig.canvas.draw()
        # pyplot types its canvas as the base class; the figures' backend is Agg's
        rgba = fig.canvas.buffer_rgba()  # type: ignore[attr-defined]
        frames.append(np.asarray(rgba)[:, :, :3].copy())
        if progress is not None:
            progress(len(frames), len(steps))
    plt.close(fig)
    stack = np.stack(frames)
    if path.suffix.lower() == ".gif":
        iio.imwrite(path, stack, duration=1000 // fps, loop=0)
    elif path.suffix.lower() == ".mp4":
        iio.imwrite(path, stack, fps=fps, codec="libx264", plugin="FFMPEG")
    else:
        raise ValueError(f"{path}: video must be .gif or .mp4")


__all__ = ["FOOD_COLOUR", "GATHER_LABEL", "SOUND_LABEL", "Team", "draw_fans", "draw_food",
           "draw_game_on", "draw_game", "draw_gathering", "draw_sound", "draw_strip",
           "food_text", "game_title", "task_handles", "task_text", "team_centroids",
           "game_video", "legend_handles", "make_game_figure", "make_strip_figure",
           "outcome_text", "MissingExtraError", "SimParams"]
