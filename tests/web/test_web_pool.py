"""Bounded work (issue 26, defect 2): replays and games run in small pools; beyond a
pool's queue a request gets 503 with a message at once, the listing answers meanwhile
(replays are played in a worker process, not in the server's), a dead worker process is
replaced, the same replay asked twice is played once, and the replay cache keeps bounded
bytes."""

from __future__ import annotations

import asyncio
import os
import threading
import time
from concurrent.futures import ThreadPoolExecutor
from functools import partial

import httpx
import pytest
from web_helpers import gated_replay_json, serving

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
def gated_replays(monkeypatch, tmp_path):
    """Replays that wait, in the replay worker process, until ``gate/open`` exists (so the
    pool fills at will); each notes its seed and process id in ``gate/started-SEED``."""
    import evbots.web.app as web_app

    gate = tmp_path / "gate"
    gate.mkdir()
    monkeypatch.setattr(web_app, "replay_json", partial(gated_replay_json, gate))
    yield gate
    (gate / "open").touch()


def test_replays_beyond_the_queue_get_503_while_the_listing_answers(gated_replays, web_run,
                                                                    demos):
    from evbots.web import create_app

    gate = gated_replays
    app = create_app([web_run], demos, replay_pool=(1, 2))
    pool = app.state.pools["replay"]
    with serving(app) as url, ThreadPoolExecutor(8) as ex:

        def replay(seed):
            return httpx.get(
                f"{url}/api/replay", params={"red": "kb", "seed": seed, "max_steps": 5}, timeout=60
            )

        held = [ex.submit(replay, s) for s in range(3)]
        deadline = time.monotonic() + 30
        while time.monotonic() < deadline and not (
            pool.pending == 3 and list(gate.glob("started-*"))
        ):
            time.sleep(0.02)
        assert pool.pending == 3 and len(list(gate.glob("started-*"))) == 1  # 1 runs, 2 wait
        over = [replay(s) for s in (10, 11)]
        for r in over:
            assert r.status_code == 503 and r.headers["retry-after"] == "2"
            assert r.json()["error"].startswith("busy: 3 replay jobs running or queued")
        for _ in range(5):  # the pool is full and its job blocked: the listing still answers
            r = httpx.get(f"{url}/api/sources", timeout=10)
            assert r.status_code == 200 and r.json()["runs"][0]["id"] == "0"
        (gate / "open").touch()
        assert [f.result().status_code for f in held] == [200, 200, 200]
        started = sorted(p.name for p in gate.glob("started-*"))
        assert started == ["started-0", "started-1", "started-2"]  # the refused never started
        assert replay(10).status_code == 200  # room again
        # played in one worker process, not in the server's: it never holds the server's
        # interpreter lock, so the listing does not wait behind it
        pids = {p.read_text() for p in gate.glob("started-*")}
        assert len(pids) == 1 and pids != {str(os.getpid())}  # 4 games, 1 worker process


def test_a_warm_server_starts_its_replay_worker_before_the_first_replay(gated_replays,
                                                                      web_run, demos):
    from evbots.web import create_app

    gate = gated_replays
    app = create_app([web_run], demos, warm=True)
    assert app.state.warmed is None  # not before the server starts
    with serving(app) as url:
        worker = app.state.warmed.result(timeout=60)
        assert worker != os.getpid() and not list(gate.glob("started-*"))
        (gate / "open").touch()
        r = httpx.get(f"{url}/api/replay", params={"red": "kb", "max_steps": 5}, timeout=60)
        assert r.status_code == 200
        assert (gate / "started-0").read_text() == str(worker)  # the same process plays it


def test_a_worker_process_that_dies_gives_503_and_the_pool_recovers():
    async def main():
        pool = WorkPool("t", workers=1, queue=1, processes=True)
        assert await pool.run(partial(abs, -3)) == 3
        with pytest.raises(Busy, match="the t worker process stopped"):
            await pool.run(partial(os._exit, 1))
        assert await pool.run(partial(abs, -4)) == 4
        assert pool.pending == 0
        pool.shutdown()

    asyncio.run(main())


def test_the_replay_cache_keeps_at_most_its_bytes():
    from evbots.web.replay import ReplayCache

    cache = ReplayCache(size=10, max_bytes=1000)
    for k in range(5):
        cache.put((k,), b"y" * 300)
    assert cache.bytes <= 1000 and len(cache._data) == 3
    assert cache.peek((4,)) is not None and cache.peek((0,)) is None


def test_a_replay_is_encoded_in_pieces_to_the_same_bytes_as_one_json_dumps():
    import json

    from evbots.controllers import CONTROLLERS
    from evbots.web.replay import encode_json, play_replay

    rec = play_replay("test3", CONTROLLERS["wanderer"], CONTROLLERS["idle"], 1, 120)
    assert len(rec["inputs"]) > 64  # the long lists are written row by row
    assert encode_json(rec) == json.dumps(rec, separators=(",", ":")).encode()
