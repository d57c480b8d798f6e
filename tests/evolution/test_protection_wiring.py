"""Activity-based protection as the run uses it (``mutation.protect_inactive``, 7.3.4):
the run plays its tournaments with activity records, finds each individual's inactive
neurons over its games, protects exactly the children of mode-2 parents, and those children
keep every weight, connection, bias and delay of their parent's inactive neurons; the
diagnostics are recorded, and resume stays exact."""

from __future__ import annotations

import sqlite3

import numpy as np
import pytest
from wiring_fakes import Recorder

from evbots.evolution.config import config_from_dict
from evbots.evolution.run import Evolution, evolve, genome_ops_for, resume
from evbots.game.engine import play_games


def config(protect: bool = True, **changes):
    data = {"preset": "population4-bounded", "population_size": 12, "max_steps": 120, "seed": 3,
            "network": {"n_internal": 10},
            "mutation": {"protect_inactive": protect, "activity_threshold": 0.01}}
    data.update(changes)
    return config_from_dict(data, "protection test")


class Spy:
    """The run's genome operations, keeping every mutate call."""

    def __init__(self, ops):
        self.ops = ops
        self.calls: list[dict] = []

    def __getattr__(self, name):
        return getattr(self.ops, name)

    def mutate(self, genome, rng, generation, inactive=None):
        kw = {} if inactive is None else {"inactive": inactive}
        child, counts = self.ops.mutate(genome, rng, generation, **kw)
        self.calls.append({"parent": genome, "inactive": inactive, "child": child,
                           "generation": generation, "counts": counts})
        return child, counts


def steps(cfg, generations):
    spy, play = Spy(genome_ops_for(cfg)), Recorder(play_games)
    evo = Evolution(cfg, spy, Evolution.initial_state(cfg, spy))
    records = [evo.step(play) for _ in range(generations)]
    return records, spy.calls, play.calls


def independent_inactive(calls, net_index, n, threshold):
    """The individual's inactive neurons from the recorded games' activity, by loops."""
    lo, hi = np.full(n, np.inf), np.full(n, -np.inf)
    for call in calls:
        res = call["results"]
        for g in range(res.n_games):
            for team, who in ((0, call["red"][g]), (1, call["green"][g])):
                if who == net_index:
                    lo = np.minimum(lo, res.activity_min[g, team, :n])
                    hi = np.maximum(hi, res.activity_max[g, team, :n])
    return ~(hi - lo > threshold)


def kept_unchanged(parent, child, inactive, generation):
    """Whether ``child`` keeps everything of ``parent`` that touches an inactive neuron
    (some mapping of the parent's neurons into the child's, if one was removed)."""
    n = parent.n_neurons
    if child.n_neurons == n + 1:
        (new,) = np.flatnonzero(child.birth == generation)
        maps = [np.r_[np.arange(new), np.arange(new + 1, n + 1)]]
    elif child.n_neurons == n:
        maps = [np.arange(n)]
    else:  # a removal: of an active neuron, somewhere
        maps = [np.r_[np.arange(r), -1, np.arange(r, n - 1)] for r in range(parent.n_inputs, n)
                if not inactive[r]]
    for m in maps:
        ok = True
        for i in np.flatnonzero(inactive):
            if m[i] < 0:
                ok = False
                break
            live = m >= 0
            cols = np.r_[m[live], child.n_neurons]
            p_cols = np.r_[np.flatnonzero(live), n]
            ok &= np.array_equal(parent.mask[i, p_cols], child.mask[m[i], cols])
            ok &= np.array_equal(parent.weights[i, p_cols], child.weights[m[i], cols])
            ok &= np.array_equal(parent.mask[live, i], child.mask[m[live], m[i]])
            ok &= np.array_equal(parent.weights[live, i], child.weights[m[live], m[i]])
            ok &= parent.delays[i] == child.delays[m[i]]
        if ok:
            return True
    return False


@pytest.fixture(scope="module")
def protected_run():
    cfg = config()
    return cfg, *steps(cfg, 6)


def test_the_run_protects_exactly_the_children_of_mode_2_parents(protected_run):
    cfg, records, calls, games = protected_run
    sizes = cfg.population_size // 2
    assert len(calls) == sizes * len(records)
    n_protected = 0
    for r in records:
        mine = calls[r.generation * sizes:(r.generation + 1) * sizes]
        mine_games = games[r.generation:r.generation + 1]  # one tournament a generation
        for k, call in enumerate(mine):
            i = int(r.order[k])
            assert call["parent"] is r.population.genomes[i]
            if r.mode2_fraction[i] > 0:
                n_protected += 1
                expect = independent_inactive(mine_games, i, call["parent"].n_neurons,
                                              cfg.mutation.activity_threshold)
                assert np.array_equal(call["inactive"], expect)
            else:
                assert call["inactive"] is None
        assert r.protected_children == sum(r.mode2_fraction[r.order[:sizes]] > 0)
    assert n_protected >= 2


def test_a_mode_2_parents_child_keeps_everything_of_its_inactive_neurons(protected_run):
    cfg, records, calls, _ = protected_run
    discarded = 0
    for call in calls:
        if call["inactive"] is None:
            continue
        assert call["inactive"].any()
        assert kept_unchanged(call["parent"], call["child"], call["inactive"],
                              call["generation"])
        discarded += call["counts"]["discarded_weights"]
    assert discarded > 0
    # the children are the run's: they make up the next population's offspring block
    sizes = cfg.population_size // 2
    for r, nxt in zip(records, records[1:], strict=False):
        block = nxt.population.genomes[sizes - 1: 2 * sizes - 1]
        made = [c["child"] for c in calls[r.generation * sizes:(r.generation + 1) * sizes]]
        assert all(a is b for a, b in zip(block, made, strict=True))


def test_without_protection_the_same_parents_children_do_change_their_inactive_neurons(
        protected_run):
    cfg, _, calls, _ = protected_run
    ops = genome_ops_for(config(protect=False))
    changed = 0
    for call in calls:
        if call["inactive"] is not None:
            free, _ = ops.mutate(call["parent"], np.random.default_rng(0), call["generation"])
            changed += not kept_unchanged(call["parent"], free, call["inactive"],
                                          call["generation"])
    assert changed > 0


def test_the_run_records_the_discarded_share_and_the_inactive_share(protected_run):
    cfg, records, calls, _ = protected_run
    sizes = cfg.population_size // 2
    for r in records:
        mine = calls[r.generation * sizes:(r.generation + 1) * sizes]
        made = sum(v for c in mine for k, v in c["counts"].items()
                   if not k.startswith("discarded"))
        gone = sum(v for c in mine for k, v in c["counts"].items() if k.startswith("discarded"))
        assert r.discarded_share == pytest.approx(gone / (made + gone))
        assert sum(r.mutations.values()) == made  # the mutation counts are what was made
        shares = [c["inactive"].mean() for c in mine if c["inactive"] is not None]
        assert r.inactive_share == (pytest.approx(np.mean(shares)) if shares else None)
        row = r.row()
        assert row["discarded_share"] == r.discarded_share
        assert row["protected_children"] == r.protected_children


def test_without_protection_the_diagnostics_are_empty_and_no_activity_is_asked_for():
    cfg = config(protect=False)
    records, calls, _ = steps(cfg, 1)
    assert records[0].protected_children is None and records[0].discarded_share is None
    assert all(c["inactive"] is None for c in calls)
    evo = Evolution(cfg, genome_ops_for(cfg),
                    Evolution.initial_state(cfg, genome_ops_for(cfg)))
    assert not any(b.record_activity for b in evo.ask())


def test_protection_with_an_engine_without_activity_records_is_a_clear_error():
    from wiring_fakes import scripted_play

    from evbots.game.types import GameResultsError

    cfg = config()
    evo = Evolution(cfg, genome_ops_for(cfg), Evolution.initial_state(cfg, genome_ops_for(cfg)))
    with pytest.raises(TypeError):  # the fake engine takes no activity keyword
        evo.step(scripted_play)

    def no_records(*args, activity=False, **kw):
        return scripted_play(*args, **kw)

    with pytest.raises(GameResultsError, match="no neuron activity records"):
        evo.step(no_records)


def rows(run_dir):
    con = sqlite3.connect(run_dir / "run.sqlite")
    cols = [r[1] for r in con.execute("PRAGMA table_info(generations)") if r[1] != "seconds"]
    out = (con.execute(f"SELECT {', '.join(cols)} FROM generations ORDER BY generation")
           .fetchall(), con.execute("SELECT * FROM individuals").fetchall(),
           con.execute("SELECT * FROM best_genomes").fetchall())
    con.close()
    return cols, out


def test_a_protected_run_resumes_exactly_and_round_trips_its_config(tmp_path):
    from evbots.evolution.run_dir import load_run_config

    cfg = config(mutation={"protect_inactive": True, "activity_threshold": 0.02})
    evolve(cfg, tmp_path / "whole", play_games, 4, quiet=True)
    evolve(cfg, tmp_path / "split", play_games, 2, quiet=True)
    saved = load_run_config(tmp_path / "split").mutation
    assert saved.protect_inactive is True and saved.activity_threshold == 0.02
    resume(tmp_path / "split", play_games, 4, quiet=True)
    cols, whole = rows(tmp_path / "whole")
    assert whole == rows(tmp_path / "split")[1]
    assert (tmp_path / "whole" / "checkpoint.bin").read_bytes() == \
        (tmp_path / "split" / "checkpoint.bin").read_bytes()
    share = [dict(zip(cols, r, strict=True))["inactive_share"] for r in whole[0]]
    assert any(s is not None for s in share)
