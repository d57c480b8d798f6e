"""The scripts behind docs/results/evolution-that-sees.md still run from where they live
(docs/results/sees-scripts/, beside the results they made)."""

import importlib.util
import json
import os
import py_compile
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
HERE = ROOT / "docs" / "results" / "sees-scripts"
DATA = ROOT / "docs" / "results" / "data"


def _analyse(*inputs: Path) -> tuple[dict, str]:
    env = {**os.environ, "PYTHONPATH": str(ROOT / "src")}
    out = subprocess.run([sys.executable, str(HERE / "sees_experiment_analyse.py"),
                          *map(str, inputs)], capture_output=True, text=True, env=env,
                         check=True, cwd=ROOT).stdout
    table, ranking = out.rsplit("\n}\n", 1)
    return json.loads(table + "\n}"), ranking


def test_the_analysis_of_the_stored_rows_and_a_round_3_study_runs():
    summary, ranking = _analyse(DATA / "evolution-that-sees-eval.jsonl",
                                ROOT / "docs" / "results" / "sees-round3",
                                DATA / "chapter6-criteria.jsonl")
    assert {"nelson2003", "bounded", "chapter6-default"} <= set(summary)
    assert summary["nelson2003"]["seeds"] == [101, 102, 103, 104, 105]
    assert ranking.startswith("ranking: [")


def test_every_variant_of_the_evolve_script_is_a_valid_configuration():
    spec = importlib.util.spec_from_file_location("sees_evolve", HERE / "sees_experiment_evolve.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)  # its work is under ``if __name__ == "__main__"``
    for name in module.VARIANTS:
        cfg = module.variant_config(name, 101)
        assert (cfg.name, cfg.seed, cfg.initial_population_seed) == (name, 101, 101)
    assert module.variant_config("nelson2003", 101).network.output_unit == "linear"
    assert module.variant_config("bounded-blocked", 102).fitness.stuck == "blocked_share"
    assert set(module.ROUND1) <= set(module.VARIANTS)


@pytest.mark.parametrize("script", ["sees_experiment_evaluate.py", "chapter6_criteria.py"])
def test_the_other_scripts_compile(script, tmp_path):
    py_compile.compile(str(HERE / script), cfile=str(tmp_path / "x.pyc"), doraise=True)


def test_the_goal_distance_script_prints_a_row_per_world_with_its_medians():
    env = {**os.environ, "PYTHONPATH": str(ROOT / "src")}
    out = subprocess.run([sys.executable, str(HERE / "goal_distances.py"), "3"],
                         capture_output=True, text=True, env=env, check=True, cwd=ROOT).stdout
    rows = [line.split(" | ") for line in out.splitlines()[2:]]
    assert [r[0] for r in rows] == (
        [f"| training, goal_unseen, train{k}" for k in range(1, 8)]
        + [f"| evaluation, {w}" for w in ("test1, seed 1", "test2, seed 1", "test3, seed 1",
                                         "test3, seed 7")])
    assert [int(r[1]) for r in rows] == [6] * 7 + [240] * 4  # two teams a placement
    # no goal is nearer than the placement's 24 in, nor out of reach
    assert all(float(r[2]) >= 24 and r[5] == "0 |" for r in rows)
    # the evaluation rows are the fixed chapter-6 positions: the measured medians
    assert [r[2] for r in rows[7:]] == ["57", "55", "78", "81"]


def test_the_race_anatomy_counts_the_evaluation_tournaments_games():
    # the race is played on the evaluation games of the studies (test3, seed 7): its
    # outcomes are the evaluation tournament's, and its losses split three ways
    spec = importlib.util.spec_from_file_location("race", HERE / "race_anatomy.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    from evbots.evaluation.tournament import evaluate

    row = module.race("ctf", "wanderer")
    record = evaluate("wanderer", "kb", worlds=["test3"], pairs=120, seed=7)["worlds"]["test3"]
    assert (row["W"], row["L"], row["D"]) == (record["wins"], record["losses"],
                                              record["draws"])
    assert row["lost_never_saw"] + row["lost_saw_first"] + row["lost_saw_later"] == row["L"]
    assert 0 <= row["won_saw_first"] <= row["W"]
    assert 0 < row["sees_ever_kb"] <= 240 and 0 <= row["sees_ever"] <= 240


def test_the_travel_script_measures_both_teams_on_the_evaluation_games():
    spec = importlib.util.spec_from_file_location("travel", HERE / "travel.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    row = module.travel("ctf", "idle")
    # an idle team never moves: no path from its start, no games past 60 in; kb travels
    assert row["path_median"] == row["line_median"] == 0.0 and row["far_share"] == 0.0
    assert row["path_median_kb"] > 40 and row["far_share_kb"] > 0.2
    # a path around the walls is never shorter than the straight line
    assert row["path_median_kb"] >= row["line_median_kb"]
    assert 0 <= row["missed"] <= row["turn_ever"] <= 240
    assert 0 <= row["missed_kb"] <= row["turn_ever_kb"] <= 240


def _script(name: str):
    spec = importlib.util.spec_from_file_location(name, HERE / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_the_gait_of_a_straight_line_a_spin_and_a_one_handed_robot_is_known():
    import numpy as np

    gait = _script("gait")
    n = 30
    line = np.zeros((n + 1, 3))
    line[:, 0] = np.arange(n + 1) * 2.0  # 2 in a step east, straight
    speed, moving, turn, straight, one_way, _ = gait.robot_gait(line, np.ones((n, 2)))
    assert (speed, moving, turn, straight) == (2.0, 1.0, 0.0, 1.0)
    assert np.isnan(one_way)  # never turned
    spin = np.zeros((n + 1, 3))
    spin[:, 2] = np.arange(n + 1) * 0.3  # turning on the spot, left
    cmd = np.tile([-1.0, 1.0], (n, 1))
    speed, moving, turn, straight, one_way, left = gait.robot_gait(spin, cmd)
    assert speed == 0.0 and moving == 0.0 and abs(turn - 0.3) < 1e-12 and np.isnan(straight)
    assert (one_way, left) == (1.0, 1.0)
    cmd[::5] = [1.0, -1.0]  # a right turn every fifth step: four fifths left
    assert gait.robot_gait(spin, cmd)[4:] == (0.8, 0.8)


def test_the_gait_script_measures_kb_against_itself_alike_on_both_sides():
    row = _script("gait").gait("ctf", "kb")
    for name in ("speed", "moving", "straight10", "one_way"):
        assert abs(row[name] - row[name + "_kb"]) < 0.05, name
    assert row["straight10"] > 0.9 and 0.5 <= row["one_way"] <= 1.0


def test_the_trail_use_script_cuts_only_the_trail_inputs_connections(tmp_path):
    import numpy as np

    from evbots.networks import BOUNDED, initial_network
    from evbots.networks.files import save_networks

    net = initial_network(np.random.default_rng(2), n_inputs=154, n_internal=4,
                          output_type=BOUNDED)
    path = tmp_path / "net.evb"
    save_networks(path, [net])
    env = {**os.environ, "PYTHONPATH": str(ROOT / "src")}
    out = subprocess.run([sys.executable, str(HERE / "trail_use.py"), str(path)],
                         capture_output=True, text=True, env=env, check=True, cwd=ROOT).stdout
    row = json.loads(out)
    assert row["trail_connections"] == int(net.mask[:, 150:153].sum()) > 0
    assert sum(row["wld"]) == sum(row["wld_trail_cut"]) == 240
    assert 0.0 <= row["changed_share"] <= 1.0


def test_the_mirror_map_reverses_each_video_block_and_swaps_the_side_trail_probes():
    ts = _script("turn_sources")
    m = ts.mirror_index(151)
    assert m[:30].tolist() == list(range(29, -1, -1)) and m[120] == 149 and m[150] == 150
    t = ts.mirror_index(154)
    assert (t[150], t[151], t[152], t[153]) == (152, 151, 150, 153)
    assert sorted(t.tolist()) == list(range(154))  # a permutation


def test_the_turn_split_adds_up_and_a_hand_made_one_handed_network_shows_its_offset():
    """A network whose wheels read only input 0 (a wall group at the far left) with equal
    and opposite weights, and the right wheel a bias: the steering's bias part is the
    bias, the scene part follows input 0 and its mirror reads input 29 instead."""
    import numpy as np

    from evbots.networks import BOUNDED, Network

    ts = _script("turn_sources")
    L, N = 151, 153
    mask = np.zeros((N, N + 1), bool)
    weights = np.zeros((N, N + 1))
    mask[151, 0] = mask[152, 0] = mask[152, N] = True
    weights[151, 0], weights[152, 0], weights[152, N] = -0.5, 0.5, 0.4
    types = np.zeros(N, np.int8)
    types[151:] = BOUNDED
    net = Network(n_inputs=L, types=types, delays=np.zeros(N, np.int8),
                  outputs=np.array([151, 152]), birth=np.zeros(N, np.int32),
                  weights=weights, mask=mask)
    rng = np.random.default_rng(3)
    x = rng.random((5, 2, L))
    acts = ts.forward(net, x)
    assert np.allclose(acts[..., 151], -0.5 * x[..., 0])
    assert np.allclose(acts[..., 152], np.clip(0.5 * x[..., 0] + 0.4, -1, 1))
    c = (weights[152, :N] - weights[151, :N]) / 2
    parts = ts.split(net, c, 0.2, ts.view(acts, 151, 0), ts.mirror_index(L))
    assert np.allclose(parts["bias"], 0.2)
    assert np.allclose(parts["scene"], 0.5 * x[..., 0])
    assert np.allclose(parts["scene_mirror"], 0.5 * x[..., 29])
    assert np.allclose(parts["memory"], 0.0)
    # a delay of 2 reads the sources before the unit two steps back, itself and the later
    # ones three steps back (eq 4.8), zeros before the start
    seen = ts.view(acts, 151, 2)
    assert np.array_equal(seen[2:, :, :151], acts[:-2, :, :151]) and not seen[:2].any()
    assert np.array_equal(seen[3:, :, 151:], acts[:-3, :, 151:]) and not seen[:3, :, 151:].any()


def test_the_turn_sources_script_replays_the_commands_it_splits():
    row = _script("turn_sources").turn_sources("ctf-stall", "initial:5")
    assert row["robots"] == 480 and row["replay_error"] < 1e-9
    assert 0.7 < row["at_rest_share"] < 0.95
    assert row["bias_sd"] == 0.0 and row["scene_sd"] > 0.0
