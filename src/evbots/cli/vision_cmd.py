"""``evbots vision render|decode|calibrate|fidelity`` (docs/vision.md; dissertation 4.2, 4.4).

* ``render SCENE.json --png PATH [--noise L] [--seed S]``: the 160 × 120 image the scene's
  observer sees (the scene file of ``evbots sense``).
* ``decode IMAGE [--json] [--png PATH] [--team red|green]``: an image to the ``rays`` and
  ``inputs`` of ``evbots sense --json``; ``--png`` draws the decomposition of Fig 4.3.
* ``calibrate [--scenes N] [--noise L] [--seed S] --json``: fit K of eq 4.1.
* ``fidelity [--scenes N] [--noise L] [--seed S] --json [--png PATH]``: camera versus
  simulator over random scenes (4.4), with the paired plots of Fig 4.6.

Bad input (a bad scene or image, a bad value) gets one line on stderr and exit status 2.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import typer

from evbots.cli.errors import fail
from evbots.limits import MAX_CAMERA_NOISE, MAX_SCENES, MAX_SEED

app = typer.Typer(help="The vision pipeline: camera images to range data (eq 4.1).",
                  no_args_is_help=True)

_NOISE_HELP = ("Camera noise level L >= 0 (pixel noise 20·L, blur 1.0·L px, colour "
               "jitter 0.08·L); 0 = a perfect camera.")


def _noise(level: float):
    from evbots.vision.camera import CameraNoise

    if level > MAX_CAMERA_NOISE:
        raise fail(f"--noise {level}: must be at most {MAX_CAMERA_NOISE:g} (docs/limits.md)")
    try:
        return CameraNoise.from_level(level)
    except ValueError as exc:
        raise fail(f"--noise: {exc}") from None


def _positive(name: str, value: int) -> None:
    if value < 1:
        raise fail(f"{name} must be at least 1, got {value}")


def _write_png(path: Path, draw) -> None:
    try:
        draw()
    except OSError as exc:
        raise fail(f"{path}: cannot write the PNG: {exc.strerror or exc}") from None


def _finite(obj):
    """JSON-safe copy: non-finite floats become null."""
    if isinstance(obj, float):
        return obj if math.isfinite(obj) else None
    if isinstance(obj, dict):
        return {k: _finite(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [_finite(v) for v in obj]
    return obj


@app.command("render")
def render(scene: Path = typer.Argument(..., help="Scene JSON file (as for evbots sense)."),
           png: Path = typer.Option(..., "--png", help="Write the 160 x 120 image here."),
           noise: float = typer.Option(0.0, "--noise", help=_NOISE_HELP),
           seed: int = typer.Option(0, "--seed", min=0, max=MAX_SEED,
                                    help="Seed of the camera noise.")) -> None:
    """Render the image the scene's observer robot sees (48° field of view)."""
    import numpy as np
    from PIL import Image

    from evbots.simulation.scene import SceneError, load_scene
    from evbots.vision.camera import render_scene

    cn = _noise(noise)
    try:
        sc = load_scene(scene)
    except SceneError as exc:
        raise fail(str(exc)) from None
    img = render_scene(sc, noise=cn, rng=np.random.default_rng(seed))
    _write_png(png, lambda: Image.fromarray(img).save(png, format="PNG"))
    typer.echo(f"wrote {png}")


@app.command("decode")
def decode(image: Path = typer.Argument(..., help="A 160 x 120 RGB image (PNG, JPEG, ...)."),
           json_out: bool = typer.Option(False, "--json", help="Print rays and inputs as JSON."),
           png: Path | None = typer.Option(None, "--png",
                                           help="Draw the decomposition (Fig 4.3) here."),
           team: str = typer.Option("red", "--team",
                                    help="The observer's team (red|green), for the inputs.")
           ) -> None:
    """Decode a camera image into the range vectors and 150 inputs of evbots sense."""
    from evbots.simulation.params import OBJECT_TYPES
    from evbots.vision.decode import VisionError, decode_image, load_image, team_code

    try:
        team_code(team)
        res = decode_image(load_image(image), team, name=str(image))
    except VisionError as exc:
        raise fail(str(exc)) from None
    if png is not None:
        from evbots.vision.plots import decomposition_figure

        _write_png(png, lambda: decomposition_figure(res, png))
    if json_out:
        typer.echo(json.dumps(res.to_json()))
    elif png is None:
        typer.echo(f"{image}: {team} observer")
        for t, name in enumerate(OBJECT_TYPES):
            seen = int((res.rays[t] < 60.0).sum())
            typer.echo(f"  {name:12s} columns: {seen:3d}   nearest: {res.rays[t].min():6.2f} in")
        typer.echo(f"  inputs: {res.inputs.size} values in [{res.inputs.min():.3f}, "
                   f"{res.inputs.max():.3f}]")
    else:
        typer.echo(f"wrote {png}")


@app.command("calibrate")
def calibrate(scenes: int = typer.Option(20, "--scenes", max=MAX_SCENES,
                                         help="Scenes per object type."),
              noise: float = typer.Option(0.0, "--noise", help=_NOISE_HELP),
              seed: int = typer.Option(0, "--seed", min=0, max=MAX_SEED,
                                       help="Seed of placements and noise."),
              json_out: bool = typer.Option(False, "--json", help="Print the fit as JSON.")
              ) -> None:
    """Fit K of eq 4.1 (d = K·H/Σp) from rendered scenes at known distances."""
    from evbots.vision.calibrate import calibrate as run

    _positive("--scenes", scenes)
    cn = _noise(noise)
    report = run(scenes, seed, noise=None if cn.is_zero else cn)
    if json_out:
        typer.echo(json.dumps(_finite(report)))
        return
    typer.echo(f"K (pooled) = {report['k']:.2f} px (design {report['design_k']:.2f}); "
               f"RMS residual {report['rms_residual_in']:.2f} in "
               f"({100 * report['rms_relative_residual']:.1f} %)")
    for name, r in report["per_type"].items():
        if r["k"] is None:
            typer.echo(f"  {name:12s} no usable columns")
            continue
        typer.echo(f"  {name:12s} K = {r['k']:7.2f}  H = {r['H']:.2f} in  columns "
                   f"{r['columns']:5d}  RMS residual {r['rms_residual_in']:.2f} in")


@app.command("fidelity")
def fidelity(scenes: int = typer.Option(50, "--scenes", max=MAX_SCENES,
                                        help="Number of random scenes."),
             noise: float = typer.Option(0.0, "--noise", help=_NOISE_HELP),
             seed: int = typer.Option(0, "--seed", min=0, max=MAX_SEED,
                                      help="Seed of the scenes and the noise."),
             json_out: bool = typer.Option(False, "--json", help="Print the report as JSON."),
             png: Path | None = typer.Option(None, "--png",
                                             help="Draw the paired plots of Fig 4.6 here.")
             ) -> None:
    """Camera pipeline versus simulated sensors over random scenes (4.4)."""
    from evbots.vision import fidelity as fid

    _positive("--scenes", scenes)
    _noise(noise)
    report, sc = fid.fidelity(scenes, noise, seed)
    if png is not None:
        _write_png(png, lambda: fid.fidelity_figure(sc, png))
    if json_out:
        typer.echo(json.dumps(_finite(report)))
        return
    typer.echo(f"{report['scenes']} scenes, {report['rays']} rays counted, noise {noise:g}: "
               f"relative error {100 * report['relative_error']:.1f} % (dissertation 21.0 %), "
               f"max-range error {100 * report['max_range_error']:.2f} % (12.44 %)")
    for name, r in report["per_type"].items():
        if r["rays"]:
            typer.echo(f"  {name:12s} rays {r['rays']:5d}  relative "
                       f"{100 * r['relative_error']:5.1f} %  max-range "
                       f"{100 * r['max_range_error']:5.2f} %")
    if "without_noise" in report:
        w = report["without_noise"]
        typer.echo(f"  without noise: relative {100 * w['relative_error']:.1f} %, max-range "
                   f"{100 * w['max_range_error']:.2f} %")
    if png is not None:
        typer.echo(f"wrote {png}")
