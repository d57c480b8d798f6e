"""Simulated versus camera sensors (docs/vision.md; dissertation 4.4, Fig 4.6).

The dissertation compared, over 10 scenes, the range vectors of its real camera pipeline
with the simulator's for the same configuration: "an error of 21.0 % when compared to
simulated values ... about 12.44 % error with regard to the maximum range". Here the
"real" camera is the synthetic one (:mod:`evbots.vision.camera`) decoded by the pipeline
(:mod:`evbots.vision.decode`), so the comparison measures what the image route itself
loses: pixel quantisation of eq 4.1 and, optionally, camera noise.

Scenes
    Scene ``i`` uses the built-in world ``worlds[i % len(worlds)]`` (default: the three
    testing worlds and ``train4``, ``train7``), a random placement
    (:func:`evbots.worlds.random_placement`: 4 robots, 2 goals) and a random observer
    among the four robots, all drawn from one generator seeded by ``seed``. Camera noise
    comes from an independent stream of the same seed, so the scenes do not depend on the
    noise level.

Which rays count
    For every scene, type ``t`` (world colours) and ray ``k``, the pair of readings
    ``(d_sim, d_cam)`` counts when **either reading is below the maximum range** (60 in):
    something was seen by one of the two. Rays where both read 60 are agreement on
    "nothing" and are left out (counting them would drown the error in zeros).

Errors (fractions), averaged over the counted rays
    * ``relative_error``: ``|d_cam − d_sim| / d_sim`` (the dissertation's 21.0 %);
    * ``max_range_error``: ``|d_cam − d_sim| / 60`` (its 12.44 %);
    * ``per_type``: the same for each object type, with the number of counted rays;
    * ``inputs_error``: mean and max of ``|x_cam − x_sim|`` over the 150 controller inputs.

:func:`fidelity` returns the report for the requested noise and, when that noise is not
zero, the same report on the same scenes without noise under ``"without_noise"``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from evbots.simulation.params import OBJECT_TYPES, SENSOR_RANGE, SimParams
from evbots.simulation.sensors.fan import fan_angles
from evbots.simulation.sensors.reduction import inputs_from_rays, rays_by_type
from evbots.simulation.sensors.video_compiled import observe
from evbots.vision.camera import (
    DEFAULT_CAMERA,
    CameraModel,
    CameraNoise,
    placement_objects,
    render,
)
from evbots.vision.decode import decode_image
from evbots.worlds import load_world, random_placement
from evbots.worlds.world import World

__all__ = ["DEFAULT_WORLDS", "FidelityScene", "error_report", "fidelity", "fidelity_figure",
           "make_scenes"]

#: Worlds the fidelity scenes cycle through.
DEFAULT_WORLDS = ("test1", "test2", "test3", "train4", "train7")


@dataclass(frozen=True, eq=False)
class FidelityScene:
    """One scene and both sensors' readings.

    Attributes:
        world: the world; robots: ``(4, 3)`` poses; goals: ``(2, 2)``; observer: index.
        image: the rendered ``uint8`` image; sim, cam: ``(5, 160)`` world-colour rays;
        sim_inputs, cam_inputs: ``(150,)`` team-view inputs.
    """

    world: World
    robots: np.ndarray
    goals: np.ndarray
    observer: int
    image: np.ndarray
    sim: np.ndarray
    cam: np.ndarray
    sim_inputs: np.ndarray
    cam_inputs: np.ndarray


def make_scenes(n: int, seed: int = 0, noise: CameraNoise | None = None,
                worlds: tuple[str, ...] = DEFAULT_WORLDS,
                camera: CameraModel = DEFAULT_CAMERA,
                params: SimParams | None = None) -> list[FidelityScene]:
    """Render and decode ``n`` random scenes (module docstring)."""
    params = params or SimParams()
    place_seq, noise_seq = np.random.SeedSequence(seed).spawn(2)
    rng = np.random.default_rng(place_seq)
    noise_rng = np.random.default_rng(noise_seq)
    out = []
    for i in range(n):
        world = load_world(worlds[i % len(worlds)])
        p = random_placement(world, rng)
        observer = int(rng.integers(p.robots.shape[0]))
        team = observer % 2
        x, y, h = p.robots[observer]
        objs = placement_objects(p.robots, p.goals, observer, params.robot_radius,
                                 params.goal_radius)
        img = render(world, x, y, h, *objs, camera=camera, noise=noise, rng=noise_rng,
                     params=params)
        res = decode_image(img, team, camera, params.sensor_range, params.n_groups)
        d, k = observe(world, x, y, h, *objs, params=params)
        sim = rays_by_type(d, k, params.sensor_range)
        out.append(FidelityScene(world, p.robots, p.goals, observer, img, sim, res.rays,
                                 inputs_from_rays(sim, team, params.n_groups,
                                                  params.sensor_range), res.inputs))
    return out


def error_report(scenes: list[FidelityScene], max_range: float = SENSOR_RANGE) -> dict:
    """The error summary of a list of scenes (module docstring for the definitions)."""
    sim = np.stack([s.sim for s in scenes])  # (n, 5, rays)
    cam = np.stack([s.cam for s in scenes])
    counted = (sim < max_range) | (cam < max_range)
    diff = np.abs(cam - sim)
    rel = diff / sim
    per_type = {}
    for t, name in enumerate(OBJECT_TYPES):
        m = counted[:, t]
        nt = int(m.sum())
        per_type[name] = {
            "rays": nt,
            "relative_error": float(rel[:, t][m].mean()) if nt else None,
            "max_range_error": float(diff[:, t][m].mean() / max_range) if nt else None,
        }
    n = int(counted.sum())
    x_sim = np.stack([s.sim_inputs for s in scenes])
    x_cam = np.stack([s.cam_inputs for s in scenes])
    dx = np.abs(x_cam - x_sim)
    return {
        "scenes": len(scenes),
        "rays": n,
        "relative_error": float(rel[counted].mean()) if n else None,
        "max_range_error": float(diff[counted].mean() / max_range) if n else None,
        "per_type": per_type,
        "inputs_error": {"mean": float(dx.mean()), "max": float(dx.max())},
        "max_abs_range_error_in": float(diff[counted].max()) if n else 0.0,
    }


def fidelity(n_scenes: int = 50, noise_level: float = 0.0, seed: int = 0,
             worlds: tuple[str, ...] = DEFAULT_WORLDS,
             camera: CameraModel = DEFAULT_CAMERA) -> tuple[dict, list[FidelityScene]]:
    """Compare camera and simulator over ``n_scenes`` random scenes (4.4).

    Returns the JSON report (``{"scenes", "noise", "seed", "relative_error",
    "max_range_error", "per_type", ...}``, plus ``"without_noise"`` when the noise level
    is positive) and the noisy scenes (for :func:`fidelity_figure`).
    """
    if n_scenes < 1:
        raise ValueError(f"need at least one scene, got {n_scenes}")
    noise = CameraNoise.from_level(noise_level)
    scenes = make_scenes(n_scenes, seed, noise, worlds, camera)
    report = {"noise": noise_level, "seed": seed, **error_report(scenes),
              "dissertation": {"relative_error": 0.210, "max_range_error": 0.1244}}
    if not noise.is_zero:
        clean = make_scenes(n_scenes, seed, None, worlds, camera)
        report["without_noise"] = error_report(clean)
    return report, scenes


def _draw_fan(ax, scene: FidelityScene, rays: np.ndarray, params: SimParams) -> None:
    """Fig 4.4 (b) style: the 'pie piece' of nearest readings and the hits per type."""
    from evbots.figures.style import TYPE_COLOURS

    x, y, h = scene.robots[scene.observer]
    ang = h + fan_angles(params.n_rays, params.half_fov)
    nearest = rays.min(axis=0)
    px = x + nearest * np.cos(ang)
    py = y + nearest * np.sin(ang)
    ax.fill(np.r_[x, px], np.r_[y, py], color="#ffe680", alpha=0.6, zorder=2, lw=0)
    for t, name in enumerate(OBJECT_TYPES):
        m = rays[t] < params.sensor_range
        if m.any():
            ax.scatter(x + rays[t, m] * np.cos(ang[m]), y + rays[t, m] * np.sin(ang[m]),
                       s=5, color=TYPE_COLOURS[name], zorder=5)


def _draw_scene(ax, scene: FidelityScene, params: SimParams) -> None:
    # local: matplotlib takes 2 s to import, needed only here
    import matplotlib.pyplot as plt

    from evbots.figures.style import TEAM_COLOURS, draw_disc, draw_walls

    draw_walls(ax, scene.world)
    for q, (gx, gy) in enumerate(scene.goals):
        draw_disc(ax, gx, gy, params.goal_radius, TEAM_COLOURS["red" if q % 2 == 0 else
                                                              "green"], alpha=0.45)
    for r, (rx, ry, rh) in enumerate(scene.robots):
        draw_disc(ax, rx, ry, params.robot_radius,
                  TEAM_COLOURS["red" if r % 2 == 0 else "green"], heading=rh)
        if r == scene.observer:
            ax.add_patch(plt.Circle((rx, ry), params.robot_radius + 1.5, fill=False,
                                    edgecolor="blue", lw=1.5, zorder=6))


def fidelity_figure(scenes: list[FidelityScene], path, n_pairs: int = 3,
                    params: SimParams | None = None) -> None:
    """The paired plots of Fig 4.6: per scene, the simulated readings and the camera's
    over the scene drawing, and the camera image itself."""
    # local: matplotlib takes 2 s to import, needed only here
    import matplotlib.pyplot as plt

    from evbots.figures.style import save

    params = params or SimParams()
    chosen = _interesting(scenes, n_pairs)
    fig, axes = plt.subplots(len(chosen), 3, figsize=(13, 4.3 * len(chosen)), squeeze=False,
                             gridspec_kw={"width_ratios": [1, 1, 1.25]})
    for row, i in enumerate(chosen):
        s = scenes[i]
        x, y, _ = s.robots[s.observer]
        span = params.sensor_range + 8
        for col, (rays, label) in enumerate(((s.sim, "simulated"), (s.cam, "camera"))):
            ax = axes[row, col]
            _draw_scene(ax, s, params)
            _draw_fan(ax, s, rays, params)
            ax.set_xlim(x - span, x + span)
            ax.set_ylim(y - span, y + span)
            team = "red" if s.observer % 2 == 0 else "green"
            ax.set_title(f"scene {i} ({s.world.name}, {team} observer): {label}", fontsize=9)
            ax.tick_params(labelsize=7)
            if row == 0 and col == 0:
                # local: matplotlib takes 2 s to import, needed only here
                from matplotlib.lines import Line2D

                from evbots.figures.style import TYPE_COLOURS

                ax.legend(handles=[Line2D([], [], color=TYPE_COLOURS[n], marker="o", lw=0,
                                          label=n.replace("_", " ")) for n in OBJECT_TYPES],
                          loc="upper left", fontsize=7, framealpha=0.9)
        ax = axes[row, 2]
        ax.imshow(s.image, interpolation="nearest")
        ax.axhline(s.image.shape[0] / 2 - 0.5, color="white", lw=0.6, ls=":")
        err = np.abs(s.cam - s.sim)
        m = (s.sim < params.sensor_range) | (s.cam < params.sensor_range)
        rel = float((err[m] / s.sim[m]).mean()) if m.any() else 0.0
        ax.set_title(f"camera image (mean relative error {100 * rel:.1f} %)", fontsize=9)
        ax.set_xlabel("column (ray) k", fontsize=8)
        ax.set_ylabel("row", fontsize=8)
        ax.tick_params(labelsize=7)
    fig.suptitle("Fig 4.6: simulated vs camera range sensors", fontsize=11)
    fig.tight_layout()
    save(fig, path)


def _interesting(scenes: list[FidelityScene], n: int) -> list[int]:
    """Up to ``n`` scenes, preferring those where robots or goals are in view."""
    score = [int(((s.sim[1:] < SENSOR_RANGE) | (s.cam[1:] < SENSOR_RANGE)).sum())
             for s in scenes]
    order = sorted(range(len(scenes)), key=lambda i: (-min(score[i], 1), i))
    return sorted(order[:n])


