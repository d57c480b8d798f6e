"""Bounded work (issue 26, defect 2): replays and games run in small pools; beyond a
pool's queue a request gets 503 with a message at once, the listing answers meanwhile,
the same replay asked twice is played once, and the replay cache keeps bounded bytes."""

from __future__ import annotations

import asyncio
import threading
import time
from concurrent.futures import ThreadPoolExecutor

import httpx
import pytest
from web_helpers import serving

from evbots.web.pool import Busy, WorkPool


def test_a_pool_refuses_beyond_its_queue_and_recovers():
    gate = threading.Event()

    async def main():
        pool = WorkPool("t", workers=1, queue=2)
        jobs = [asyncio.ensure_future(pool.run(gate.wait)) for _ in range(3)]
        await asyncio.sleep(0.05)
        assert pool.pending == 3
        with pytest.raises(Busy, match=r"busy: 3 t jobs running or queued \(at most 3\)"):
            await pool.run(lambda: 1)
        gate.set()
        assert await asyncio.gather(*jobs) == [True, True, True]
        assert pool.pending == 0 and pool.refused == 1
        assert await pool.run(lambda: 7) == 7
        pool.shutdown()

    asyncio.run(main())


def test_the_same_key_is_computed_once_and_takes_no_place_in_the_queue():
    gate, calls = threading.Event(), []

    def job():
        calls.append(1)
        gate.wait()
        return len(calls)

    async def main():
        pool = WorkPool("t", workers=1, queue=0)
        first = asyncio.ensure_future(pool.run(job, key="k"))
        await asyncio.sleep(0.05)
        second = asyncio.ensure_future(pool.run(job, key="k"))  # joins, not refused
        await asyncio.sleep(0.05)
        with pytest.raises(Busy):
            await pool.run(job, key="other")
        gate.set()
        assert await asyncio.gather(first, second) == [1, 1]
        pool.shutdown()

    asyncio.run(main())


@pytest.fixture
def slow_replays(monkeypatch):
    """Replays that wait for ``gate`` (so the pool fills at will)."""
    import evbots.web.app as web_app

    gate, started = threading.Event(), []
    real = web_app.play_replay

    def slow(*args, **kw):
        started.append(args[3])
        gate.wait(30)
        return real(*args, **kw)

    monkeypatch.setattr(web_app, "play_replay", slow)
    yield gate, started
    gate.set()


def test_replays_beyond_the_queue_get_503_while_the_listing_answers(slow_replays, web_run, demos):
    from evbots.web import create_app

    gate, started = slow_replays
    app = create_app([web_run], demos, replay_pool=(1, 2))
    with serving(app) as url, ThreadPoolExecutor(8) as ex:

        def replay(seed):
            return httpx.get(
                f"{url}/api/replay", params={"red": "kb", "seed": seed, "max_steps": 5}, timeout=60
            )

        held = [ex.submit(replay, s) for s in range(3)]
        deadline = time.monotonic() + 20
        while app.state.pools["replay"].pending < 3 and time.monotonic() < deadline:
            time.sleep(0.02)
        over = [replay(s) for s in (10, 11)]
        for r in over:
            assert r.status_code == 503 and r.headers["retry-after"] == "2"
            assert r.json()["error"].startswith("busy: 3 replay jobs running or queued")
        t0 = time.monotonic()
        assert httpx.get(f"{url}/api/sources", timeout=10).status_code == 200
        assert time.monotonic() - t0 < 1.0
        gate.set()
        assert [f.result().status_code for f in held] == [200, 200, 200]
        assert sorted(started) == [0, 1, 2]  # the refused ones never started
        assert replay(10).status_code == 200  # room again


def test_the_replay_cache_keeps_at_most_its_bytes():
    from evbots.web.replay import ReplayCache

    cache = ReplayCache(size=10, max_bytes=1000)
    for k in range(5):
        cache.get((k,), lambda: {"x": "y" * 300})
    assert cache.bytes <= 1000 and len(cache._data) == 3
    assert cache.peek((4,)) is not None and cache.peek((0,)) is None


def test_a_replay_is_encoded_in_pieces_to_the_same_bytes_as_one_json_dumps():
    import json

    from evbots.controllers import CONTROLLERS
    from evbots.web.replay import encode_json, play_replay

    rec = play_replay("test3", CONTROLLERS["wanderer"], CONTROLLERS["idle"], 1, 120)
    assert len(rec["inputs"]) > 64  # the long lists are written row by row
    assert encode_json(rec) == json.dumps(rec, separators=(",", ":")).encode()
