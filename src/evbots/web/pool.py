"""Bounded work: games and replays run in small pools with queue limits (docs/web.md).

Playing a game is the server's one expensive job (a 2,000-step replay takes seconds and
tens of MB while its JSON is built). Each :class:`WorkPool` runs at most ``workers`` jobs
at once and lets at most ``queue`` more wait; a request beyond that is refused at once
with :class:`Busy` (HTTP 503, ``Retry-After``) instead of piling up threads and memory.

A pool runs its jobs on threads of its own, or, with ``processes=True``, in worker
processes of its own (started with ``spawn``, so nothing of the server's threads is
forked). Replays and study pages run in processes: building a replay's lists and JSON
holds the interpreter lock for most of its time, and in a thread of the server it made
every other request wait behind it (``/api/sources`` took up to 1.9 s under 50 concurrent
replays). In a process of its own it shares nothing with the server but the result's
bytes, so the listing and the curves, which never enter a pool, answer at their idle
speed while the pool is full. A process pool's jobs must be picklable (a module-level
function, or a :func:`functools.partial` of one, with picklable arguments), and the
program's main module must be importable without side effects (the usual ``if __name__
== "__main__":`` guard), as for any ``spawn`` pool. Human games keep their state in the
server and run on threads.

Jobs with the same key (the same replay asked for twice) share one computation: the
second request waits for the first one's result and takes no place in the queue.
"""

from __future__ import annotations

import asyncio
import multiprocessing
import signal
from collections.abc import Callable, Hashable
from concurrent.futures import Executor, Future, ProcessPoolExecutor, ThreadPoolExecutor
from concurrent.futures.process import BrokenProcessPool
from typing import Any

__all__ = ["Busy", "WorkPool"]


class Busy(Exception):
    """The pool's queue is full, or its worker process stopped (HTTP 503)."""

    retry_after = 2


def _worker_init() -> None:
    # Ctrl-C in the terminal reaches the whole process group: the server stops its pool
    # itself, and a worker printing its own KeyboardInterrupt would only add noise
    signal.signal(signal.SIGINT, signal.SIG_IGN)


class WorkPool:
    """At most ``workers`` jobs running and ``queue`` waiting (module docstring).

    The counters are touched only from the event loop's thread, so they need no lock.
    """

    def __init__(self, name: str, workers: int = 1, queue: int = 4,
                 processes: bool = False) -> None:
        self.name = name
        self.workers = workers
        self.limit = workers + queue
        self.processes = processes
        self.pending = 0
        self.refused = 0
        self._executor = self._new_executor()
        self._inflight: dict[Hashable, asyncio.Future[Any]] = {}

    def _new_executor(self) -> Executor:
        if self.processes:
            return ProcessPoolExecutor(self.workers, multiprocessing.get_context("spawn"),
                                       initializer=_worker_init)
        return ThreadPoolExecutor(self.workers, thread_name_prefix=f"evbots-{self.name}")

    async def run(self, fn: Callable[[], Any], key: Hashable | None = None) -> Any:
        """``fn()`` in the pool; :class:`Busy` if the queue is full."""
        if key is not None and key in self._inflight:
            return await asyncio.shield(self._inflight[key])
        if self.pending >= self.limit:
            self.refused += 1
            raise Busy(
                f"busy: {self.pending} {self.name} jobs running or queued (at most "
                f"{self.limit}); try again in a moment"
            )
        executor = self._executor
        try:
            submitted = executor.submit(fn)
        except BrokenProcessPool:
            executor = self._restart(executor)
            submitted = executor.submit(fn)
        self.pending += 1
        future = asyncio.wrap_future(submitted)
        # counted until the job is done, even if the client went away meanwhile
        future.add_done_callback(lambda _f: self._done(key))
        if key is not None:
            self._inflight[key] = future
        try:
            return await asyncio.shield(future)
        except BrokenProcessPool:
            self._restart(executor)
            raise Busy(f"busy: the {self.name} worker process stopped; a new one is started, "
                       "try again in a moment") from None

    def warm(self, fn: Callable[[], Any]) -> Future[Any]:
        """Start the pool's worker now with ``fn()`` (loading what its jobs need), outside
        the queue's count; the job's future."""
        return self._executor.submit(fn)

    def _restart(self, broken: Executor) -> Executor:
        """A fresh executor in place of ``broken``, whose worker process died (once, however
        many of its jobs report it)."""
        if self._executor is broken:
            self._executor = self._new_executor()
            broken.shutdown(wait=False, cancel_futures=True)
        return self._executor

    def _done(self, key: Hashable | None) -> None:
        self.pending -= 1
        if key is not None:
            self._inflight.pop(key, None)

    def shutdown(self) -> None:
        self._executor.shutdown(wait=False, cancel_futures=True)
