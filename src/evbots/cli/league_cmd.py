"""``evbots league add / play / table / retire / study`` (docs/league.md)."""

from __future__ import annotations

import json
import sys
from pathlib import Path

import typer

from evbots.cli.controller_help import CTRL_HELP, announce_network
from evbots.cli.errors import fail, user_errors

app = typer.Typer(help="A rating league: every controller on one OpenSkill scale.",
                  no_args_is_help=True)

LEAGUE_OPT = typer.Option(Path("league"), "--league", help="The league directory.")
TASK_HELP = ("The task the league plays (docs/tasks.md; evbots tasks lists them): set by "
             "the first add (default ctf); later, it must be the league's.")


@app.command("add")
def add(
    name: str = typer.Argument(..., help="The entrant's name (unique in the league)."),
    ctrl: str = typer.Argument(..., help="A controller: " + CTRL_HELP),
    league: Path = LEAGUE_OPT,
    task: str | None = typer.Option(None, "--task", help=TASK_HELP),
) -> None:
    """Add an entrant (creates the league on first use); networks are frozen into it."""
    from evbots.league.entrants import add_entrant

    with user_errors():
        entrant = add_entrant(league, name, ctrl, announce=announce_network(), task=task)
    typer.echo(f"added {entrant.name} ({entrant.spec}) to {league}")


@app.command("retire")
def retire(
    name: str = typer.Argument(..., help="The entrant to stop scheduling."),
    undo: bool = typer.Option(False, "--undo", help="Schedule it again."),
    league: Path = LEAGUE_OPT,
) -> None:
    """Stop scheduling an entrant; its games and rating stay in the table."""
    from evbots.league.entrants import retire_entrant

    with user_errors():
        retire_entrant(league, name, retired=not undo)
    typer.echo(f"{name}: {'active' if undo else 'retired'}")


@app.command("play")
def play(
    games: int = typer.Option(240, "--games", help="Games to play (even: reciprocal pairs)."),
    worlds: str = typer.Option("test1,test2,test3", "--worlds",
                               help="Comma-separated worlds, used in rotation."),
    seed: int = typer.Option(1, "--seed", help="Seed of the starts and game seeds."),
    max_steps: int = typer.Option(400, "--max-steps", help="Time limit of a game."),
    round_pairs: int = typer.Option(128, "--round-pairs",
                                    help="Reciprocal pairs per round (ratings update "
                                         "between rounds)."),
    json_out: bool = typer.Option(False, "--json", help="Print the summary as JSON."),
    league: Path = LEAGUE_OPT,
    task: str | None = typer.Option(None, "--task", help=TASK_HELP),
) -> None:
    """Play reciprocal pairs, the most uncertain results first, and update the ratings
    (in the league's task)."""
    from evbots.league.play import play_league

    names = [w.strip() for w in worlds.split(",") if w.strip()]
    with user_errors():
        summary = play_league(league, games=games, worlds=names, seed=seed,
                              max_steps=max_steps, round_pairs=round_pairs,
                              log=None if json_out else typer.echo, task=task)
    if json_out:
        typer.echo(json.dumps(summary))
    else:
        typer.echo(f"{summary['games']} games in {summary['seconds']:.1f} s "
                   f"({summary['games_per_minute']:,.0f} games/min)")


@app.command("table")
def table(
    json_out: bool = typer.Option(False, "--json", help="Print the table as JSON."),
    league: Path = LEAGUE_OPT,
) -> None:
    """The ratings (sorted by ordinal) beside a Bradley-Terry fit of all results."""
    from evbots.league.table import league_table

    with user_errors():
        data = league_table(league)
    if json_out:
        typer.echo(json.dumps(data, indent=1))
        return
    _print_table(data)


def _print_table(data: dict) -> None:
    from rich import box
    from rich.console import Console
    from rich.table import Table

    t = Table(title=f"league {data['league']}: {data['games']} games", box=box.SIMPLE_HEAD)
    for col in ("#", "name", "mu", "sigma", "ordinal", "games", "W", "L", "D", "BT",
                "BT #"):
        if col == "name":
            t.add_column(col, overflow="fold")
        else:
            t.add_column(col, justify="right", no_wrap=True)
    for r in data["entrants"]:
        t.add_row(str(r["rank"]), r["name"] + (" (retired)" if r["retired"] else ""),
                  f"{r['mu']:.2f}", f"{r['sigma']:.2f}", f"{r['ordinal']:.2f}",
                  str(r["games"]), str(r["wins"]), str(r["losses"]), str(r["draws"]),
                  f"{r['bt_strength']:+.2f}", str(r["bt_rank"] or "-"))
    # A pipe or file gets the whole table; a terminal gets its own width.
    console = Console(width=None if sys.stdout.isatty() else 160)
    console.print(t)
    bt = data["bradley_terry"]
    if bt["kendall_tau"] is None:
        console.print("Bradley-Terry check: too few entrants with games to compare")
    else:
        console.print(f"OpenSkill ordinal against Bradley-Terry strength: Kendall tau "
                      f"{bt['kendall_tau']:.3f} (p = {bt['p_value']:.2g}, "
                      f"{bt['compared']} entrants; {bt['rule']})")


def study(
    study_dir: Path = typer.Argument(..., help="A study directory (design.toml, runs/)."),
    games: int = typer.Option(2000, "--games", help="Games to play (even)."),
    worlds: str = typer.Option("test1,test2,test3", "--worlds",
                               help="Comma-separated worlds, used in rotation."),
    seed: int = typer.Option(1, "--seed"),
    max_steps: int = typer.Option(400, "--max-steps"),
    league: Path | None = typer.Option(None, "--league",
                                       help="The league directory (default STUDY/league)."),
    json_out: bool = typer.Option(False, "--json", help="Print the result as JSON."),
) -> None:
    """Rate a study's bests (every condition, seed, generation) and kb, by generation,
    in the study's task (design.toml; its baseline joins kb, docs/tasks.md).

    The figure is a continuous Fig 6.3: LEAGUE/figures/rating_by_generation.png, with its
    data in LEAGUE/study_league.json.
    """
    from evbots.league.study import league_for_study

    if not study_dir.is_dir():
        raise fail(f"{study_dir}: no such study directory")
    names = [w.strip() for w in worlds.split(",") if w.strip()]
    with user_errors():
        result = league_for_study(study_dir, league or study_dir / "league", games=games,
                                  worlds=names, seed=seed, max_steps=max_steps,
                                  log=None if json_out else typer.echo)
    if json_out:
        typer.echo(json.dumps(result))
    else:
        typer.echo(f"figure: {result['figure']}")
