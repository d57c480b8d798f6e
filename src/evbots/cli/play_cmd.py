"""``evbots play``: one game between two controllers (dissertation 5.1; Fig 5.6-5.8)."""

from __future__ import annotations

import json
from pathlib import Path

import typer

from evbots.cli.controller_help import CTRL_HELP
from evbots.cli.errors import fail, note, user_errors
from evbots.limits import MAX_SEED, MAX_STEPS


def play(
    world: str = typer.Option("test3", "--world", help="World name or file."),
    red: str = typer.Option(..., "--red", help="Red team's controller: " + CTRL_HELP),
    green: str = typer.Option(..., "--green", help="Green team's controller (same forms)."),
    seed: int = typer.Option(0, "--seed", min=0, max=MAX_SEED,
                             help="Seed of the placement and of the game."),
    max_steps: int = typer.Option(400, "--max-steps", min=1, max=MAX_STEPS,
                                  help="Draw at this many steps."),
    motion: str = typer.Option("nelson2003", "--motion", help="nelson2003 or exact."),
    json_out: bool = typer.Option(False, "--json", help="Print the result as JSON."),
    png: Path | None = typer.Option(None, "--png", help="Draw the game to this PNG."),
    video: Path | None = typer.Option(None, "--video", help="Write an MP4 or GIF of it."),
) -> None:
    """Play one game and print the winner and the steps."""
    from evbots.controllers.spec import parse_controller
    from evbots.game.single import play_one
    from evbots.game.types import GameOptions
    from evbots.worlds import load_world

    if motion not in ("nelson2003", "exact"):
        raise fail(f"--motion: expected nelson2003 or exact, got {motion!r}")
    if video is not None and video.suffix.lower() not in (".gif", ".mp4"):
        raise fail(f"--video {video}: the file must end in .gif or .mp4")
    if seed < 0:
        raise fail(f"--seed: must be >= 0, got {seed}")
    used = {}

    def told(team: str):
        def tell(network) -> None:
            used[team] = network
            note(f"{team}: {network.line()}")
        return tell

    with user_errors():
        w = load_world(world)
        red_ctrl = parse_controller(red).resolve(announce=told("red"))
        green_ctrl = parse_controller(green).resolve(announce=told("green"))
    game = play_one(w, red_ctrl, green_ctrl, seed=seed, max_steps=max_steps,
                    options=GameOptions(motion_model=motion))
    summary = game.summary()
    summary["red"], summary["green"] = red, green
    if png is not None:
        from evbots.figures.game import draw_game

        outcome = (f"{summary['winner']} won in {summary['steps']} steps" if summary["winner"]
                   else f"draw after {summary['steps']} steps")
        title = f"{w.name}, seed {seed}: {outcome}\nred: {red}, green: {green}"
        for team, network in used.items():  # which network a run directory stood for
            title += f"\n{team}: {network.short()}"
        draw_game(game, png, title=title)
    if video is not None:
        from evbots.figures.game import game_video

        game_video(game, video)
    if json_out:
        typer.echo(json.dumps(summary))
    else:
        who = summary["winner"] or "nobody (draw)"
        typer.echo(f"{w.name}: {red} (red) vs {green} (green): {who} after "
                   f"{summary['steps']} steps")
