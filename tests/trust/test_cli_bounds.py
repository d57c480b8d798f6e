"""Counts and seeds on the command line are bounded (issue 12): a negative --seed in any
command, or a huge --pairs, --max-steps or --tournaments, is refused with exit 2 before
any work."""

from __future__ import annotations

import pytest
from typer.testing import CliRunner

from evbots.cli.main import app

runner = CliRunner()

SEEDED = [
    ["net", "new", "--out", "{tmp}/n.evb"],
    ["imitate", "--out", "{tmp}/im"],
    ["wander", "--out", "{tmp}/wa"],
    ["demo", "--out", "{tmp}/demo"],
    ["vision", "calibrate"],
    ["vision", "fidelity"],
    ["vision", "render", "{tmp}/scene.json", "--png", "{tmp}/x.png"],
    ["drive", "kb", "--images", "{tmp}"],
    ["play", "--red", "kb", "--green", "kb"],
    ["evaluate", "kb"],
    ["evolve", "--out", "{tmp}/run"],
    ["diagnose", "kb", "--games", "2"],
]


def _run(args, tmp_path):
    return runner.invoke(app, [a.format(tmp=tmp_path) for a in args])


@pytest.mark.parametrize("args", SEEDED, ids=lambda a: " ".join(a[:2]))
@pytest.mark.parametrize("seed", ["-1", str(2**70)])
def test_out_of_range_seed_is_refused_in_every_command(tmp_path, args, seed):
    res = _run([*args, "--seed", seed], tmp_path)
    assert res.exit_code == 2, res.output
    assert isinstance(res.exception, SystemExit) and "Traceback" not in res.output
    assert "--seed" in res.output
    assert sorted(p.name for p in tmp_path.iterdir()) == []  # nothing written


@pytest.mark.parametrize("args", [
    ["evaluate", "kb", "--pairs", "1000000000"],
    ["evaluate", "kb", "--max-steps", "1000000000"],
    ["play", "--red", "kb", "--green", "kb", "--max-steps", "1000000000"],
    ["best", "{tmp}", "--tournaments", "1000000000"],
    ["sweep", "{tmp}", "--pairs", "1000000000"],
    ["net", "new", "--out", "{tmp}/n.evb", "--count", "1000000000"],
    # issue 25: these ran out of memory, overflowed or ran for ever
    ["net", "new", "--out", "{tmp}/n.evb", "--inputs", "99999999999999999999999"],
    ["net", "new", "--out", "{tmp}/n.evb", "--internal", "99999999999999999999999"],
    ["diagnose", "kb", "--max-steps", "99999999999999999999999"],
    ["diagnose", "kb", "--blind-from", "99999999999999999999999"],
    ["study", "run", "quick", "--out", "{tmp}/s", "--workers", "99999999999999999999999"],
    ["reproduce", "--out", "{tmp}/r", "--workers", "99999999999999999999999"],
    ["vision", "calibrate", "--scenes", "99999999999999999999999"],
    ["vision", "fidelity", "--scenes", "99999999999999999999999"],
    ["vision", "calibrate", "--noise", "1e300"],
    ["imitate", "--out", "{tmp}/im", "--epochs", "99999999999999999999999"],
], ids=lambda a: " ".join(a[:1] + a[-2:-1]))
def test_huge_counts_are_refused_before_any_work(tmp_path, args):
    res = _run(args, tmp_path)
    assert res.exit_code == 2, res.output
    assert isinstance(res.exception, SystemExit) and "Traceback" not in res.output
