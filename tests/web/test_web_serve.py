"""``evbots serve`` on the command line (issue 26): it prints the URL with its per-launch
token, warns when ``--host`` is not loopback, hands the bound name to the Host allow-list
and refuses a malformed ``--demos-quota`` in one line."""

from __future__ import annotations

import pytest
from typer.testing import CliRunner

from evbots.cli.main import app

runner = CliRunner()


@pytest.fixture
def launched(monkeypatch):
    """``serve`` up to the point where uvicorn would start: the app it would run."""
    import uvicorn

    seen = {}

    def fake_run(asgi, host, port, **_kw):
        seen.update(app=asgi, host=host, port=port)

    monkeypatch.setattr(uvicorn, "run", fake_run)
    return seen


def test_serve_prints_the_url_with_the_launch_token(launched, web_run, tmp_path):
    r = runner.invoke(app, ["serve", str(web_run), "--demos", str(tmp_path / "d")])
    assert r.exit_code == 0, r.output
    token = launched["app"].state.token
    assert f"http://127.0.0.1:8765/?token={token}" in r.stderr
    assert "warning" not in r.stderr
    assert launched["app"].state.warm is True  # the replay worker starts with the server


@pytest.mark.parametrize("host", ["127.0.0.1", "localhost", "::1", "127.0.0.2"])
def test_a_loopback_host_gives_no_warning(launched, web_run, tmp_path, host):
    r = runner.invoke(app, ["serve", str(web_run), "--host", host, "--demos", str(tmp_path / "d")])
    assert r.exit_code == 0, r.output
    assert "warning" not in r.stderr and launched["host"] == host


@pytest.mark.parametrize("host", ["0.0.0.0", "192.168.1.20", "::"])
def test_a_host_that_is_not_loopback_is_warned_about(launched, web_run, tmp_path, host):
    r = runner.invoke(app, ["serve", str(web_run), "--host", host, "--demos", str(tmp_path / "d")])
    assert r.exit_code == 0, r.output
    warning = [line for line in r.stderr.splitlines() if line.startswith("warning:")]
    assert len(warning) == 1 and f"--host {host} is not a loopback address" in warning[0]


def test_the_bound_host_and_allowed_hosts_pass_the_host_check(launched, web_run, tmp_path):
    from web_helpers import local_client

    r = runner.invoke(
        app,
        [
            "serve",
            str(web_run),
            "--host",
            "192.168.1.20",
            "--allow-host",
            "mybox.lan",
            "--demos",
            str(tmp_path / "d"),
        ],
    )
    assert r.exit_code == 0, r.output
    for host in ("192.168.1.20:8765", "mybox.lan:8765", "127.0.0.1:8765"):
        c = local_client(launched["app"], Host=host)
        assert c.get("/api/sources").status_code == 200, host
    assert local_client(launched["app"], Host="evil.example").get("/").status_code == 400


@pytest.mark.parametrize("quota", ["12", "a,b", "0,5", "3,-1"])
def test_a_malformed_demos_quota_is_one_line_and_exit_2(launched, web_run, quota):
    r = runner.invoke(app, ["serve", str(web_run), "--demos-quota", quota])
    assert r.exit_code == 2 and "--demos-quota" in r.stderr
    assert "Traceback" not in r.output and "app" not in launched


@pytest.mark.parametrize("kind", ["ppo", "cma"])
def test_serve_offers_an_exported_policy_and_replays_it_to_the_end_over_http(
        launched, web_run, tmp_path, kind):
    import httpx
    from web_helpers import export_policy, serving

    from evbots.controllers import CONTROLLERS
    from evbots.evaluation.controller_spec import load_controller
    from evbots.game.single import play_one
    from evbots.worlds import load_world

    spec = export_policy(tmp_path / kind, kind)
    r = runner.invoke(app, ["serve", str(web_run), "--demos", str(tmp_path / "d"),
                            "--controller", spec])
    assert r.exit_code == 0, r.output
    served = launched["app"]
    with serving(served) as url:
        headers = {"X-Evbots-Token": served.state.token}
        sources = httpx.get(f"{url}/api/sources", headers=headers, timeout=30)
        assert sources.status_code == 200
        assert {"name": "spec:0", "label": spec} in sources.json()["controllers"]
        params = {"red": "kb", "green": "spec:0", "world": "test3", "seed": 3,
                  "max_steps": 80}
        replay = httpx.get(f"{url}/api/replay", params=params, headers=headers, timeout=120)
    assert replay.status_code == 200, replay.text
    game = replay.json()
    ref = play_one(load_world("test3"), CONTROLLERS["kb"], load_controller(spec), seed=3,
                   max_steps=80)
    assert game["green"] == "spec:0" and 0 < game["steps"] == ref.steps
    assert game["winner"] == ref.summary()["winner"]
    assert len(game["poses"]) == ref.steps + 1
