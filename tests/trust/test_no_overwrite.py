"""``net new``, ``net convert`` and ``best`` refuse to overwrite an existing --out file
unless --force (issue 12), as ``evolve`` refuses a non-empty run directory."""

from __future__ import annotations

from typer.testing import CliRunner

from evbots.cli.main import app

runner = CliRunner()


def invoke(*args):
    return runner.invoke(app, [str(a) for a in args])


def test_net_new_and_convert_keep_an_existing_out_file_without_force(tmp_path):
    src, out = tmp_path / "a.evb", tmp_path / "b.json"
    assert invoke("net", "new", "--out", src, "--internal", 2).exit_code == 0
    out.write_text("precious")
    for cmd in (("net", "new", "--out", out, "--internal", 2),
                ("net", "convert", src, "--out", out)):
        res = invoke(*cmd)
        assert res.exit_code == 2 and "refusing to overwrite" in res.output, res.output
        assert out.read_text() == "precious"
    res = invoke("net", "convert", src, "--out", out, "--force")
    assert res.exit_code == 0, res.output
    assert out.read_text().startswith("{")


def test_best_keeps_an_existing_out_file_before_any_work(tmp_path):
    run, out = tmp_path / "run", tmp_path / "best.evb"
    run.mkdir()
    (run / "config.json").write_text("{}")
    out.write_text("precious")
    res = invoke("best", run, "--out", out)
    assert res.exit_code == 2 and "refusing to overwrite" in res.output, res.output
    assert out.read_text() == "precious"
