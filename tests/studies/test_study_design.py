"""Study designs: strict parsing, built-ins, the runs' configurations, design.toml."""

from __future__ import annotations

import pytest
from study_data import OLD_WRITER, tiny_design_dict

from evbots.studies.design import (
    DesignError,
    builtin_design,
    design_from_dict,
    design_toml,
    load_design,
    resolve_design,
)


def test_nelson2003_is_four_populations_ten_seeds_450_generations_swept_every_100():
    d = builtin_design("nelson2003")
    assert list(d.conditions) == ["population1", "population2", "population3", "population4"]
    assert d.seeds == list(range(1, 11)) and d.generations == 450
    assert d.eval_generations == [50, 150, 250, 350, 450]
    assert (d.pairs, d.best_tournaments, d.evaluation_max_steps) == (120, 30, 400)
    assert d.snapshot_interval == 50
    cfg = d.run_config("population2", 7)
    assert (cfg.seed, cfg.initial_population_seed, cfg.generations) == (7, 2009, 450)
    assert cfg.worlds == ["train7"] and cfg.opponents == "random" and not cfg.incremental
    # seed 1 of a condition is the preset itself (seed 1, initial population 2003)
    from evbots.evolution.config import preset

    assert d.run_config("population4", 1).model_dump() == preset("population4").model_dump()


def test_quick_builtin_is_small():
    d = builtin_design("quick")
    assert d.generations <= 10 and d.pairs <= 3
    assert d.run_config("population3", 2).population_size == 6


def test_seed_count_becomes_seeds_one_to_n_and_a_list_is_kept():
    assert design_from_dict(tiny_design_dict(seeds=3)).seeds == [1, 2, 3]
    assert design_from_dict(tiny_design_dict(seeds=[5, 9])).seeds == [5, 9]


def test_chunks_end_at_multiples_and_at_every_evaluated_generation():
    d = design_from_dict(tiny_design_dict(generations=10, evaluate_generations=[3, 7],
                                          chunk_generations=4))
    assert d.eval_generations == [3, 7, 10]
    assert d.chunk_ends() == [3, 4, 7, 8, 10]
    assert d.snapshot_interval == 1


@pytest.mark.parametrize("over, needle", [
    ({"sedes": 3}, "sedes: unknown key"),
    ({"pairs": 0}, "pairs:"),
    ({"evaluate_generations": [99]}, "evaluate_generations: 99 is outside"),
    ({"conditions": {"a": {"preset": "population9"}}}, "conditions.a: preset"),
    ({"conditions": {"a": {"preset": "population1", "mutaton": {}}}}, "mutaton: unknown key"),
    ({"conditions": {"a": {"preset": "population1", "seed": 4}}}, "conditions.a.seed: set by"),
    ({"conditions": {}}, "conditions:"),
    ({"seeds": [1, 1]}, "distinct"),
])
def test_bad_design_is_one_line_naming_the_field(over, needle):
    with pytest.raises(DesignError) as exc:
        design_from_dict(tiny_design_dict(**over), source="d.toml")
    msg = str(exc.value)
    assert msg.startswith("d.toml: ") and needle in msg and "\n" not in msg


def test_unknown_opponent_names_are_not_rejected_when_parsing():
    assert design_from_dict(tiny_design_dict(opponents=["kb-table", "kb"])).opponents[0] \
        == "kb-table"


def test_design_toml_reads_back_to_the_same_design(tmp_path):
    for d in (builtin_design("nelson2003"), design_from_dict(tiny_design_dict(
            conditions={"x-1": {"preset": "population4",
                                "mutation": {"new_type_p": [0.5, 0.2, 0.2, 0.1]},
                                "fitness": {"alpha": 0.02}}}))):
        path = tmp_path / "design.toml"
        path.write_text(design_toml(d))
        assert load_design(path) == d


def _tricky():
    return design_from_dict(tiny_design_dict(
        name='say "hi"\\ there',
        conditions={"x-1": {"preset": "population4",
                            "mutation": {"new_type_p": [0.5, 0.2, 0.2, 0.1]},
                            "fitness": {"alpha": 0.02}},
                    "plain": {"preset": "population1", "worlds": ["train1", "train2"],
                              "incremental": True}},
        common={"population_size": 4, "network": {"n_internal": 4}}))


def test_design_toml_is_tomli_w_output_under_a_comment_and_reads_back_equal(tmp_path):
    import tomllib

    import tomli_w

    d = _tricky()
    text = design_toml(d)
    head, body = text.split("\n", 1)
    assert head.startswith("# ") and tomllib.loads(body) == tomllib.loads(
        tomli_w.dumps(d.model_dump(mode="json")))
    path = tmp_path / "design.toml"
    path.write_text(text)
    assert load_design(path) == d


@pytest.mark.parametrize("name, design", [
    ("old_writer_quick.toml", lambda: builtin_design("quick")),
    ("old_writer_tiny.toml", lambda: design_from_dict(tiny_design_dict())),
    ("old_writer_tricky.toml", _tricky),
    ("old_writer_nelson2003_5seeds.toml", lambda: builtin_design(
        "nelson2003", seeds=5, evaluate_generations=[50, 250, 450]).model_copy(
            update={"name": "nelson2003-5seeds"})),
])
def test_design_files_of_the_old_hand_written_writer_still_load_equal(name, design,
                                                                      tmp_path):
    old = load_design(OLD_WRITER / name)
    assert old == design()
    # and rewritten by tomli-w they load equal again
    path = tmp_path / "design.toml"
    path.write_text(design_toml(old))
    assert load_design(path) == old


def test_resolve_design_names_builtins_and_files(tmp_path):
    assert resolve_design("quick").name == "quick"
    with pytest.raises(DesignError, match="no such design file"):
        resolve_design(str(tmp_path / "nope.toml"))
    bad = tmp_path / "bad.toml"
    bad.write_text("seeds = [")
    with pytest.raises(DesignError, match="bad.toml: syntax error"):
        resolve_design(str(bad))
