"""How the evolution run wires the rules of chapter 5 (issue 16, part 4).

The unit tests of :mod:`evbots.evolution` pin each rule alone (the GA, the tournament
forms, eq 5.1-5.3); these tests pin that the *run* (:class:`evbots.evolution.run.Evolution`
ask/tell, :func:`evbots.evolution.run.evolve`) uses them: the elite of two generations back
(4.5.3), one placement per tournament drawn anew every generation (5.3.2), the preset's
opponent form (Table 5.3), eq 5.1-5.3 with half the *current* world's greatest dimension
and the config's Table 5.1 constants, the out-of-range count of 5.2 (either wheel), and the
training time limit of 220 steps (5.6). Every expected value is computed here by hand from
what the engine (a recording fake, or the real :func:`evbots.game.engine.play_games`)
returned, never by calling the code under test.
"""

from __future__ import annotations

import numpy as np
import pytest
from evo_fakes import FakeOps, small_config
from wiring_fakes import Recorder, step_run

from evbots.evolution import evolve
from evbots.evolution.checkpoint import EvolutionState
from evbots.evolution.config import PRESETS, config_from_dict, preset
from evbots.evolution.ga import GASizes, initial_population
from evbots.evolution.incremental import WorldState
from evbots.evolution.reporters import RecordingReporter
from evbots.evolution.run import genome_ops_for
from evbots.evolution.rundb import RunDB

OPS = FakeOps()

#: D of eq 5.3, half the greatest dimension of each training world (5.2, 5.3.1): the
#: worlds are squares of 72, 84, ..., 144 in.
HALF_DIMENSION = {"train1": 36.0, "train2": 42.0, "train3": 48.0, "train4": 54.0,
                  "train5": 60.0, "train6": 66.0, "train7": 72.0}


def opponents(call):
    """(P, 2) the focal individual's opponent in its game as red and as green, checking
    the reciprocal-pair layout on the way (game 2i: i red, game 2i + 1: i green)."""
    red, green = call["red"], call["green"]
    p = len(red) // 2
    assert red[0::2].tolist() == list(range(p)) and green[1::2].tolist() == list(range(p))
    return np.stack([green[0::2], red[1::2]], axis=1)


def hand_fitness(call, fit, half_dimension, oor=None):
    """Eq 5.1-5.3 and Table 5.1 for every individual of one recorded tournament, computed
    game by game from the engine's results; ``fit`` is the config's fitness table, ``oor``
    an optional (P, 2) override of the out-of-range fractions."""
    res, p = call["results"], len(call["red"]) // 2
    alpha = 1.0 / half_dimension if fit.alpha is None else fit.alpha
    values = []
    for i in range(p):
        wins = draws = 0
        penalties = []
        for col, (game, team) in enumerate(((2 * i, 0), (2 * i + 1, 1))):
            w = int(res.winner[game])
            wins += w == team
            draws += w == -1
            d = float(res.displacement[game, team])
            o = float(res.out_of_range[game, team]) if oor is None else float(oor[i][col])
            stuck = (float(res.blocked_share[game, team]) if fit.stuck == "blocked_share"
                     else float(bool(res.immobilised[game, team])))
            penalties.append(alpha * max(0.0, half_dimension - d) + fit.s * stuck + fit.m * o)
        if wins == 2:
            values.append(fit.win_win)
        elif wins == 1 and draws == 1:
            values.append(fit.win_draw)
        elif wins == 1:
            values.append(fit.win_lose)
        else:
            values.append(-(penalties[0] + penalties[1]) / 2.0)
    return np.array(values)


def pair_kinds(call):
    """The Table 5.1 rows (wins, draws) that occurred in a recorded tournament."""
    res, p = call["results"], len(call["red"]) // 2
    kinds = set()
    for i in range(p):
        w = [int(res.winner[2 * i]), int(res.winner[2 * i + 1])]
        kinds.add((int(w[0] == 0) + int(w[1] == 1), w.count(-1)))
    return kinds


# --- n-elitism (4.5.3) -------------------------------------------------------------------

def test_every_population_holds_the_fittest_of_two_generations_back_in_its_last_slot():
    cfg = small_config("population2-sees")
    records = step_run(cfg, 16, Recorder())
    sizes = GASizes.for_population(cfg.population_size)
    decisive = 0
    for g in range(1, len(records) - 1):
        before, current, after = records[g - 1], records[g], records[g + 1]
        elite_id = int(before.population.ids[before.best_index])
        assert int(after.population.ids[-1]) == elite_id
        assert after.population.genomes[-1].equals(before.best_genome)
        # generations where the elite is neither P_g's best nor its next-ranked (what a
        # run using P_g instead of P_{g-1} would re-insert) and selection alone dropped it
        alternatives = {int(current.population.ids[current.order[k]])
                        for k in (0, sizes.survivors)}
        if (elite_id not in alternatives
                and elite_id not in after.population.ids[:sizes.survivors].tolist()):
            decisive += 1
    assert decisive >= 3
    # generation 0 has no P_{-1}: its elite slot is the next-ranked of P_0
    first = records[0]
    assert int(records[1].population.ids[-1]) == \
        int(first.population.ids[first.order[sizes.survivors]])


def test_the_real_engines_run_database_shows_the_elite_of_two_generations_back(tmp_path):
    from evbots.game.engine import play_games

    cfg = preset("population4-sees").model_copy(update={
        "population_size": 4, "generations": 5, "max_steps": 25, "seed": 3})
    evolve(cfg, tmp_path / "r", play_games, quiet=True)
    with RunDB(tmp_path / "r" / "run.sqlite") as db:
        gens, inds = db.generations(), db.individuals()
    last = {(i["generation"], i["idx"]): i["id"] for i in inds}
    for g in range(1, 4):
        assert last[(g + 1, 3)] == gens[g - 1]["best_id"]


# --- one placement per tournament, drawn anew every generation (5.3.2) ------------------

def test_every_tournament_of_every_generation_has_its_own_placement():
    cfg = small_config("population4-sees", tournaments_per_generation=2)
    rec = Recorder()
    records = step_run(cfg, 6, rec)
    placements = [c["placement"] for c in rec.calls]
    assert len(placements) == 12
    for a in range(len(placements)):
        for b in range(a + 1, len(placements)):
            assert placements[a] != placements[b], (a, b)
    assert [c["world"] for c in rec.calls] == [r.world for r in records for _ in range(2)]


def test_the_real_engine_starts_all_games_of_a_tournament_from_its_one_placement(monkeypatch):
    import evbots.game.engine as engine

    starts = []
    real = engine.play_matches

    def spy(world, robots, goals, *args, **kwargs):
        starts.append((np.array(robots), np.array(goals)))
        return real(world, robots, goals, *args, **kwargs)

    monkeypatch.setattr(engine, "play_matches", spy)
    cfg = preset("population1-sees").model_copy(update={"population_size": 4, "max_steps": 5})
    step_run(cfg, 3, engine.play_games, ops=genome_ops_for(cfg))
    assert len(starts) == 3
    for robots, goals in starts:
        assert robots.shape == (8, 4, 3)
        assert np.all(robots == robots[0]) and np.all(goals == goals[0])
    firsts = [r[0] for r, _ in starts]
    assert not np.array_equal(firsts[0], firsts[1])
    assert not np.array_equal(firsts[1], firsts[2])


# --- the preset's opponent form (Table 5.3, 5.3.2) ---------------------------------------

def is_constant(opp):
    """One individual c opposes every other individual in both its games, and c plays one
    other individual in both of its own."""
    p = opp.shape[0]
    values, counts = np.unique(opp, return_counts=True)
    c = int(values[np.argmax(counts)])
    others = np.arange(p) != c
    return bool(np.all(opp[others] == c) and opp[c, 0] == opp[c, 1] != c)


@pytest.mark.parametrize("name, form", [("population1-sees", "constant"),
                                        ("population2-sees", "random"),
                                        ("population3-sees", "constant"),
                                        ("population4-sees", "random")])
def test_each_preset_builds_every_tournament_with_its_opponent_form(name, form):
    rec = Recorder()
    step_run(small_config(name, tournaments_per_generation=2), 5, rec)
    assert len(rec.calls) == 10
    constants = []
    split_pairs = 0
    for call in rec.calls:
        opp = opponents(call)
        assert np.all(opp != np.arange(opp.shape[0])[:, None])  # nobody plays itself
        if form == "constant":
            assert is_constant(opp)
            constants.append(int(np.bincount(opp.ravel()).argmax()))
        else:
            assert not is_constant(opp)
            split_pairs += int(np.count_nonzero(opp[:, 0] != opp[:, 1]))
    if form == "constant":
        assert len(set(constants)) > 1  # the constant opponent is drawn anew
    else:
        # a new opponent for every game: with 12 individuals the two games of a pair
        # differ 10 times in 11; 120 pairs give 109 (sd 3); one opponent per pair gives 0
        assert split_pairs > 90


# --- eq 5.1-5.3 with the run's config (5.2, Table 5.1) ------------------------------------

CHANGED_FITNESS = {"win_win": 7.0, "win_draw": 2.5, "win_lose": 0.75, "s": 0.4, "m": 1.7}


@pytest.mark.parametrize("fitness", [{}, CHANGED_FITNESS, {"alpha": 0.05, "s": 2.0, "m": 0.0},
                                     {**CHANGED_FITNESS, "stuck": "immobilised"}],
                         ids=["defaults", "changed-table-5-1", "explicit-alpha", "immobilised"])
def test_run_fitness_is_eq_5_1_to_5_3_with_the_configs_constants_and_current_worlds_d(
        tmp_path, fitness):
    cfg = small_config("population4-sees", threshold=3.0, fitness=fitness)
    rec, reporter = Recorder(), RecordingReporter()
    evolve(cfg, tmp_path / "r", rec, 14, [reporter], quiet=True, genome_ops=OPS)
    records = reporter.records
    assert len(rec.calls) == len(records) == 14
    kinds = set()
    for call, record in zip(rec.calls, records, strict=True):
        assert call["world"] == record.world
        expected = hand_fitness(call, cfg.fitness, HALF_DIMENSION[record.world])
        np.testing.assert_allclose(record.fitness, expected, rtol=0, atol=1e-12)
        kinds |= pair_kinds(call)
    # every row of Table 5.1 and several worlds (so several D) were exercised
    assert {(2, 0), (1, 1), (1, 0), (0, 2), (0, 1), (0, 0)} <= kinds
    assert len({r.world for r in records}) >= 3
    with RunDB(tmp_path / "r" / "run.sqlite") as db:
        stored = np.array([i["fitness"] for i in db.individuals()])
    np.testing.assert_allclose(stored, np.concatenate([r.fitness for r in records]), atol=0)


def test_changing_table_5_1_in_the_config_changes_exactly_the_mode_2_fitnesses():
    base = small_config("population2-sees")
    changed = small_config("population2-sees", fitness=CHANGED_FITNESS)
    a, b = step_run(base, 1, Recorder())[0], step_run(changed, 1, Recorder())[0]
    mode2 = a.mode2_fraction == 1.0
    assert mode2.any() and (~mode2).any()
    table = {3.0: 7.0, 1.0: 2.5, 0.5: 0.75}
    assert [table[v] for v in a.fitness[mode2]] == b.fitness[mode2].tolist()
    assert np.all(a.fitness[~mode2] != b.fitness[~mode2])  # s and m changed too


def test_real_engine_fitness_is_eq_5_1_to_5_3_of_the_engines_results():
    from evbots.game.engine import play_games

    cfg = config_from_dict({"preset": "population1-sees", "population_size": 6, "max_steps": 30,
                            "seed": 4, "fitness": CHANGED_FITNESS})
    rec = Recorder(play_games)
    records = step_run(cfg, 2, rec, ops=genome_ops_for(cfg))
    for call, record in zip(rec.calls, records, strict=True):
        assert call["world"] == "train7" and call["max_steps"] == 30
        expected = hand_fitness(call, cfg.fitness, HALF_DIMENSION["train7"])
        np.testing.assert_allclose(record.fitness, expected, rtol=0, atol=1e-12)
        assert call["results"].displacement.max() < 72.0  # the D term is in play


# --- out of range: either wheel (5.2) ----------------------------------------------------

def constant_network(left, right):
    """A Table 5.2-shaped network (150 inputs) whose two linear outputs are constants."""
    from evbots.networks import INPUT, LINEAR, Network

    n = 152
    types = np.full(n, INPUT, dtype=np.int8)
    types[150:] = LINEAR
    mask = np.zeros((n, n + 1), dtype=bool)
    mask[150:, n] = True
    weights = np.zeros((n, n + 1))
    weights[150, n], weights[151, n] = left, right
    return Network(n_inputs=150, types=types, delays=np.zeros(n, dtype=np.int8),
                   outputs=np.array([150, 151]), birth=np.zeros(n, dtype=np.int32),
                   weights=weights, mask=mask)


#: (left, right) wheel commands and whether a robot-step with them is out of range.
COMMANDS = [((1.5, 0.5), True), ((0.5, -1.25), True), ((0.9, -0.9), False),
            ((1.0, -1.0), False), ((-2.0, 3.0), True), ((0.0, 0.0), False)]


def test_engine_counts_a_robot_step_out_of_range_when_either_wheel_is_out():
    from evbots.game.engine import play_games
    from evbots.worlds import load_world, random_placement

    nets = [constant_network(*c) for c, _ in COMMANDS]
    world = load_world("train3")
    red = np.repeat(np.arange(6), 6)
    green = np.tile(np.arange(6), 6)
    keep = red != green
    red, green = red[keep], green[keep]
    res = play_games(nets, world, random_placement(world, np.random.default_rng(0)), red,
                     green, 20, np.arange(red.size, dtype=np.uint64))
    out = np.array([o for _, o in COMMANDS], dtype=float)
    np.testing.assert_array_equal(res.out_of_range[:, 0], out[red])
    np.testing.assert_array_equal(res.out_of_range[:, 1], out[green])


def test_run_fitness_charges_m_for_every_game_of_a_team_with_one_wheel_out_of_range():
    from evbots.game.engine import play_games

    cfg = config_from_dict({"preset": "population2-sees", "population_size": 6, "max_steps": 30,
                            "seed": 8, "fitness": {"m": 0.6, "s": 0.3}})
    pop = initial_population(lambda i: constant_network(*COMMANDS[i][0]), 6)
    state = EvolutionState(generation=0, population=pop, elite=None, world=WorldState(),
                           next_id=6)
    rec = Recorder(play_games)
    record = step_run(cfg, 1, rec, ops=genome_ops_for(cfg), state=state)[0]
    out = [[float(o)] * 2 for _, o in COMMANDS]
    expected = hand_fitness(rec.calls[0], cfg.fitness, HALF_DIMENSION["train7"], oor=out)
    assert not record.mode2_fraction.any()  # constant commands never reach a goal
    np.testing.assert_allclose(record.fitness, expected, rtol=0, atol=1e-12)


# --- the training time limit (5.6) -------------------------------------------------------

@pytest.mark.parametrize("name", sorted(PRESETS))
def test_every_preset_trains_with_games_of_220_steps(name):
    cfg = preset(name)
    assert cfg.max_steps == 220
    rec = Recorder()
    step_run(small_config(name), 2, rec)
    # each generation plays its tournaments_per_generation tournaments (3 in the default)
    assert [c["max_steps"] for c in rec.calls] == [220] * 2 * cfg.tournaments_per_generation


def test_real_engine_training_draws_last_exactly_220_steps():
    from evbots.game.engine import play_games

    cfg = preset("population1-sees").model_copy(update={"population_size": 4})
    pop = initial_population(lambda i: constant_network(*COMMANDS[2 + i][0]), 4)
    state = EvolutionState(generation=0, population=pop, elite=None, world=WorldState(),
                           next_id=4)
    rec = Recorder(play_games)
    step_run(cfg, 1, rec, ops=genome_ops_for(cfg), state=state)
    res = rec.calls[0]["results"]
    assert res.winner.tolist() == [-1] * 8 and res.steps.tolist() == [220] * 8
