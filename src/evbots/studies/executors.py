"""Executors: where a study's units of work run (one interface, two back ends).

A unit is a pure function call (:mod:`evbots.studies.units`): its arguments and its
result are plain data (bytes, numbers, strings), so the same unit gives the same result in
the driver's process, in a local worker or on a Ray node, and only the driver writes the
study directory.

* :class:`SerialExecutor`: one unit at a time in the calling process (scripts, tests).
* :class:`LocalExecutor` (the default): a ``spawn`` process pool, one Numba thread per
  worker, as many workers as cores. (``spawn``: forking a process that already ran
  OpenMP - Numba's parallel kernels - aborts.) A worker dies with the driver, however the
  driver ends (``kill -9`` included): on Linux the kernel sends it ``SIGKILL`` when the
  driver dies (``prctl(PR_SET_PDEATHSIG)``), elsewhere a watchdog thread sees its parent
  change; with the workers gone, multiprocessing's resource tracker reads the end of its
  pipe and exits too. Workers ignore Ctrl-C (the driver handles it and stops them).
* :class:`RayExecutor`: Ray tasks, one CPU each; joins the cluster at ``address`` or starts
  a local Ray.

Both run at most ``workers`` units at once (:meth:`Executor.capacity`).
"""

from __future__ import annotations

import ctypes
import multiprocessing
import os
import signal
import socket
import sys
import threading
import time
from collections.abc import Callable
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from typing import Any

__all__ = ["Executor", "SerialExecutor", "LocalExecutor", "RayExecutor", "ExecutorError",
           "make_executor", "default_workers"]


class ExecutorError(RuntimeError):
    """An executor cannot start (e.g. an unreachable Ray address); one-line message."""


def default_workers() -> int:
    """As many workers as cores this process may use."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # pragma: no cover - not Linux
        return max(1, os.cpu_count() or 1)


def _one_thread() -> None:
    """One Numba thread per worker (results do not depend on it).

    ``NUMBA_NUM_THREADS`` is set only while Numba is not yet imported: Numba reads it at
    import and again before every compile, and refuses to compile once its threads run
    with a value other than the one it read. A ``spawn`` worker has often imported Numba
    already (with the driver's ``__main__``, the ``evbots`` script), so there the pool
    keeps its size and :func:`numba.set_num_threads` masks it to one thread.
    """
    if "numba" not in sys.modules:
        os.environ["NUMBA_NUM_THREADS"] = "1"
    # local: after NUMBA_NUM_THREADS is set (Numba reads it when first imported)
    import numba

    numba.set_num_threads(1)


#: ``PR_SET_PDEATHSIG`` of ``<linux/prctl.h>``.
_PR_SET_PDEATHSIG = 1


def _die_with_parent(parent: int) -> None:
    """End this process when ``parent`` (the driver) dies, however it dies.

    Linux: the kernel sends ``SIGKILL`` at the parent's death (``PR_SET_PDEATHSIG``); a
    parent that died before the call is seen by :func:`os.getppid`. Elsewhere a daemon
    thread polls :func:`os.getppid` twice a second.

    ``PR_SET_PDEATHSIG`` fires when the *thread* that started the worker ends: the pool
    starts its workers from the thread that submits (the driver's loop, one thread for
    the pool's whole life), so a pool must not be fed from a short-lived thread.
    """
    armed = False
    if sys.platform.startswith("linux"):
        try:
            libc = ctypes.CDLL(None, use_errno=True)
            armed = libc.prctl(_PR_SET_PDEATHSIG, int(signal.SIGKILL), 0, 0, 0) == 0
        except (OSError, AttributeError):  # pragma: no cover - no prctl
            armed = False
    if os.getppid() != parent:  # the driver died before the signal was armed
        os._exit(1)
    if armed:
        return

    def watch() -> None:  # pragma: no cover
        while os.getppid() == parent:
            time.sleep(0.5)
        os._exit(1)

    threading.Thread(target=watch, name="evbots-parent-watchdog", daemon=True).start()


def _worker_init(parent: int) -> None:
    """Pool worker initialiser: die with the driver, leave Ctrl-C to the driver (which
    stops the pool), one Numba thread."""
    _die_with_parent(parent)
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    _one_thread()


class Executor:
    """Submit pure calls, wait for some to finish, collect results."""

    workers: int = 1

    def capacity(self) -> int:
        return self.workers

    def submit(self, fn: Callable[..., Any], *args: Any) -> Any:
        raise NotImplementedError

    def wait(self, handles: list[Any]) -> list[Any]:
        """Block until at least one of ``handles`` is done; return the done ones."""
        raise NotImplementedError

    def result(self, handle: Any) -> Any:
        raise NotImplementedError

    def close(self) -> None:
        pass

    def abort(self) -> None:
        """Stop at once, dropping the units in flight (an interrupted driver)."""
        self.close()

    def __enter__(self) -> Executor:
        return self

    def __exit__(self, exc_type: object, *exc: object) -> None:
        if exc_type is None:
            self.close()
        else:
            self.abort()


class SerialExecutor(Executor):
    """Runs each unit when it is submitted, in this process (one at a time)."""

    workers = 1

    def submit(self, fn: Callable[..., Any], *args: Any) -> Future:
        fut: Future = Future()
        try:
            fut.set_result(fn(*args))
        except Exception as exc:
            fut.set_exception(exc)
        return fut

    def wait(self, handles: list[Future]) -> list[Future]:
        return list(handles)

    def result(self, handle: Future) -> Any:
        return handle.result()


class LocalExecutor(Executor):
    """A local process pool (``spawn``), one Numba thread per worker."""

    def __init__(self, workers: int | None = None) -> None:
        self.workers = workers or default_workers()
        self.pool = ProcessPoolExecutor(max_workers=self.workers,
                                        mp_context=multiprocessing.get_context("spawn"),
                                        initializer=_worker_init,
                                        initargs=(os.getpid(),))

    def submit(self, fn: Callable[..., Any], *args: Any) -> Future:
        return self.pool.submit(fn, *args)

    def wait(self, handles: list[Future]) -> list[Future]:
        done, _ = wait(handles, return_when=FIRST_COMPLETED)
        return [h for h in handles if h in done]

    def result(self, handle: Future) -> Any:
        return handle.result()

    def close(self) -> None:
        self.pool.shutdown(wait=True, cancel_futures=True)

    def abort(self) -> None:
        """Kill the workers (their units are dropped; the driver writes no half unit)."""
        processes = dict(getattr(self.pool, "_processes", None) or {})
        for proc in processes.values():
            if proc.is_alive():
                proc.kill()
        self.pool.shutdown(wait=True, cancel_futures=True)


def _ray_call(fn: Callable[..., Any], *args: Any) -> Any:
    _one_thread()
    return fn(*args)


def _check_reachable(address: str, timeout: float = 5.0) -> None:
    """A TCP connection to ``host:port`` (``ray://host:port``) opens within ``timeout``;
    Ray itself retries an unreachable address for minutes."""
    hostport = address.split("://", 1)[-1]
    host, _, port = hostport.rpartition(":")
    if not host or not port.isdigit():
        raise ExecutorError(f"--address {address}: expected HOST:PORT (or ray://HOST:PORT)")
    try:
        with socket.create_connection((host, int(port)), timeout=timeout):
            pass
    except OSError as exc:
        raise ExecutorError(f"--address {address}: Ray cluster unreachable "
                            f"({exc.strerror or exc})") from None


class RayExecutor(Executor):
    """Ray tasks (one CPU each). ``address``: join that cluster; None: start a local Ray
    of ``workers`` CPUs (default: all), or use the one already initialised in this
    process. A local Ray started by a process that has not imported Ray yet runs with
    token authentication (``RAY_AUTH_MODE=token`` unless the environment says otherwise),
    so without Ray's notice about it."""

    def __init__(self, workers: int | None = None, address: str | None = None) -> None:
        if not address and "ray" not in sys.modules:
            # a local Ray: token authentication chosen, so without Ray's notice about it.
            # Ray reads the mode when it is imported: set later, the cluster it starts
            # (a child process, which reads it then) asks this driver for a token that
            # the driver does not send, and the start fails after 20 s
            os.environ.setdefault("RAY_AUTH_MODE", "token")
        # local: Ray takes 2.5 s to import, needed only here
        import ray

        self.ray = ray
        self._started = False
        if address and address != "auto":
            _check_reachable(address)
        if not ray.is_initialized():
            local: dict[str, Any] = {} if address or workers is None else {"num_cpus": workers}
            try:
                ray.init(address=address, include_dashboard=False, log_to_driver=False,
                         configure_logging=False,
                         runtime_env={"env_vars": {"NUMBA_NUM_THREADS": "1"}}, **local)
            except Exception as exc:  # ray raises ConnectionError and others
                where = address or "a local Ray"
                first = str(exc).strip().splitlines()[0] if str(exc).strip() else ""
                raise ExecutorError(f"--address {where}: cannot connect to Ray"
                                    + (f" ({first})" if first else "")) from None
            self._started = True
        cpus = int(ray.cluster_resources().get("CPU", 1))
        self.workers = workers or max(1, cpus)
        self._remote = ray.remote(num_cpus=1, max_retries=2)(_ray_call)

    def submit(self, fn: Callable[..., Any], *args: Any) -> Any:
        return self._remote.remote(fn, *args)

    def wait(self, handles: list[Any]) -> list[Any]:
        done, rest = self.ray.wait(handles, num_returns=1)
        if rest:
            more, _ = self.ray.wait(rest, num_returns=len(rest), timeout=0)
            done = list(done) + list(more)
        ready = set(done)
        return [h for h in handles if h in ready]

    def result(self, handle: Any) -> Any:
        return self.ray.get(handle)

    def close(self) -> None:
        if self._started:
            self.ray.shutdown()


def make_executor(kind: str, workers: int | None = None, address: str | None = None
                  ) -> Executor:
    """``local``, ``ray`` or ``serial``; :class:`ExecutorError` for anything else."""
    if kind == "serial":
        return SerialExecutor()
    if kind == "local":
        if address:
            raise ExecutorError("--address is for --executor ray")
        return LocalExecutor(workers)
    if kind == "ray":
        return RayExecutor(workers, address)
    raise ExecutorError(f"--executor: unknown executor {kind!r} (local, ray or serial)")
