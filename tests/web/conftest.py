"""Fixtures of the browser-app tests: a tiny real run (real engine), a study holding it, an
app over them with its demonstrations folder, and a running server on a loopback port."""

from __future__ import annotations

import shutil
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).parent))

from web_helpers import CHROMIUM, local_client, make_run, serving  # noqa: E402


@pytest.fixture(scope="session")
def web_run(tmp_path_factory) -> Path:
    """A finished 3-generation run (never written by the tests)."""
    return make_run(tmp_path_factory.mktemp("web") / "run")


@pytest.fixture(scope="session")
def web_study(tmp_path_factory, web_run) -> Path:
    """A study folder: design.toml and runs/c/seed_0 (a copy of the run)."""
    root = tmp_path_factory.mktemp("web") / "study"
    (root / "runs" / "c").mkdir(parents=True)
    (root / "design.toml").write_text('name = "t"\n')
    shutil.copytree(web_run, root / "runs" / "c" / "seed_0")
    return root


@pytest.fixture
def demos(tmp_path) -> Path:
    return tmp_path / "demos"


@pytest.fixture
def client(web_run, web_study, demos):
    from evbots.web import create_app

    return local_client(create_app([web_run, web_study], demos))


@pytest.fixture
def server(web_run, demos):
    """``evbots serve``'s app under uvicorn in a thread on a free loopback port: the URL
    it prints, with the per-launch token."""
    from evbots.web import create_app

    app = create_app([web_run], demos)
    with serving(app) as url:
        yield f"{url}/?token={app.state.token}"


@pytest.fixture(scope="module")
def browser():
    """One Chromium for the module (starting it is the slow part on a loaded machine)."""
    from playwright.sync_api import sync_playwright

    with sync_playwright() as p:
        b = p.chromium.launch(executable_path=str(CHROMIUM), args=["--no-sandbox"])
        yield b
        b.close()


@pytest.fixture
def page(browser, server):
    pg = browser.new_page(viewport={"width": 1400, "height": 900})
    errors: list[str] = []
    pg.on("pageerror", lambda e: errors.append(str(e)))
    pg.goto(server)
    yield pg
    pg.close()
    assert errors == []
