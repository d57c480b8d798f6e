"""Checkpoints carry the run's identity (issue 12): a checkpoint copied from another run
is refused, an older one of the same run deletes nothing without --discard-later."""

from __future__ import annotations

import json
import shutil

from typer.testing import CliRunner

from evbots.cli.main import app
from evbots.evolution.checkpoint import CHECKPOINT_NAME

runner = CliRunner()


def invoke(*args):
    return runner.invoke(app, [str(a) for a in args])


def _records(run):
    r = invoke("runs", "show", run, "--json")
    assert r.exit_code == 0, r.output
    return [{k: v for k, v in x.items() if k != "seconds"} for x in json.loads(r.output)]


def test_checkpoint_of_another_run_is_refused_and_nothing_changes(tmp_path, tiny,
                                                                 fake_engine):
    a, b = tmp_path / "a", tmp_path / "b"
    assert invoke("evolve", "--config", tiny, "--out", a, "--quiet", "--seed", 1,
                  "--generations", 3).exit_code == 0
    assert invoke("evolve", "--config", tiny, "--out", b, "--quiet", "--seed", 2,
                  "--generations", 1).exit_code == 0
    before = _records(a)
    shutil.copy(b / CHECKPOINT_NAME, a / CHECKPOINT_NAME)
    r = invoke("resume", a, "--quiet")
    assert r.exit_code == 2, r.output
    assert "belongs to another run" in r.output and len(r.output.strip().splitlines()) == 1
    assert _records(a) == before


def test_older_checkpoint_of_the_same_run_deletes_nothing_without_the_flag(tmp_path, tiny,
                                                                           fake_engine):
    run = tmp_path / "run"
    assert invoke("evolve", "--config", tiny, "--out", run, "--quiet",
                  "--generations", 1).exit_code == 0
    old = (run / CHECKPOINT_NAME).read_bytes()
    assert invoke("resume", run, "--quiet", "--generations", 4).exit_code == 0
    full = _records(run)
    assert [x["generation"] for x in full] == [0, 1, 2, 3]
    (run / CHECKPOINT_NAME).write_bytes(old)
    r = invoke("resume", run, "--quiet", "--generations", 4)
    assert r.exit_code == 2 and "--discard-later" in r.output, r.output
    assert _records(run) == full
    r = invoke("resume", run, "--quiet", "--generations", 4, "--discard-later")
    assert r.exit_code == 0, r.output
    assert _records(run) == full  # replayed exactly


def test_a_run_saved_before_the_newer_options_existed_keeps_its_identity():
    """evbots before mutation.weight_reading, mutation.protect_inactive,
    mutation.activity_threshold and fitness.ties hashed a config.json without them: a
    default config must hash the same, or such runs could not be resumed."""
    import hashlib

    from evbots.evolution.checkpoint import IDENTITY_NEUTRAL, config_identity
    from evbots.evolution.config import config_from_dict

    cfg = config_from_dict({"preset": "population4-sees", "seed": 7}, "test")
    old = {k: v for k, v in cfg.to_json().items() if k != "generations"}
    for section, fields in IDENTITY_NEUTRAL.items():
        for name in fields:
            del old[section][name]  # not written by the older evbots
        if not old[section]:
            del old[section]  # a section the older evbots did not have
    digest = hashlib.sha256(json.dumps(old, sort_keys=True).encode()).hexdigest()
    assert config_identity(cfg) == digest
    # a run that uses one of the options is another run
    for extra in ({"fitness": {"ties": "mode1"}}, {"mutation": {"protect_inactive": True}},
                  {"fitness": {"win_speed": 1.0}}, {"fitness": {"win_blocked": 0.5}},
                  {"hall_of_fame": {"size": 5}},
                  {"mutation": {"weight_reading": "per_network"}},
                  {"mutation": {"activity_threshold": 0.5}}):
        other = config_from_dict({"preset": "population4-sees", "seed": 7, **extra}, "test")
        assert config_identity(other) != digest, extra


def test_the_default_identity_is_the_one_runs_of_earlier_sessions_carry():
    """The identity of population4 seed 7 (the design now named population4-sees; a saved
    run keeps the name it was made with) as evbots computed it before fitness.win_speed
    and fitness.win_blocked existed (main at aba2f24): a new option at its neutral value
    must not change the identity of every existing run."""
    from evbots.evolution.checkpoint import config_identity
    from evbots.evolution.config import config_from_dict

    cfg = config_from_dict({"preset": "population4-sees", "name": "population4", "seed": 7},
                           "test")
    assert config_identity(cfg) == (
        "f4254675445c9f2ee3d28cbe1809d5ba5f416479d24d0dc553e9b17f271b9801")
