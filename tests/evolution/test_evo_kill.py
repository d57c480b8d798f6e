"""A run SIGKILLed at random moments resumes to exactly the uninterrupted run (docs/limits.md)."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from evo_fakes import SLEEP_ENV, FakeOps, fake_play, small_config

from evbots.evolution import evolve
from evbots.evolution.rundb import RunDB
from evbots.fileio import PAUSE_ENV

SCRIPT = Path(__file__).with_name("evo_killable.py")
GENERATIONS = 20


def db_rows(run_dir: Path):
    with RunDB(run_dir / "run.sqlite") as db:
        return db.generations(include_timing=False), db.individuals()


@pytest.mark.slow
def test_sigkill_at_random_moments_then_resume_equals_an_uninterrupted_run(tmp_path):
    evolve(small_config(), tmp_path / "ref", fake_play, GENERATIONS, quiet=True,
           genome_ops=FakeOps())
    out = tmp_path / "killed"
    rng = np.random.default_rng(12345)
    # slow writes (a pause between the temp file and os.replace) and a slow engine, so
    # the kills land both inside checkpoint/snapshot writes and in the middle of games
    env = {**os.environ, PAUSE_ENV: "0.05", SLEEP_ENV: "0.03"}
    kills = 0
    for _attempt in range(60):
        mode = "resume" if (out / "config.json").exists() else "evolve"
        ckpt = out / "checkpoint.bin"
        before = ckpt.read_bytes() if ckpt.exists() else b""
        proc = subprocess.Popen([sys.executable, str(SCRIPT), mode, str(out),
                                 str(GENERATIONS)], env=env, stderr=subprocess.PIPE)
        if kills < 6:
            # wait for progress (a new checkpoint), then kill at a random moment after it:
            # inside the next generation's games or inside one of its writes
            deadline = time.monotonic() + 60
            while proc.poll() is None and time.monotonic() < deadline:
                if ckpt.exists() and ckpt.read_bytes() != before:
                    break
                time.sleep(0.005)
            time.sleep(float(rng.uniform(0.0, 0.3)))
            if proc.poll() is None:
                proc.send_signal(signal.SIGKILL)
                proc.wait()
                kills += 1
                continue
        _, err = proc.communicate(timeout=120)
        assert proc.returncode == 0, err.decode()
        break
    else:
        pytest.fail("the killed run never finished")
    assert kills >= 3
    assert db_rows(out) == db_rows(tmp_path / "ref")
    assert (out / "checkpoint.bin").read_bytes() == \
        (tmp_path / "ref" / "checkpoint.bin").read_bytes()
    for snap in (tmp_path / "ref" / "populations").iterdir():
        assert (out / "populations" / snap.name).read_bytes() == snap.read_bytes()
    assert not list(out.glob(".*.tmp-*"))


@pytest.mark.slow
def test_kill_inside_a_checkpoint_write_leaves_the_previous_checkpoint_intact(tmp_path):
    out = tmp_path / "r"
    env = {**os.environ, PAUSE_ENV: "0.5"}
    proc = subprocess.Popen([sys.executable, str(SCRIPT), "evolve", str(out), "50"], env=env)
    deadline = time.monotonic() + 30
    while time.monotonic() < deadline and not list(out.glob(".checkpoint.bin.tmp-*")):
        time.sleep(0.01)
    while time.monotonic() < deadline and not (
            (out / "checkpoint.bin").exists() and list(out.glob(".checkpoint.bin.tmp-*"))):
        time.sleep(0.01)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    assert list(out.glob(".checkpoint.bin.tmp-*")), "the kill did not land inside a write"
    before = (out / "checkpoint.bin").read_bytes()
    from evbots.evolution.checkpoint import decode_checkpoint

    state = decode_checkpoint(before, FakeOps())
    assert state.generation >= 1
    ref = tmp_path / "ref"
    evolve(small_config(), ref, fake_play, state.generation + 2, quiet=True,
           genome_ops=FakeOps())
    from evbots.evolution import resume

    resume(out, fake_play, state.generation + 2, quiet=True, genome_ops=FakeOps())
    assert db_rows(out) == db_rows(ref)


@pytest.mark.slow
@pytest.mark.parametrize("kill_after, checkpoint_at, rows_to", [
    ("rows:3", 3, 3),         # g's rows committed, the checkpoint past g not yet written
    ("checkpoint:4", 4, 3),   # the checkpoint past g written, g + 1 not yet
])
def test_sigkill_at_each_moment_of_the_writer_resumes_to_the_uninterrupted_run(
        tmp_path, kill_after, checkpoint_at, rows_to):
    from evbots.evolution import resume
    from evbots.evolution.checkpoint import read_checkpoint

    evolve(small_config(), tmp_path / "ref", fake_play, 7, quiet=True, genome_ops=FakeOps())
    out = tmp_path / "killed"
    env = {**os.environ, "EVBOTS_TEST_KILL_AFTER": kill_after}
    proc = subprocess.run([sys.executable, str(SCRIPT), "evolve", str(out), "7"], env=env,
                          capture_output=True, timeout=120)
    assert proc.returncode == -signal.SIGKILL, proc.stderr.decode()
    state = read_checkpoint(out, FakeOps())
    assert state is not None and state.generation == checkpoint_at
    with RunDB(out / "run.sqlite") as db:
        assert db.last_generation() == rows_to
    resume(out, fake_play, 7, quiet=True, genome_ops=FakeOps())
    assert db_rows(out) == db_rows(tmp_path / "ref")
    for name in ("checkpoint.bin", "populations/gen_0000.bin", "populations/gen_0005.bin"):
        assert (out / name).read_bytes() == (tmp_path / "ref" / name).read_bytes()
