"""``evbots net``: create, inspect, draw and convert network files (docs/networks.md, 4.5).

Mounted by the main command as ``evbots net``. Bad files give one line on stderr
(``error: FILE: fault``) and exit status 2, never a traceback.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import TYPE_CHECKING

import typer

from evbots.cli.errors import refuse_existing
from evbots.limits import MAX_NETWORKS, MAX_NEURONS, MAX_SEED

if TYPE_CHECKING:
    from evbots.networks.genome import Network

app = typer.Typer(
    help="Evolvable neural networks: new (Table 5.2), info, draw (4.5.2), convert.",
    no_args_is_help=True,
)


def _fail(message: str) -> typer.Exit:
    typer.echo(f"error: {message}", err=True)
    return typer.Exit(2)


def _load(path: Path, index: int) -> tuple[Network, int]:
    from evbots.networks.files import load_networks
    from evbots.networks.genome import NetworkError

    try:
        nets = load_networks(path)
    except NetworkError as e:
        raise _fail(str(e)) from None
    if not 0 <= index < len(nets):
        raise _fail(f"{path}: no network {index} (the file holds {len(nets)})")
    return nets[index], len(nets)


_INDEX = typer.Option(0, "--index", "-i", help="Which network of a population file.")


@app.command("new")
def new(
    out: Path = typer.Option(..., "--out", "-o", help="File to write (.json: JSON, else binary)."),
    seed: int = typer.Option(0, "--seed", "-s", min=0, max=MAX_SEED,
                             help="Seed of the numpy Generator."),
    n_inputs: int = typer.Option(150, "--inputs", min=1, max=MAX_NEURONS,
                                 help="Number of inputs L."),
    n_internal: int = typer.Option(60, "--internal", min=0, max=MAX_NEURONS,
                                   help="Internal sigmoid neurons."),
    count: int = typer.Option(1, "--count", "-n", min=1, max=MAX_NETWORKS,
                              help="Networks (binary files only)."),
    force: bool = typer.Option(False, "--force", help="Overwrite an existing --out file."),
) -> None:
    """Write initial networks of Table 5.2 (0.6 feedforward, 0.2 feedback, U(-1, 1))."""
    import numpy as np

    from evbots.networks.files import save_networks
    from evbots.networks.genome import NetworkError
    from evbots.networks.initial import initial_network

    refuse_existing(out, force)

    rng = np.random.default_rng(seed)
    nets = [initial_network(rng, n_inputs=n_inputs, n_internal=n_internal) for _ in range(count)]
    try:
        save_networks(out, nets)
    except NetworkError as e:
        raise _fail(f"{out}: {e}") from None
    except OSError as e:
        raise _fail(f"{out}: cannot write ({e.strerror or e})") from None
    s = nets[0].summary()
    typer.echo(
        f"wrote {out}: {count} network(s), {s['inputs']} inputs, {s['internal']} internal, "
        f"{s['outputs']} outputs, {s['connections']} connections (first network)"
    )


@app.command("info")
def info(
    file: Path = typer.Argument(..., help="A network file (binary population or JSON)."),
    json_out: bool = typer.Option(False, "--json", help="Print the counts as JSON."),
    index: int = _INDEX,
) -> None:
    """Print a network's sizes, connection counts and unit types."""
    net, total = _load(file, index)
    s = {"file": str(file), "index": index, "networks_in_file": total, **net.summary()}
    if json_out:
        typer.echo(json.dumps(s))
        return
    for key, value in s.items():
        typer.echo(f"{key:>18}: {value}")


@app.command("draw")
def draw(
    file: Path = typer.Argument(..., help="A network file (binary population or JSON)."),
    png: Path = typer.Option(..., "--png", help="PNG file to write."),
    index: int = _INDEX,
    title: str = typer.Option("", "--title", help="Figure title (default: file name)."),
) -> None:
    """Draw a network as in 4.5.2 (inputs in a column, line width ~ |weight|)."""
    from evbots.networks.drawing import draw_network

    net, _ = _load(file, index)
    try:
        draw_network(net, png, title=title or f"{file.name} [{index}]")
    except OSError as e:
        raise _fail(f"{png}: cannot write ({e.strerror or e})") from None
    typer.echo(f"wrote {png}")


@app.command("convert")
def convert(
    file: Path = typer.Argument(..., help="A network file (binary population or JSON)."),
    out: Path = typer.Option(..., "--out", "-o", help="File to write (.json: JSON, else binary)."),
    index: int | None = typer.Option(None, "--index", "-i", help="Only this network."),
    force: bool = typer.Option(False, "--force", help="Overwrite an existing --out file."),
) -> None:
    """Convert between the binary population and the JSON controller formats."""
    from evbots.networks.files import load_networks, save_networks
    from evbots.networks.genome import NetworkError

    refuse_existing(out, force)

    try:
        nets = load_networks(file)
    except NetworkError as e:
        raise _fail(str(e)) from None
    if index is not None:
        if not 0 <= index < len(nets):
            raise _fail(f"{file}: no network {index} (the file holds {len(nets)})")
        nets = [nets[index]]
    try:
        save_networks(out, nets)
    except NetworkError as e:
        raise _fail(f"{out}: {e}") from None
    except OSError as e:
        raise _fail(f"{out}: cannot write ({e.strerror or e})") from None
    typer.echo(f"wrote {out}: {len(nets)} network(s)")
