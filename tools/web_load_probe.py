"""``evbots serve`` under load (docs/web.md#security, issue 26): N concurrent 2,000-step
replays (50 by default), as a hostile or merely eager page could send them, against a
server in a process of its own. Prints how many were played (200) and refused (503),
how fast ``/api/sources`` answered meanwhile and idle (timed by ``curl``), and the
server's resident memory before, at its peak and after.

``PYTHONPATH=src python tools/web_load_probe.py RUN_FOLDER [N] [ROUNDS]``

ROUNDS (1 by default) fires the N replays that many times, one round after the other,
each with new seeds (so none is served from the cache), for more ``/api/sources`` samples.
Memory counts the server and its replay worker process.
"""

import os
import shutil
import socket
import subprocess
import sys
import tempfile
import threading
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import httpx


def rss_mb(pid: int) -> float:
    """Resident memory of ``pid`` and its child processes (the replay worker), in MB."""
    total = 0.0
    try:
        for line in Path(f"/proc/{pid}/status").read_text().splitlines():
            if line.startswith("VmRSS:"):
                total += int(line.split()[1]) / 1024
        for task in Path(f"/proc/{pid}/task").iterdir():
            for child in (task / "children").read_text().split():
                total += rss_mb(int(child))
    except OSError:  # a process that ended meanwhile
        pass
    return total


def cpu_s(pid: int) -> float:
    """CPU seconds (user and system) ``pid`` has used, its own threads only."""
    fields = Path(f"/proc/{pid}/stat").read_text().rpartition(")")[2].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def sources_times(url: str, n: int) -> list[float]:
    """``n`` answers of ``/api/sources``, each timed by curl in a process of its own (so
    the probe's own threads, busy with the replays' answers, do not add to the times)."""
    out = []
    for _ in range(n):
        r = subprocess.run(
            ["curl", "-sf", "-o", "/dev/null", "-w", "%{time_total}", f"{url}/api/sources"],
            capture_output=True,
            text=True,
            check=True,
        )
        out.append(float(r.stdout))
    return out


def summary(times: list[float]) -> str:
    s = sorted(times)
    return f"{len(s)} answers, median {s[len(s) // 2]:.3f} s, slowest {s[-1]:.3f} s"


def main(run: Path, n: int = 50, rounds: int = 1, steps: int = 2000) -> None:
    port = free_port()
    url = f"http://127.0.0.1:{port}"
    demos = Path(tempfile.mkdtemp()) / "demos"
    cmd = [
        sys.executable,
        "-c",
        "from evbots.cli.main import app; app()",
        "serve",
        str(run),
        "--port",
        str(port),
        "--demos",
        str(demos),
    ]
    srv = subprocess.Popen(cmd, env=os.environ.copy(), stderr=subprocess.DEVNULL)
    try:
        for _ in range(600):
            try:
                httpx.get(f"{url}/api/sources", timeout=5)
                break
            except httpx.HTTPError:
                if srv.poll() is not None:
                    raise SystemExit("evbots serve stopped") from None
                time.sleep(0.1)
        httpx.get(
            f"{url}/api/replay",
            params={"red": "wanderer", "green": "idle", "max_steps": 20},
            timeout=120,
        )  # compiled
        idle = sources_times(url, 10)
        before, peak, done = rss_mb(srv.pid), [], threading.Event()
        busy: list[float] = []

        def watch() -> None:
            while not done.is_set():
                busy.extend(sources_times(url, 1))
                peak.append(rss_mb(srv.pid))
                time.sleep(0.05)

        # one client for all the probe's threads: a client per request would spend the
        # shared cores on its own set-up (an SSL context each) rather than on the server
        client = httpx.Client(limits=httpx.Limits(max_connections=n))

        def replay(seed: int) -> int:
            return client.get(
                f"{url}/api/replay",
                params={"red": "wanderer", "green": "idle", "seed": seed, "max_steps": steps},
                timeout=600,
            ).status_code

        watcher = threading.Thread(target=watch)
        cpu0 = cpu_s(srv.pid)
        watcher.start()
        t0 = time.monotonic()
        codes: list[int] = []
        with ThreadPoolExecutor(n) as ex:
            for r in range(rounds):
                codes += ex.map(replay, range(1 + r * n, 1 + (r + 1) * n))
        wall = time.monotonic() - t0
        cpu = cpu_s(srv.pid) - cpu0
        done.set()
        watcher.join()
        time.sleep(1)
        after = rss_mb(srv.pid)
    finally:
        srv.terminate()
        try:
            srv.wait(30)
        except subprocess.TimeoutExpired:  # a server that does not stop is killed
            srv.kill()
            srv.wait()
        shutil.rmtree(demos.parent, ignore_errors=True)  # the probe's own scratch folder
    played, refused = codes.count(200), codes.count(503)
    print(
        f"{rounds} x {n} concurrent {steps}-step replays: {played} played, {refused} refused "
        f"(503), {len(codes) - played - refused} other; all answered in {wall:.1f} s"
    )
    print(f"/api/sources meanwhile: {summary(busy)}; idle: {summary(idle)}")
    print(f"the server's own process used {cpu:.1f} CPU s meanwhile (its worker not counted)")
    if os.environ.get("PROBE_VERBOSE"):
        print("each:", " ".join(f"{t:.2f}" for t in busy))
    print(
        f"server's resident memory: {before:.0f} MB before, {max(peak):.0f} MB at peak, "
        f"{after:.0f} MB after"
    )


if __name__ == "__main__":
    main(Path(sys.argv[1]), *(int(a) for a in sys.argv[2:4]))
