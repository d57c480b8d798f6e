"""Helpers of the browser-app tests (imported by the conftest and the tests)."""

from __future__ import annotations

import contextlib
import hashlib
import os
import socket
import threading
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any


def make_run(path: Path, generations: int = 3, **fields: Any) -> Path:
    """A finished small run (6 individuals, 60 steps) in ``path``; ``fields`` are more
    config fields (e.g. ``task="sound"``)."""
    import numba

    from evbots.evolution.config import config_from_dict
    from evbots.evolution.run import evolve
    from evbots.game.engine import play_games

    cfg = {"preset": "population4-sees", "population_size": 6, "max_steps": 60,
           "snapshot_interval": 2, "generations": generations, "network": {"n_internal": 4},
           **fields}
    threads = numba.get_num_threads()
    numba.set_num_threads(1)
    try:
        evolve(config_from_dict(cfg), path, play_games, quiet=True)
    finally:
        numba.set_num_threads(threads)
    return path


#: The Chromium the browser tests drive (Debian's package; ``EVBOTS_CHROMIUM`` to change).
CHROMIUM = Path(os.environ.get("EVBOTS_CHROMIUM", "/usr/bin/chromium"))

#: The origin the API tests' client talks to (a loopback Host the guard serves).
BASE_URL = "http://127.0.0.1:8765"


def local_client(app: Any, token: bool = True, **headers: str) -> Any:
    """A TestClient as the user's own tab: a loopback ``Host`` and, unless ``token`` is
    False, the per-launch token on every request (as the page sends it)."""
    from fastapi.testclient import TestClient

    if token:
        headers.setdefault("X-Evbots-Token", app.state.token)
    return TestClient(app, base_url=BASE_URL, headers=headers,
                      raise_server_exceptions=False)


def tree_digest(folder: Path) -> dict[str, str]:
    """Every file under ``folder`` with the hash of its bytes."""
    return {str(p.relative_to(folder)): hashlib.sha256(p.read_bytes()).hexdigest()
            for p in sorted(folder.rglob("*")) if p.is_file()}


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


@contextlib.contextmanager
def serving(app: Any) -> Iterator[str]:
    """Run ``app`` under uvicorn in a thread on a free loopback port; yield its URL."""
    import uvicorn

    port = free_port()
    srv = uvicorn.Server(uvicorn.Config(app, host="127.0.0.1", port=port,
                                        log_level="warning"))
    thread = threading.Thread(target=srv.run, daemon=True)
    thread.start()
    deadline = time.monotonic() + 30
    while not srv.started:
        if time.monotonic() > deadline or not thread.is_alive():
            raise RuntimeError("uvicorn did not start")
        time.sleep(0.05)
    try:
        yield f"http://127.0.0.1:{port}"
    finally:
        srv.should_exit = True
        thread.join(timeout=10)


def gated_replay_json(gate: Path, *args: Any) -> bytes:
    """:func:`evbots.web.replay.replay_json` that first notes its seed and process id
    (``gate/started-SEED``) and waits until ``gate/open`` exists: a replay that blocks, in
    the server's replay worker process, until the test lets it go."""
    from evbots.web.replay import replay_json

    (gate / f"started-{args[4]}").write_text(str(os.getpid()))
    deadline = time.monotonic() + 60
    while not (gate / "open").exists() and time.monotonic() < deadline:
        time.sleep(0.01)
    return replay_json(*args)


#: The examples whose trained policies `evbots serve --controller` must accept.
EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def _example(name: str) -> Any:
    import importlib.util

    spec = importlib.util.spec_from_file_location(f"example_{name}", EXAMPLES / f"{name}.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def export_policy(folder: Path, kind: str, seed: int = 0) -> str:
    """A small random policy written by an example's exporter into ``folder`` (``ppo``:
    examples/ppo_selfplay.py's controller file over a 150-8-2 MLP; ``cma``:
    examples/train_cma.py's linear one); its ``python:`` controller spec."""
    import numpy as np

    rng = np.random.default_rng(seed)
    if kind == "cma":
        mod = _example("train_cma")
        mod.export(rng.normal(0.0, 0.3, mod.N_PARAMS), folder)
        return f"python:{folder / 'policy.py'}:CMAPolicy"
    mod = _example("ppo_selfplay")  # export() needs a trained SB3 model: its pinned template
    folder.mkdir(parents=True, exist_ok=True)
    np.savez(folder / "policy.npz", n_layers=np.array(2),
             w0=rng.normal(0, 0.3, (8, 150)).astype(np.float32), b0=np.zeros(8, np.float32),
             w1=rng.normal(0, 0.5, (2, 8)).astype(np.float32), b1=np.zeros(2, np.float32))
    (folder / "policy.py").write_text(mod.controller_file(folder / "policy.npz"))
    return f"python:{folder / 'policy.py'}:PPOPolicy"
