"""``evbots sense SCENE.json``: what one robot's video range finder sees (Fig 4.4b).

The rules are in docs/sensors.md.

* ``--json`` prints ``{"rays": {"wall": [160], "red_robot": [...], "green_robot": [...],
  "red_goal": [...], "green_goal": [...]}, "inputs": [150]}``: rays in inches by world
  colour, left to right; inputs in the observer's team view (docs/sensors.md order), in (0, 1].
* ``--png PATH`` draws the scene with the sensor fan: walls black, goals as large
  coloured discs, robots as small coloured discs with heading ticks, the rays from the
  observer to where they stop, coloured by what they hit.
* Neither: a short text summary.

A bad scene gets one line on stderr and exit status 2.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import TYPE_CHECKING

import typer

from evbots.cli.errors import fail
from evbots.simulation.params import OBJECT_TYPES, TEAMS

if TYPE_CHECKING:
    from evbots.simulation.scene import Scene, SceneObservation

__all__ = ["draw_scene", "sense"]

_RAY_COLOURS = {-1: "#f2c80f", 0: "#555555", 1: "#d62728", 2: "#2ca02c", 3: "#ff7f0e",
                4: "#1f9e89"}
_RAY_LABELS = {-1: "nothing within range", 0: "wall", 1: "red robot", 2: "green robot",
               3: "red goal", 4: "green goal"}


def sense(scene: Path = typer.Argument(..., help="Scene JSON file."),
          json_out: bool = typer.Option(False, "--json", help="Print rays and inputs as JSON."),
          png: Path | None = typer.Option(None, "--png",
                                          help="Draw the scene and sensor fan to this PNG.")
          ) -> None:
    """Sense a scene from its observer robot: the 5 x 160 range vectors and 150 inputs."""
    from evbots.simulation.scene import SceneError, load_scene, observe_scene

    try:
        sc = load_scene(scene)
        obs = observe_scene(sc)
    except SceneError as exc:
        raise fail(str(exc)) from None
    if png is not None:
        try:
            draw_scene(sc, obs, png)
        except OSError as exc:
            raise fail(f"{png}: cannot write the PNG: {exc.strerror or exc}") from None
    if json_out:
        typer.echo(json.dumps(obs.to_json()))
    elif png is None:
        import numpy as np

        r = sc.robots[sc.observer]
        typer.echo(f"observer robots[{sc.observer}] ({TEAMS[r.team]}) at ({r.x:g}, {r.y:g}),"
                   f" heading {np.degrees(r.heading):g} deg, world {sc.world.name!r}")
        for i, t in enumerate(OBJECT_TYPES):
            seen = int((obs.kind == i).sum())
            near = float(obs.rays[i].min())
            typer.echo(f"  {t:12s} rays hit: {seen:3d}   nearest: {near:6.2f} in")
        typer.echo(f"  inputs: {obs.inputs.size} values in [{obs.inputs.min():.3f}, "
                   f"{obs.inputs.max():.3f}]")
    else:
        typer.echo(f"wrote {png}")


def draw_scene(scene: Scene, obs: SceneObservation, path: Path) -> None:
    """Draw ``scene`` with the observer's sensor fan (Fig 4.4b) to a PNG."""
    import matplotlib.pyplot as plt
    import numpy as np
    from matplotlib.collections import LineCollection
    from matplotlib.lines import Line2D

    from evbots.figures.style import TEAM_COLOURS, draw_disc, draw_walls, save
    from evbots.simulation.sensors.fan import fan_angles

    p = scene.params
    w = scene.world
    o = scene.robots[scene.observer]
    big = max(w.width, w.height) > 200
    fig, ax = plt.subplots(figsize=(7.5, 7.5) if not big else (8, 8))
    draw_walls(ax, w)
    phi = o.heading + fan_angles(p.n_rays, p.half_fov)
    ex = o.x + obs.dist * np.cos(phi)
    ey = o.y + obs.dist * np.sin(phi)
    # The pie piece of the fan (Fig 4.4b), then every ray coloured by what it hit.
    ax.fill(np.r_[o.x, ex], np.r_[o.y, ey], color="#fff3b0", alpha=0.6, zorder=2, lw=0)
    segs = np.stack([np.stack([np.full_like(ex, o.x), np.full_like(ey, o.y)], axis=1),
                     np.stack([ex, ey], axis=1)], axis=1)
    colours = [_RAY_COLOURS[int(k)] for k in obs.kind]
    ax.add_collection(LineCollection(list(segs), colors=colours, linewidths=0.7, zorder=5))
    hit = obs.kind >= 0
    ax.scatter(ex[hit], ey[hit], s=4, c=[colours[i] for i in np.nonzero(hit)[0]], zorder=6)
    for g in scene.goals:
        draw_disc(ax, g.x, g.y, p.goal_radius, TEAM_COLOURS[TEAMS[g.team]], zorder=3,
                  alpha=0.85, hatch="xx")
    for k, r in enumerate(scene.robots):
        draw_disc(ax, r.x, r.y, p.robot_radius, TEAM_COLOURS[TEAMS[r.team]], heading=r.heading,
                  zorder=7 if k == scene.observer else 4)
    ax.add_patch(plt.Circle((o.x, o.y), p.robot_radius + 1.2, fill=False, edgecolor="blue",
                            lw=1.5, zorder=8))
    if big:
        reach = p.sensor_range + 15
        ax.set_xlim(max(0, o.x - reach), min(w.width, o.x + reach))
        ax.set_ylim(max(0, o.y - reach), min(w.height, o.y + reach))
    kinds = sorted(set(int(k) for k in obs.kind))
    handles = [Line2D([], [], color=_RAY_COLOURS[k], lw=2, label=f"ray: {_RAY_LABELS[k]}")
               for k in kinds]
    handles.append(Line2D([], [], color="blue", marker="o", markerfacecolor="none", lw=0,
                          label=f"observer robots[{scene.observer}]"))
    ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=9,
              frameon=False)
    ax.set_title(f"{w.name}: sensor fan of robots[{scene.observer}] ({TEAMS[o.team]}), "
                 f"±{np.degrees(p.half_fov):g}°, {p.n_rays} rays, range {p.sensor_range:g} in",
                 fontsize=10)
    ax.set_xlabel("x (in)")
    ax.set_ylabel("y (in)")
    save(fig, path)
