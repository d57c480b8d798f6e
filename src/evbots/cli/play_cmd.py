"""``evbots play``: one game between two controllers (dissertation 5.1; Fig 5.6-5.8).

``evbots play --red CTRL --green CTRL [--png P] [--video V]`` plays one game;
``evbots play RUN --generations 50,150,250 --png P`` draws the Fig 5.8 strip, one game per
generation from the same start (docs/figures.md).
"""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path
from typing import Any

import typer

from evbots.cli.controller_help import CTRL_HELP, announce_network
from evbots.cli.errors import check_writable, fail, user_errors
from evbots.cli.tasks_cmd import TASK_HELP, check_task, played_task
from evbots.limits import MAX_SEED, MAX_STEPS

#: Panels of a Fig 5.8 strip at most (the dissertation's has eight).
MAX_STRIP_PANELS = 12
PLACEMENTS = ("uniform", "goal_unseen", "out_of_sight")


def _generations(text: str) -> list[int]:
    gens: list[int] = []
    for part in text.split(","):
        part = part.strip()
        if not part.isdigit():
            raise fail(f"--generations: {part!r} is not a generation (a whole number >= 0); "
                       "expected e.g. 50,150,250")
        gens.append(int(part))
    if not 1 <= len(gens) <= MAX_STRIP_PANELS:
        raise fail(f"--generations: 1 to {MAX_STRIP_PANELS} generations, got {len(gens)}")
    return gens


def _placement(world: Any, kind: str, seed: int) -> Any:
    import numpy as np

    from evbots.simulation.sight import goal_unseen_placement
    from evbots.worlds import random_placement

    rng = np.random.default_rng(seed)
    if kind == "uniform":
        return random_placement(world, rng)
    return goal_unseen_placement(world, rng, turning=kind == "out_of_sight")


def play(
    run: Path | None = typer.Argument(None, help="With --generations: the run directory "
                                      "whose networks play (Fig 5.8)."),
    world: str = typer.Option("test3", "--world", help="World name or file."),
    red: str | None = typer.Option(None, "--red", help="Red team's controller: " + CTRL_HELP),
    green: str | None = typer.Option(None, "--green", help="Green team's controller; with "
                                     "--generations, the opponent in every panel (default: "
                                     "the generation's network, as in Fig 5.8)."),
    generations: str | None = typer.Option(None, "--generations", help="Fig 5.8 strip: "
                                           "comma-separated generations of RUN, one game "
                                           "each from the same start; each plays "
                                           "RUN/best/best_GGGG.evb (the chapter-6 best) if "
                                           "it exists, else that generation's "
                                           "training-fittest. Needs --png."),
    placement: str | None = typer.Option(None, "--placement", help="Start positions from "
                                         "--seed: uniform; goal_unseen (redrawn until no "
                                         "robot sees the opponent goal); out_of_sight (until "
                                         "none would see it even by turning). Default: "
                                         "uniform for one game, out_of_sight for "
                                         "--generations."),
    seed: int = typer.Option(0, "--seed", min=0, max=MAX_SEED,
                             help="Seed of the placement and of the game."),
    max_steps: int = typer.Option(400, "--max-steps", min=1, max=MAX_STEPS,
                                  help="Draw at this many steps."),
    motion: str = typer.Option("nelson2003", "--motion", help="nelson2003 or exact."),
    json_out: bool = typer.Option(False, "--json", help="Print the result as JSON."),
    fittest: bool = typer.Option(False, "--fittest", help="A run directory given as --red "
                                 "or --green stands for its training-fittest network (as "
                                 "RUN:fittest), not its chapter-6 best."),
    png: Path | None = typer.Option(None, "--png", help="Draw the game (or the strip) to "
                                    "this PNG."),
    video: Path | None = typer.Option(None, "--video", help="Write an MP4 or GIF of it."),
    task: str | None = typer.Option(None, "--task", help=TASK_HELP + " Default: the task "
                                    "of the run (--generations) or of the run directories "
                                    "among --red and --green, else ctf."),
) -> None:
    """Play one game and print the winner and the steps; or, with RUN --generations, one
    game per generation side by side (Fig 5.8)."""
    from evbots.game.types import GameOptions, is_motion_model
    from evbots.tasks import get_task
    from evbots.worlds import load_world

    if not is_motion_model(motion):
        raise fail(f"--motion: expected nelson2003 or exact, got {motion!r}")
    if placement is not None and placement not in PLACEMENTS:
        raise fail(f"--placement: expected uniform, goal_unseen or out_of_sight, got "
                   f"{placement!r}")
    if video is not None and video.suffix.lower() not in (".gif", ".mp4"):
        raise fail(f"--video {video}: the file must end in .gif or .mp4")
    options = GameOptions(motion_model=motion, task=check_task(task or "ctf"))
    for flag, path in (("--png", png), ("--video", video)):
        if path is not None:  # before the games, not after them
            check_writable(path, flag)
    if generations is not None or run is not None:
        if run is None or generations is None:
            raise fail("a run directory and --generations go together: evbots play RUN "
                       "--generations 50,150,250 --png OUT.png (or use --red/--green)")
        if red is not None:
            raise fail("--red: with --generations red plays the run's networks")
        if video is not None:
            raise fail("--video: draws one game; the strip is a --png")
        if png is None:
            raise fail("--generations draws a strip: give --png OUT.png")
        with user_errors():
            w = load_world(world)
        if task is None:  # the run's networks play the run's task (docs/tasks.md)
            with user_errors():
                from evbots.evolution.run_dir import load_run_config

                options = dataclasses.replace(options, task=load_run_config(run).task)
        _strip(run, _generations(generations), w, green, placement or "out_of_sight", seed,
               max_steps, options, png, json_out)
        return
    if red is None or green is None:
        raise fail("give --red and --green (or RUN --generations ... --png for Fig 5.8)")
    from evbots.evaluation.controller_spec import parse_controller
    from evbots.evaluation.provenance import describe_controller
    from evbots.figures.game import Team
    from evbots.game.single import play_one

    with user_errors():
        w = load_world(world)
        specs = [parse_controller(red, fittest), parse_controller(green, fittest)]
        options = dataclasses.replace(options, task=played_task(task, *specs))
        n_in = get_task(options.task).n_inputs()
        resolved = [s.resolve_with_source(n_in) for s in specs]
        for (_, used), team in zip(resolved, ("red", "green"), strict=True):
            if used is not None:
                announce_network(f"{team}: ")(used)
        ctrls = [c for c, _ in resolved]
        start = _placement(w, placement or "uniform", seed)
    game = play_one(w, ctrls[0], ctrls[1], seed=seed, max_steps=max_steps, options=options,
                    placement=start)
    summary = game.summary()
    summary["red"], summary["green"] = red, green
    if options.task != "ctf":  # a ctf summary is what it was before the option
        summary["task"] = options.task
    if png is not None:
        from evbots.figures.game import draw_game

        with user_errors():
            teams = [Team(*describe_controller(s, used))
                     for s, (_, used) in zip(specs, resolved, strict=True)]
        where = f"{w.name}, seed {seed}" + (f", {placement}" if placement not in
                                            (None, "uniform") else "")
        draw_game(game, png, teams=teams, title=where)
    if video is not None:
        from evbots.cli.progress import progress_bar
        from evbots.figures.game import game_video

        with progress_bar("play: video", "frames", enabled=not json_out) as report:
            game_video(game, video, progress=report)
    if json_out:
        typer.echo(json.dumps(summary))
    else:
        who = summary["winner"] or "nobody (draw)"
        typer.echo(f"{w.name}: {red} (red) vs {green} (green): {who} after "
                   f"{summary['steps']} steps")


def _strip(run: Path, gens: list[int], w: Any, green: str | None, placement: str, seed: int,
           max_steps: int, options: Any, png: Path, json_out: bool) -> None:
    """Fig 5.8: one game per generation of ``run`` from the same start, drawn side by side."""
    from evbots.evaluation.controller_spec import check_inputs, parse_controller
    from evbots.evaluation.provenance import describe_controller, generation_network
    from evbots.figures.game import Team, draw_strip, outcome_text
    from evbots.game.single import play_one
    from evbots.tasks import get_task

    if not (run / "config.json").is_file():
        raise fail(f"{run}: not a run directory (no config.json)")
    with user_errors():
        sources = [generation_network(run, g) for g in gens]
        n_in = get_task(options.task).n_inputs()
        for s in sources:
            check_inputs(s.network, str(s.path), n_in)
        opponent = None
        if green is not None:
            spec = parse_controller(green)
            net, used = spec.resolve_with_source(n_in)
            if used is not None:
                announce_network("green: ")(used)
            opponent = (net, spec, used)
        start = _placement(w, placement, seed)
    games, titles, rows = [], [], []
    for s in sources:
        other = s.network if opponent is None else opponent[0]
        game = play_one(w, s.network, other, seed=seed, max_steps=max_steps,
                        options=options, placement=start)
        games.append(game)
        titles.append(f"generation {s.generation}: {s.kind}\n{s.path.name}")
        rows.append({"generation": s.generation, "network": s.kind, "file": str(s.path),
                     **game.summary()})
    if opponent is None:
        teams = [Team("the panel's network", True), Team("the panel's network", True)]
        who = "both teams play the generation's network (Fig 5.8)"
    else:
        label, evolved = describe_controller(opponent[1], opponent[2])
        teams = [Team("the panel's network", True), Team(label, evolved)]
        who = f"red plays the generation's network, green {label}"
    title = (f"{run}: one game per generation in {w.name}, the same start ({placement} "
             f"placement, seed {seed}, {max_steps} steps at most); {who}")
    draw_strip(games, titles, png, teams=teams, title=title)
    if json_out:
        typer.echo(json.dumps({"run": str(run), "world": w.name, "seed": seed,
                               "placement": placement, "png": str(png), "games": rows}))
        return
    for s, game in zip(sources, games, strict=True):
        typer.echo(f"generation {s.generation} ({s.describe()}): {outcome_text(game)}")
    typer.echo(f"wrote {png}")
