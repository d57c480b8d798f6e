"""Drawings of games (Fig 4.4, 5.6-5.8): walls, goals, robots, paths, sensor fans; videos."""

from __future__ import annotations

from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

from evbots.figures.style import TEAM_COLOURS, TYPE_COLOURS, draw_disc, draw_walls, save
from evbots.game.single import TEAM_NAMES, PlayedGame
from evbots.simulation.params import GOAL_RADIUS, ROBOT_RADIUS, SimParams
from evbots.simulation.sensors.fan import fan_angles
from evbots.simulation.sensors.video_compiled import sense_rays
from evbots.simulation.sensors.wall_index import build_wall_index

KIND_NAMES = ("wall", "red_robot", "green_robot", "red_goal", "green_goal")


def draw_fans(ax, game: PlayedGame, step: int, alpha: float = 0.35) -> None:
    """The 160-ray sensor fan of every robot at ``step`` (Fig 4.4b), rays coloured by the
    type they meet (grey when they reach the range without meeting anything)."""
    poses = np.ascontiguousarray(game.record.poses[0, step][None])
    goals = np.ascontiguousarray(game.record.goals[:1])
    dist, kind = sense_rays(build_wall_index(game.world), poses, goals)
    angles = fan_angles()
    for r in range(poses.shape[1]):
        x, y, h = poses[0, r]
        for k in range(0, angles.size, 4):
            a = h + angles[k]
            d = dist[0, r, k]
            colour = TYPE_COLOURS[KIND_NAMES[kind[0, r, k]]] if kind[0, r, k] >= 0 else "#bbbbbb"
            ax.plot([x, x + d * np.cos(a)], [y, y + d * np.sin(a)], color=colour, lw=0.5,
                    alpha=alpha, zorder=2)


def draw_game(game: PlayedGame, path: str | Path, fans: bool = True,
              title: str | None = None) -> None:
    """The whole game in one picture: paths (the winner's bold), start (hollow) and end
    (filled) robots, goals, and the sensor fans at the end (Fig 5.6-5.8)."""
    w = game.world
    size = 6.0 if w.width <= 200 else 9.0
    fig, ax = plt.subplots(figsize=(size, size))
    draw_walls(ax, w)
    poses = game.record.poses[0]
    goals = game.record.goals[0]
    for t, name in enumerate(TEAM_NAMES):
        draw_disc(ax, *goals[t], GOAL_RADIUS, TEAM_COLOURS[name], zorder=3, alpha=0.6)
        ax.text(goals[t][0], goals[t][1], "G", ha="center", va="center", fontsize=8,
                zorder=5)
    if fans:
        draw_fans(ax, game, poses.shape[0] - 1)
    for r in range(poses.shape[1]):
        team = TEAM_NAMES[r % 2]
        bold = game.winner == r % 2
        ax.plot(poses[:, r, 0], poses[:, r, 1], color=TEAM_COLOURS[team],
                lw=2.6 if bold else 1.0, alpha=0.9, zorder=4)
        ax.add_patch(plt.Circle(poses[0, r, :2], ROBOT_RADIUS, facecolor="none",
                                edgecolor=TEAM_COLOURS[team], lw=1.0, zorder=4))
        draw_disc(ax, *poses[-1, r, :2], ROBOT_RADIUS, TEAM_COLOURS[team],
                  heading=poses[-1, r, 2], zorder=5)
    outcome = (f"{TEAM_NAMES[game.winner]} won in {game.steps} steps" if game.winner >= 0
               else f"draw after {game.steps} steps")
    ax.set_title(title or f"{w.name}, seed {game.seed}: {outcome}")
    ax.set_xlabel("x (in)")
    ax.set_ylabel("y (in)")
    save(fig, path)


class MissingExtraError(RuntimeError):
    """An optional dependency (an extra of pyproject.toml) is not installed (one line)."""


def game_video(game: PlayedGame, path: str | Path, fps: int = 10, every: int = 1) -> None:
    """An animation of the game: GIF (Pillow) or MP4 (ffmpeg through imageio-ffmpeg)."""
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
    fig, ax = plt.subplots(figsize=(5, 5), dpi=80)
    for t in range(0, poses.shape[0], every):
        ax.clear()
        draw_walls(ax, w)
        for k, name in enumerate(TEAM_NAMES):
            draw_disc(ax, *goals[k], GOAL_RADIUS, TEAM_COLOURS[name], alpha=0.6)
        for r in range(poses.shape[1]):
            colour = TEAM_COLOURS[TEAM_NAMES[r % 2]]
            ax.plot(poses[: t + 1, r, 0], poses[: t + 1, r, 1], color=colour, lw=0.8)
            draw_disc(ax, *poses[t, r, :2], ROBOT_RADIUS, colour, heading=poses[t, r, 2])
        ax.set_title(f"{w.name}: step {t}/{game.steps}")
        ax.set_xticks([])
        ax.set_yticks([])
        fig.canvas.draw()
        frames.append(np.asarray(fig.canvas.buffer_rgba())[:, :, :3].copy())
    plt.close(fig)
    stack = np.stack(frames)
    if path.suffix.lower() == ".gif":
        iio.imwrite(path, stack, duration=1000 // fps, loop=0)
    elif path.suffix.lower() == ".mp4":
        iio.imwrite(path, stack, fps=fps, codec="libx264", plugin="FFMPEG")
    else:
        raise ValueError(f"{path}: video must be .gif or .mp4")


__all__ = ["draw_fans", "draw_game", "game_video", "MissingExtraError", "SimParams"]
