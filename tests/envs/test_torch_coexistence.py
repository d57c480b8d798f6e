"""The engine shares the machine with torch: its parallel kernels run on Numba's TBB layer
(not GNU OpenMP, whose pool fought torch's), and the layer changes no result
(docs/rl.md, "Sharing the machine"). Each case is a fresh process, as a script is: a host
process that started Numba's thread pool before importing evbots keeps the layer it
chose. Speeds are `evbots bench --only envs`'s, not a test's."""

from __future__ import annotations

import os
import subprocess
import sys
import textwrap

import pytest

LINUX_X86 = sys.platform.startswith("linux") and os.uname().machine == "x86_64"

GAMES = textwrap.dedent("""
    import sys
    if sys.argv[1] == "torch":
        import torch
        torch.set_num_threads(2)
        x = torch.randn(128, 128); (x @ x).sum()
    import hashlib, numba, numpy as np
    from evbots.envs import CaptureTheFlagVectorEnv
    env = CaptureTheFlagVectorEnv(num_envs=16, world="test3", opponent="kb", max_steps=80)
    obs, _ = env.reset(seed=4)
    h = hashlib.sha256(obs.tobytes())
    rng = np.random.default_rng(1)
    for _ in range(100):
        obs, rew, term, trunc, _ = env.step(rng.uniform(-1, 1, (16, 2, 2)))
        h.update(obs.tobytes()); h.update(rew.tobytes())
    print(numba.threading_layer(), h.hexdigest())
""")


def _games(mode: str, **env: str) -> tuple[str, str]:
    out = subprocess.run([sys.executable, "-c", GAMES, mode], capture_output=True, text=True,
                         env={**os.environ, "NUMBA_NUM_THREADS": "2", **env}, timeout=600,
                         check=True)
    layer, digest = out.stdout.split()
    return layer, digest


@pytest.mark.skipif(not LINUX_X86, reason="the tbb wheel exists for Linux x86_64")
def test_a_fresh_process_runs_on_tbb_and_torch_first_tbb_and_omp_give_the_same_games():
    pytest.importorskip("torch")
    plain = _games("plain")
    after_torch = _games("torch")
    omp = _games("plain", NUMBA_THREADING_LAYER="omp")
    assert plain[0] == after_torch[0] == "tbb" and omp[0] == "omp"
    assert plain[1] == after_torch[1] == omp[1]
