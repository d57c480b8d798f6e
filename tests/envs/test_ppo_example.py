"""examples/ppo_selfplay.py trains PPO self-play on a tiny budget and saves a controller
that evbots plays: its actions are SB3's deterministic actions, and `evbots evaluate` runs
it against kb."""

from __future__ import annotations

import importlib.util
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("stable_baselines3")

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "ppo_selfplay.py"


def _load(path: Path, name: str):
    spec = importlib.util.spec_from_file_location(name, path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_ppo_selfplay_trains_exports_a_controller_that_acts_as_the_policy(tmp_path, capsys):
    mod = _load(EXAMPLE, "ppo_selfplay")
    out = tmp_path / "ppo"
    assert mod.main(["--games", "2", "--max-steps", "30", "--timesteps", "512",
                     "--n-steps", "32", "--hidden", "16", "--out", str(out), "--json"]) == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["timesteps"] >= 512 and summary["steps_per_s"] > 0
    ctrl = _load(out / "policy.py", "ppo_policy")
    assert ctrl.LAYERS[0][0].shape == (16, 150) and ctrl.LAYERS[-1][0].shape == (2, 16)

    # The exported controller acts as SB3's deterministic policy.
    args = mod.parse(["--games", "1", "--hidden", "8", "--seed", "5", "--out", str(tmp_path)])
    model = mod.make_model(args)
    mod.export(model, tmp_path / "fresh")
    fresh = _load(tmp_path / "fresh" / "policy.py", "fresh_policy")
    obs = np.random.default_rng(0).uniform(0.05, 1.0, (20, 150)).astype(np.float32)
    want, _ = model.predict(obs, deterministic=True)
    got = np.stack([fresh.PPOPolicy().act(o) for o in obs])
    np.testing.assert_allclose(got, np.clip(want, -1, 1), rtol=1e-5, atol=1e-6)

    run = subprocess.run([sys.executable, "-m", "evbots.cli.main", "evaluate",
                          f"python:{out / 'policy.py'}:PPOPolicy", "--against", "kb",
                          "--worlds", "test3", "--pairs", "2", "--json"],
                         capture_output=True, text=True, timeout=600)
    assert run.returncode == 0, run.stderr[-1500:]
    rec = json.loads(run.stdout)
    assert "test3" in json.dumps(rec)
