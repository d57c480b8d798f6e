"""The command line starts fast and speaks plainly (issue 12, a newcomer's first hour).

``--help`` and ``--version`` import no Numba, NumPy, SciPy, matplotlib, Ray or FastAPI
(each command imports what it needs when it runs); boolean options are plain flags in
help; usage errors (a range, a type, an unknown option) are one line naming the option
and the value, exit 2.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest
from typer.testing import CliRunner

from evbots.cli.main import app

SRC = str(Path(__file__).resolve().parents[2] / "src")
HEAVY = ("numba", "numpy", "scipy", "matplotlib", "ray", "fastapi", "PIL", "pandas")


def _python(*args: str) -> subprocess.CompletedProcess:
    env = {**os.environ, "PYTHONPATH": SRC, "COLUMNS": "100"}
    return subprocess.run([sys.executable, *args], capture_output=True, text=True, env=env,
                          timeout=120)


def _imported(importtime_stderr: str) -> set[str]:
    """Top-level package names in ``python -X importtime`` output."""
    names = set()
    for line in importtime_stderr.splitlines():
        if line.startswith("import time:") and "|" in line:
            names.add(line.rsplit("|", 1)[1].strip().split(".")[0])
    return names


@pytest.mark.parametrize("args", [["--help"], ["--version"], ["evaluate", "--help"]])
def test_help_and_version_import_no_heavy_module(args):
    res = _python("-X", "importtime", "-m", "evbots.cli.main", *args)
    assert res.returncode == 0, res.stderr[-2000:]
    assert res.stdout.strip()
    loaded = _imported(res.stderr)
    assert "typer" in loaded  # the parser did run
    assert sorted(loaded & set(HEAVY)) == []


def test_every_commands_help_imports_no_heavy_module():
    """All commands' --help in one process: the modules loaded afterwards."""
    script = f"""
import sys
from typer.main import get_command
from typer.testing import CliRunner
from evbots.cli.main import app

root = get_command(app)
paths = []
def walk(cmd, path):
    for name, sub in getattr(cmd, "commands", {{}}).items():
        paths.append(path + [name])
        walk(sub, path + [name])
walk(root, [])
runner = CliRunner()
text = ""
for p in paths:
    res = runner.invoke(app, p + ["--help"], env={{"COLUMNS": "200"}})
    assert res.exit_code == 0, (p, res.output)
    text += res.output
print(len(paths))
print(",".join(sorted(m for m in {HEAVY!r} if m in sys.modules)))
print("SPEC" in text, "<bool>" in text)
"""
    res = _python("-c", script)
    assert res.returncode == 0, res.stderr[-2000:]
    count, heavy, marks = res.stdout.split("\n")[:3]
    assert int(count) >= 40  # every command and subcommand was asked for its help
    assert heavy == ""
    assert marks == "False False"  # no "SPEC" citation, no "<bool>" in any help


def test_docs_and_sources_cite_no_spec_file():
    """The system spec is not in the repository: docs cite the dissertation instead."""
    import re

    root = Path(__file__).resolve().parents[2]
    files = [root / "README.md", *(root / "docs").rglob("*.md"),
             *(root / "src").rglob("*.py")]
    cited = [str(f.relative_to(root)) for f in files
             if re.search(r"\bSPEC\b", f.read_text(encoding="utf-8"))]
    assert cited == []


runner = CliRunner()


def test_boolean_options_are_plain_flags_in_help():
    res = runner.invoke(app, ["evaluate", "--help"], env={"COLUMNS": "120"})
    assert res.exit_code == 0
    assert "<bool>" not in res.output
    assert "--json" in res.output and "<int>" in res.output  # valued options keep their type
    top = runner.invoke(app, ["--help"], env={"COLUMNS": "120"})
    assert "<bool>" not in top.output and "--version" in top.output


@pytest.mark.parametrize("args, line", [
    (["reproduce", "--out", "x", "--seeds", "0"],
     "error: --seeds 0: input should be greater than or equal to 1 (evbots reproduce --help)"),
    (["study", "run", "quick", "--out", "x", "--workers", "-1"],
     "error: --workers -1: input should be greater than or equal to 1 "
     "(evbots study run --help)"),
    (["league", "play", "--games", "abc"],
     "error: --games abc: input should be a valid integer, unable to parse string as an "
     "integer (evbots league play --help)"),
    (["evaluate", "kb", "--pairs", "1 2"],
     "error: --pairs '1 2': input should be a valid integer, unable to parse string as an "
     "integer (evbots evaluate --help)"),
    (["evaluate", "kb", "--bogus"], "error: No such option: --bogus (evbots evaluate --help)"),
    (["evolve", "--quiet"], "error: Missing option '--out'. (evbots evolve --help)"),
    (["evaluat"], "error: No such command 'evaluat'. Did you mean 'evaluate'? "
     "(evbots --help)"),
    (["play", "--red", "kb", "--green", "kb", "--seed", "1" + "0" * 400],
     "error: --seed 1000000000…0000000000 (401 characters): input should be less than or "
     "equal to 9223372036854775807 (evbots play --help)"),
    (["play", "--red", "kb", "--green", "kb", "--seed", "1" + "0" * 5000],
     "error: --seed 1000000000…0000000000 (5001 characters): unable to parse input string "
     "as an integer, exceeded maximum size (evbots play --help)"),
])
def test_usage_errors_are_one_line_naming_option_and_value_exit_2(args, line):
    res = runner.invoke(app, args, prog_name="evbots")
    assert res.exit_code == 2
    assert res.output.strip() == line
    assert "╭" not in res.output and "Traceback" not in res.output


@pytest.mark.parametrize("delay", [0.4, 1.0])
def test_ctrl_c_before_the_command_starts_is_one_line_and_exit_130(tmp_path, delay):
    """Start-up is fast now, so these delays land in the imports of evbots.cli.main, in
    building the command or in typer's parsing (which imports pydantic): one line each."""
    import signal
    import time

    from startup_child import start_evbots

    proc = start_evbots(["evolve", "--preset", "population4", "--out", str(tmp_path / "run"),
                         "--quiet"])
    time.sleep(delay)
    if proc.poll() is not None:
        pytest.skip("the command ended before the signal")
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=300)
    assert "Traceback" not in err, err
    assert proc.returncode == 130, (proc.returncode, err)
    assert len(err.strip().splitlines()) == 1 and err.startswith("interrupted"), err
