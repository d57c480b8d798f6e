"""Bounded work: games and replays run in small pools with queue limits (docs/web.md).

Playing a game is the server's one expensive job (a 2,000-step replay takes seconds and
tens of MB while its JSON is built). Each :class:`WorkPool` runs at most ``workers`` jobs
at once on threads of its own and lets at most ``queue`` more wait; a request beyond
that is refused at once with :class:`Busy` (HTTP 503, ``Retry-After``) instead of piling
up threads and memory. The listing and the curves never enter a pool, so they answer
while the pools are busy.

Jobs with the same key (the same replay asked for twice) share one computation: the
second request waits for the first one's result and takes no place in the queue.
"""

from __future__ import annotations

import asyncio
from collections.abc import Callable, Hashable
from concurrent.futures import ThreadPoolExecutor
from typing import Any

__all__ = ["Busy", "WorkPool"]


class Busy(Exception):
    """The pool's queue is full (HTTP 503)."""

    retry_after = 2


class WorkPool:
    """At most ``workers`` jobs running and ``queue`` waiting (module docstring).

    The counters are touched only from the event loop's thread, so they need no lock.
    """

    def __init__(self, name: str, workers: int = 1, queue: int = 4) -> None:
        self.name = name
        self.workers = workers
        self.limit = workers + queue
        self.pending = 0
        self.refused = 0
        self._executor = ThreadPoolExecutor(workers, thread_name_prefix=f"evbots-{name}")
        self._inflight: dict[Hashable, asyncio.Future[Any]] = {}

    async def run(self, fn: Callable[[], Any], key: Hashable | None = None) -> Any:
        """``fn()`` on one of the pool's threads; :class:`Busy` if the queue is full."""
        if key is not None and key in self._inflight:
            return await asyncio.shield(self._inflight[key])
        if self.pending >= self.limit:
            self.refused += 1
            raise Busy(
                f"busy: {self.pending} {self.name} jobs running or queued (at most "
                f"{self.limit}); try again in a moment"
            )
        self.pending += 1
        future = asyncio.wrap_future(self._executor.submit(fn))
        # counted until the thread is done, even if the client went away meanwhile
        future.add_done_callback(lambda _f: self._done(key))
        if key is not None:
            self._inflight[key] = future
        return await asyncio.shield(future)

    def _done(self, key: Hashable | None) -> None:
        self.pending -= 1
        if key is not None:
            self._inflight.pop(key, None)

    def shutdown(self) -> None:
        self._executor.shutdown(wait=False, cancel_futures=True)
