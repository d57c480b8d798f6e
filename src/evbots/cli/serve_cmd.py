"""``evbots serve``: the local browser app (runs, replays, human play; 7.3.2)."""

from __future__ import annotations

from pathlib import Path

import typer

from evbots.cli.controller_help import CTRL_HELP
from evbots.cli.errors import fail

__all__ = ["serve"]


def serve(
    folders: list[Path] = typer.Argument(None, help="Run folders (config.json and run.sqlite) "
                                         "or study folders (design.toml) to show."),
    host: str = typer.Option("127.0.0.1", "--host", help="Address to bind (loopback unless "
                             "you say otherwise)."),
    port: int = typer.Option(8765, "--port", min=1, max=65535, help="Port."),
    demos: Path = typer.Option(Path("demos"), "--demos", help="Folder for human games' "
                               "demonstrations and results (never inside a run)."),
    controller: list[str] = typer.Option(None, "--controller", help="Extra controller spec "
                                         "to offer, repeatable: " + CTRL_HELP),
    allow_host: list[str] = typer.Option(None, "--allow-host", help="A name besides "
                                         "loopback and --host that the browser may use to "
                                         "reach the server (repeatable)."),
    demos_quota: str = typer.Option("1000,500", "--demos-quota", help="FILES,MB: at most "
                                    "this many demonstration files and megabytes."),
) -> None:
    """Serve the browser app: training curves updating live, replays of any game, and
    games against evolved controllers driven from the keyboard, recorded as
    demonstrations for `evbots imitate --demos`."""
    from evbots.cli.errors import user_errors
    from evbots.evaluation.controller_spec import parse_controller

    folders = list(folders or [])
    for f in folders:
        if not f.is_dir():
            raise fail(f"{f}: no such folder")
    if demos.exists() and not demos.is_dir():
        raise fail(f"--demos {demos}: exists and is not a folder")
    specs = list(controller or [])
    with user_errors():
        for s in specs:
            parse_controller(s)
    quota = _quota(demos_quota)
    import uvicorn

    from evbots.web.app import create_app
    from evbots.web.guard import new_token

    token = new_token()
    try:
        app = create_app(folders, demos, specs, token=token,
                         hosts=(host, *(allow_host or [])), quota=quota, warm=True)
    except ValueError as exc:
        raise fail(str(exc)) from None
    if not is_loopback(host):
        typer.echo(f"warning: --host {host} is not a loopback address: other machines on "
                   "the network can reach this server and read the runs it serves (the "
                   "token guards only writes); a name they use must be given with "
                   "--allow-host (docs/web.md#security)", err=True)
    shown = "127.0.0.1" if host in ("0.0.0.0", "::", "") else host
    shown = f"[{shown}]" if ":" in shown else shown
    typer.echo(f"evbots serve: http://{shown}:{port}/?token={token} ({len(folders)} "
               f"folder(s); demonstrations in {demos})", err=True)
    uvicorn.run(app, host=host, port=port, log_level="warning")


def is_loopback(host: str) -> bool:
    """Whether ``host`` names only this machine (``localhost``, 127.0.0.0/8, ``::1``)."""
    import ipaddress

    if host.lower() == "localhost":
        return True
    try:
        return ipaddress.ip_address(host.strip("[]")).is_loopback
    except ValueError:
        return False


def _quota(text: str):  # -> evbots.web.human.Quota
    from evbots.web.human import Quota

    try:
        files, mb = text.split(",")
        quota = Quota(int(files), float(mb))
    except ValueError:
        raise fail(f"--demos-quota {text[:40]!r}: expected FILES,MB (e.g. 1000,500)") from None
    if quota.files < 1 or not quota.megabytes > 0:
        raise fail(f"--demos-quota {text[:40]!r}: both must be positive")
    return quota
