"""Only the user's own tab can act (evbots.web.guard): a foreign Host (DNS rebinding), a
foreign Origin or site, a write without the per-launch token, an oversized body or URL
each get a clear one-line 4xx, and nothing is played or written."""

from __future__ import annotations

import pytest
from web_helpers import local_client


@pytest.fixture
def app(web_run, demos):
    from evbots.web import create_app

    return create_app([web_run], demos, token="t0k3n-of-this-launch")


def _refused(r, status, words):
    assert r.status_code == status, r.text
    body = r.json()
    assert set(body) == {"error"} and "\n" not in body["error"]
    assert words in body["error"]
    return body["error"]


NEW = {"max_steps": 3, "opponent": "idle", "teammate": "idle"}


@pytest.mark.parametrize(
    "host",
    [
        "evil.example:8765",
        "evil.example",
        "127.0.0.1.evil.example",
        "localhost.evil.example:8765",
        "192.168.1.20:8765",
    ],
)
def test_a_foreign_host_is_refused_for_reads_and_writes(app, demos, host):
    c = local_client(app, Host=host)
    _refused(c.get("/api/sources"), 400, "is not served")
    _refused(c.get("/"), 400, "is not served")
    _refused(c.get("/api/replay", params={"red": "kb", "max_steps": 5}), 400, "is not served")
    _refused(c.post("/api/human/new", json=NEW), 400, "is not served")
    assert not demos.exists()  # nothing written
    assert app.state.cache.computed == 0  # nothing played


@pytest.mark.parametrize(
    "host", ["127.0.0.1:8765", "localhost:8765", "[::1]:8765", "LOCALHOST", "127.0.0.1"]
)
def test_loopback_hosts_are_served(app, host):
    assert local_client(app, Host=host).get("/api/sources").status_code == 200


def test_the_host_given_to_serve_and_allowed_hosts_are_served(web_run, demos):
    from evbots.web import create_app

    app = create_app([web_run], demos, hosts=("10.1.2.3", "mybox.lan"))
    for host in ("10.1.2.3:8765", "mybox.lan:8765"):
        assert local_client(app, Host=host).get("/api/sources").status_code == 200
    _refused(local_client(app, Host="evil.example").get("/api/sources"), 400, "not served")
    # binding every interface adds no name: only loopback and the names allowed
    app = create_app([web_run], demos, hosts=("0.0.0.0",))
    _refused(local_client(app, Host="0.0.0.0:8765").get("/api/sources"), 400, "not served")


@pytest.mark.parametrize(
    "origin",
    ["http://evil.example:8765", "http://127.0.0.1:9999", "https://127.0.0.1:8765", "null"],
)
def test_a_foreign_origin_is_refused(app, demos, origin):
    c = local_client(app, Origin=origin)
    _refused(c.post("/api/human/new", json=NEW), 403, "cross-origin")
    _refused(c.get("/api/replay", params={"red": "kb", "max_steps": 5}), 403, "cross-origin")
    assert not demos.exists() and app.state.cache.computed == 0


def test_the_own_origin_may_write(app):
    c = local_client(app, Origin="http://127.0.0.1:8765", **{"Sec-Fetch-Site": "same-origin"})
    assert c.post("/api/human/new", json=NEW).status_code == 200


@pytest.mark.parametrize("site", ["cross-site", "same-site"])
def test_requests_from_another_site_are_refused(app, site):
    c = local_client(app, **{"Sec-Fetch-Site": site})
    _refused(c.get("/api/replay", params={"red": "kb", "max_steps": 5}), 403, "another site")
    _refused(c.post("/api/human/new", json=NEW), 403, "another site")
    # the page itself may be opened from a link (a deep link), its API may not
    assert c.get("/").status_code == 200


def test_writes_need_the_per_launch_token(app, demos):
    bare = local_client(app, token=False)
    _refused(bare.post("/api/human/new", json=NEW), 403, "needs the token")
    wrong = local_client(app, token=False, **{"X-Evbots-Token": "t0k3n-of-this-launcH"})
    _refused(wrong.post("/api/human/new", json=NEW), 403, "needs the token")
    assert not demos.exists()
    # reads need no token (the page shows runs to whoever opens it on this machine)
    assert bare.get("/api/sources").status_code == 200
    ok = local_client(app)
    game = ok.post("/api/human/new", json=NEW).json()["game"]
    _refused(bare.post(f"/api/human/{game}/step", json={"left": 1, "right": 1}), 403, "token")
    assert ok.post(f"/api/human/{game}/step", json={"left": 1, "right": 1}).json()["steps"] == 1


def test_each_launch_has_a_different_unguessable_token(web_run, demos):
    from evbots.web import create_app

    a, b = (create_app([web_run], demos).state.token for _ in range(2))
    assert a != b and len(a) >= 40


def test_bodies_over_one_megabyte_are_refused(app, demos):
    c = local_client(app)
    big = b'{"world": "' + b"x" * (1 << 20) + b'"}'
    _refused(
        c.post("/api/human/new", content=big, headers={"content-type": "application/json"}),
        413,
        "over 1 MB",
    )

    def chunks():  # no Content-Length: counted as it arrives
        for _ in range(20):
            yield b"x" * 100_000

    _refused(
        c.post("/api/human/new", content=chunks(), headers={"content-type": "application/json"}),
        413,
        "over 1 MB",
    )
    assert not demos.exists()


def test_a_long_value_is_echoed_as_a_short_excerpt(app):
    c = local_client(app)
    r = c.post("/api/human/new", json={"world": "w" * 500_000})
    err = _refused(r, 400, "unknown world")
    assert len(r.content) < 400 and "w" * 50 not in err
    _refused(c.get("/api/replay?red=kb&world=" + "q" * 5000), 414, "URL over")
