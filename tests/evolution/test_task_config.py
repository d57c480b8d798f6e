"""Where the task is chosen and recorded (docs/tasks.md; dissertation 7.3.3): the run
configuration (config.json names it only when it is not ctf, a file without it reads as
ctf), ``--task`` on evolve and evaluate (a bad name: one line, exit 2), and a short real
evolution of the sound task that records its task and evolves 154-input networks."""

from __future__ import annotations

import json

from typer.testing import CliRunner

from evbots.cli.main import app
from evbots.evolution.checkpoint import read_checkpoint
from evbots.evolution.config import ConfigError, config_from_dict, load_config, preset
from evbots.evolution.run import Evolution, genome_ops_for

runner = CliRunner()


def test_a_ctf_config_json_is_what_it_was_and_a_sound_one_names_its_task():
    ctf = preset("population4-sees")
    assert ctf.task == "ctf" and "task" not in ctf.to_json()  # the identity of every run
    assert config_from_dict(ctf.to_json()).task == "ctf"
    sound = config_from_dict({"preset": "population4-sees", "task": "sound"})
    assert sound.to_json()["task"] == "sound"
    assert config_from_dict(sound.to_json()) == sound


def test_a_sound_run_hands_its_task_to_the_engine_and_evolves_154_input_networks():
    cfg = config_from_dict({"preset": "population1", "population_size": 4, "task": "sound",
                            "network": {"n_internal": 3}})
    ops = genome_ops_for(cfg)
    state = Evolution.initial_state(cfg, ops)
    assert Evolution(cfg, ops, state).options.task == "sound"
    assert {g.n_inputs for g in state.population.genomes} == {154}


def test_a_bad_task_in_a_config_file_names_the_file_and_the_field(tmp_path):
    path = tmp_path / "bad.toml"
    path.write_text('task = "foraging"\n')
    try:
        load_config(path)
    except ConfigError as exc:
        assert str(exc).startswith(f"{path}: task:") and "known: ctf, sound, forage" in str(exc)
    else:
        raise AssertionError("a bad task was accepted")


def test_a_bad_task_on_the_command_line_is_one_line_and_exit_2(tmp_path):
    for args in (["evolve", "--task", "flocking", "--out", str(tmp_path / "run")],
                 ["evaluate", "kb", "--task", "flocking"],
                 ["play", "--red", "kb", "--green", "kb", "--task", "flocking"]):
        r = runner.invoke(app, args)
        assert r.exit_code == 2, (args, r.output)
        assert r.output.strip().count("\n") == 0, r.output
        assert "unknown task 'flocking'; known: ctf, sound, forage" in r.output
    assert not (tmp_path / "run").exists()


def test_a_short_sound_evolution_runs_and_records_its_task(tmp_path):
    cfg = tmp_path / "tiny.toml"
    cfg.write_text('preset = "population1"\npopulation_size = 4\nmax_steps = 30\n'
                   "[network]\nn_internal = 3\n")
    out = tmp_path / "run"
    r = runner.invoke(app, ["evolve", "--config", str(cfg), "--task", "sound",
                            "--generations", "2", "--out", str(out), "--quiet"])
    assert r.exit_code == 0, r.output
    saved = json.loads((out / "config.json").read_text())
    assert saved["task"] == "sound"
    config = load_config(out / "config.json", legacy=True)
    state = read_checkpoint(out, genome_ops_for(config))
    assert state.generation == 2
    assert {g.n_inputs for g in state.population.genomes} == {154}
    # its networks play the sound task, and are refused in Capture the Flag in one line
    args = ["evaluate", f"{out}:fittest", "--against", "sound-homer", "--worlds", "test1",
            "--pairs", "2", "--max-steps", "20", "--json", "--quiet"]
    for given in (["--task", "sound"], []):  # without --task: the run's own task
        r = runner.invoke(app, [*args, *given])
        assert r.exit_code == 0, r.output
        report = json.loads(r.output.strip().splitlines()[-1])
        assert report["task"] == "sound" and report["worlds"]["test1"]["games"] == 4
    r = runner.invoke(app, [*args, "--task", "ctf"])
    assert r.exit_code == 2 and "takes 154 inputs, a robot has 150" in r.output
    # the chapter-6 best of the run plays the run's task without being told
    r = runner.invoke(app, ["best", str(out), "--tournaments", "2"])
    assert r.exit_code == 0, r.output
    assert (out / "best" / "best_0002.evb").is_file()
    r = runner.invoke(app, ["diagnose", f"{out}:fittest", "--task", "sound", "--against",
                            "sound-homer", "--games", "2", "--max-steps", "15", "--json"])
    assert r.exit_code == 0, r.output
    report = json.loads(r.output.strip().splitlines()[-1])
    assert report["task"] == "sound" and report["sighted"]["games"] == 2
    # the Fig 5.8 strip of the run plays its task without being told; one game too
    r = runner.invoke(app, ["play", str(out), "--generations", "0,2", "--png",
                            str(tmp_path / "strip.png"), "--max-steps", "10", "--json"])
    assert r.exit_code == 0, r.output
    assert len(json.loads(r.output.strip().splitlines()[-1])["games"]) == 2
    r = runner.invoke(app, ["play", "--red", f"{out}:fittest", "--green", "sound-homer",
                            "--task", "sound", "--max-steps", "10", "--json"])
    assert r.exit_code == 0, r.output
    assert json.loads(r.output.strip().splitlines()[-1])["task"] == "sound"


def test_a_short_forage_evolution_runs_and_every_command_plays_its_task(tmp_path):
    cfg = tmp_path / "tiny.toml"
    cfg.write_text('preset = "population1"\npopulation_size = 4\nmax_steps = 30\n'
                   "[network]\nn_internal = 3\n")
    out = tmp_path / "run"
    r = runner.invoke(app, ["evolve", "--config", str(cfg), "--task", "forage",
                            "--generations", "2", "--out", str(out), "--quiet"])
    assert r.exit_code == 0, r.output
    assert json.loads((out / "config.json").read_text())["task"] == "forage"
    state = read_checkpoint(out, genome_ops_for(load_config(out / "config.json",
                                                            legacy=True)))
    assert {g.n_inputs for g in state.population.genomes} == {180}
    args = ["evaluate", f"{out}:fittest", "--against", "forager", "--worlds", "test1",
            "--pairs", "2", "--max-steps", "20", "--json", "--quiet"]
    r = runner.invoke(app, [*args, "--task", "forage"])
    assert r.exit_code == 0, r.output
    report = json.loads(r.output.strip().splitlines()[-1])
    assert report["task"] == "forage" and report["worlds"]["test1"]["games"] == 4
    r = runner.invoke(app, [*args, "--task", "sound"])
    assert r.exit_code == 2 and "takes 180 inputs, a robot has 154" in r.output
    r = runner.invoke(app, ["best", str(out), "--tournaments", "2"])
    assert r.exit_code == 0, r.output
    r = runner.invoke(app, ["diagnose", f"{out}:fittest", "--task", "forage", "--against",
                            "forager", "--games", "2", "--max-steps", "15", "--json"])
    assert r.exit_code == 0, r.output
    assert json.loads(r.output.strip().splitlines()[-1])["task"] == "forage"
    r = runner.invoke(app, ["play", str(out), "--generations", "0,2", "--png",
                            str(tmp_path / "strip.png"), "--max-steps", "10", "--json"])
    assert r.exit_code == 0, r.output
    r = runner.invoke(app, ["play", "--red", f"{out}:fittest", "--green", "forager",
                            "--task", "forage", "--max-steps", "10", "--json"])
    assert r.exit_code == 0, r.output
    assert json.loads(r.output.strip().splitlines()[-1])["task"] == "forage"


def test_a_short_flocking_evolution_runs_and_its_networks_evaluate_diagnose_and_play(tmp_path):
    cfg = tmp_path / "tiny.toml"
    cfg.write_text('preset = "population1"\npopulation_size = 4\nmax_steps = 30\n'
                   "[network]\nn_internal = 3\n")
    out = tmp_path / "run"
    r = runner.invoke(app, ["evolve", "--config", str(cfg), "--task", "flock",
                            "--generations", "2", "--out", str(out), "--quiet"])
    assert r.exit_code == 0, r.output
    assert json.loads((out / "config.json").read_text())["task"] == "flock"
    state = read_checkpoint(out, genome_ops_for(load_config(out / "config.json",
                                                            legacy=True)))
    assert state.generation == 2
    assert {g.n_inputs for g in state.population.genomes} == {150}
    r = runner.invoke(app, ["evaluate", f"{out}:fittest", "--against", "flocker", "--worlds",
                            "test1", "--pairs", "2", "--max-steps", "20", "--json", "--quiet",
                            "--task", "flock"])
    assert r.exit_code == 0, r.output
    report = json.loads(r.output.strip().splitlines()[-1])
    assert report["task"] == "flock" and report["worlds"]["test1"]["games"] == 4
    r = runner.invoke(app, ["diagnose", f"{out}:fittest", "--task", "flock", "--against",
                            "flocker", "--games", "2", "--max-steps", "15", "--json"])
    assert r.exit_code == 0, r.output
    assert json.loads(r.output.strip().splitlines()[-1])["task"] == "flock"
    png = tmp_path / "game.png"
    r = runner.invoke(app, ["play", "--red", f"{out}:fittest", "--green", "flocker",
                            "--task", "flock", "--max-steps", "10", "--json", "--png", str(png)])
    assert r.exit_code == 0, r.output
    assert json.loads(r.output.strip().splitlines()[-1])["task"] == "flock" and png.is_file()
    r = runner.invoke(app, ["best", str(out), "--tournaments", "2"])  # reads the run's task
    assert r.exit_code == 0, r.output
    assert (out / "best" / "best_0002.evb").is_file()


def test_runs_of_two_tasks_are_refused_without_task_in_one_line(tmp_path):
    # evaluate plays the task of the run directories among its controllers: two runs of
    # different tasks leave it undecided, said in one line before anything is played
    for name, task in (("a", "ctf-stall"), ("b", "sound")):
        (tmp_path / name).mkdir()
        cfg = config_from_dict({"preset": "population4-sees", "task": task})
        (tmp_path / name / "config.json").write_text(json.dumps(cfg.to_json()))
    r = runner.invoke(app, ["evaluate", str(tmp_path / "a"), "--against", str(tmp_path / "b"),
                            "--worlds", "test1", "--pairs", "1", "--quiet"])
    assert r.exit_code == 2
    assert r.output.strip().splitlines() == [
        f"error: --task: the runs play different tasks ({tmp_path / 'a'}: ctf-stall, "
        f"{tmp_path / 'b'}: sound); give --task"]
