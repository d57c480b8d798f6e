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


TINY = ["--games", "1", "--max-steps", "20", "--timesteps", "64", "--n-steps", "16",
        "--hidden", "8"]


def test_ppo_selfplay_writes_nothing_outside_its_out_folder(tmp_path, monkeypatch, capsys):
    import tempfile

    tmp = tmp_path / "tmpdir"
    tmp.mkdir()
    monkeypatch.setenv("TMPDIR", str(tmp))
    monkeypatch.delenv("SB3_LOGDIR", raising=False)
    # torch's own compile cache, $TMPDIR/torchinductor_<user> (one per user, reused by every
    # run: torch._dynamo makes it when imported), is torch's to place; put it aside here.
    monkeypatch.setenv("TORCHINDUCTOR_CACHE_DIR", str(tmp_path / "torch-cache"))
    monkeypatch.setattr(tempfile, "tempdir", None)  # gettempdir() reads TMPDIR again
    assert tempfile.gettempdir() == str(tmp)
    mod = _load(EXAMPLE, "ppo_selfplay_quiet")
    out = tmp_path / "ppo"
    assert mod.main([*TINY, "--out", str(out), "--json"]) == 0
    assert list(tmp.iterdir()) == []  # SB3's default logger makes $TMPDIR/SB3-<date>
    assert sorted(p.name for p in out.iterdir()) == sorted(mod.EXPORT_FILES)
    header = (out / "progress.csv").read_text().splitlines()[0]
    assert "time/total_timesteps" in header


def test_ppo_selfplay_refuses_an_out_that_is_a_file_or_holds_an_export(tmp_path, capsys):
    mod = _load(EXAMPLE, "ppo_selfplay_refusals")
    (tmp_path / "file").write_text("x")
    assert mod.main([*TINY, "--out", str(tmp_path / "file")]) == 2
    err = capsys.readouterr().err
    assert err.strip() == f"ppo_selfplay: --out {tmp_path / 'file'}: is a file; give a " \
                          "directory for policy.npz and policy.py"
    run = tmp_path / "run"
    run.mkdir()
    (run / "policy.npz").write_text("keep")
    assert mod.main([*TINY, "--out", str(run)]) == 2
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1 and "already holds policy.npz" in err
    assert [p.name for p in run.iterdir()] == ["policy.npz"]
    assert (run / "policy.npz").read_text() == "keep"


def test_the_exported_ppo_controller_refuses_weights_it_was_not_exported_with(tmp_path):
    from evbots.controllers.errors import ControllerError
    from evbots.evaluation.controller_spec import parse_controller

    mod = _load(EXAMPLE, "ppo_selfplay_pin")
    for seed, name in ((1, "a"), (2, "b")):
        mod.export(mod.make_model(mod.parse(["--games", "1", "--hidden", "8", "--seed",
                                             str(seed), "--out", str(tmp_path)])),
                   tmp_path / name)
    spec = f"python:{tmp_path / 'a' / 'policy.py'}:PPOPolicy"
    assert parse_controller(spec).resolve().name == "ppo"
    (tmp_path / "a" / "policy.npz").write_bytes((tmp_path / "b" / "policy.npz").read_bytes())
    with pytest.raises(ControllerError, match="is not the .* that .*policy.py was exported"):
        parse_controller(spec).resolve()
