"""Typed strict configuration and the presets of Table 5.3."""

from __future__ import annotations

import json

import pytest
from pydantic import BaseModel

from evbots.evolution.config import (
    PRESETS,
    ConfigError,
    EvolutionConfig,
    config_from_dict,
    load_config,
    preset,
)
from evbots.worlds import TRAINING_SEQUENCE, load_world

TABLE_5_3 = {
    "population1": (["train7"], False, "constant"),
    "population2": (["train7"], False, "random"),
    "population3": (list(TRAINING_SEQUENCE), True, "constant"),
    "population4": (list(TRAINING_SEQUENCE), True, "random"),
}


#: Each preset reading: (output unit, what s multiplies, training starts, task,
#: tournaments a generation).
READINGS = {"": ("bounded", "blocked_share", "goal_unseen", "ctf-stall", 3),
            "-sees": ("bounded", "blocked_share", "goal_unseen", "ctf", 1),
            "-bounded": ("bounded", "immobilised", "uniform", "ctf", 1),
            "-nelson2003": ("linear", "immobilised", "uniform", "ctf", 1)}


def _read(c):
    return (c.network.output_unit, c.fitness.stuck, c.placement, c.task,
            c.tournaments_per_generation)


def test_the_registry_holds_the_four_conditions_in_four_readings():
    assert sorted(PRESETS) == sorted(f"{k}{r}" for k in TABLE_5_3 for r in READINGS)


def _reading(name):
    return "-" + name.split("-", 1)[1] if "-" in name else ""


@pytest.mark.parametrize("name", sorted(PRESETS))
def test_every_preset_matches_table_5_3_and_table_5_2(name):
    c = preset(name)
    assert c.name == name
    assert (c.worlds, c.incremental, c.opponents) == TABLE_5_3[name.split("-")[0]]
    assert _read(c) == READINGS[_reading(name)]
    assert (c.population_size, c.max_steps, c.generations) == (40, 220, 450)
    assert (c.threshold, c.rolling_window, c.min_stay) == (18.0, 5, 5)
    assert c.mutation.weight_p == 0.25 and c.mutation.neuron_p == 0.7
    assert c.network.n_internal == 60 and c.snapshot_interval <= 50
    for w in c.worlds:
        load_world(w)


@pytest.mark.parametrize("name", sorted(PRESETS))
def test_every_preset_round_trips_through_its_saved_json(name, tmp_path):
    c = preset(name)
    path = tmp_path / "config.json"
    path.write_text(json.dumps(c.to_json()))
    assert load_config(path) == c


def test_the_presets_readings_differ_from_each_other_in_their_named_fields_only():
    default, sees, bounded = (preset("population4"), preset("population4-sees"),
                              preset("population4-bounded"))
    # the field defaults are the sees design's: a config naming no preset keeps its meaning
    assert _read(EvolutionConfig()) == READINGS["-sees"]
    assert default.model_copy(update={"name": sees.name, "task": "ctf",
                                      "tournaments_per_generation": 1}) == sees
    assert sees.model_copy(update={"name": bounded.name, "placement": "uniform",
                                   "fitness": bounded.fitness}) == bounded


def test_a_saved_config_without_the_later_fields_means_the_values_it_was_made_with(tmp_path):
    # a config.json written before network.output_unit, fitness.stuck and placement existed
    data = preset("population4-sees").to_json()
    del data["network"]["output_unit"], data["fitness"]["stuck"], data["placement"]
    path = tmp_path / "config.json"
    path.write_text(json.dumps(data))
    old = load_config(path, legacy=True)
    assert _read(old) == READINGS["-nelson2003"]
    assert load_config(path) == preset("population4-sees")  # not a saved run: the defaults


def test_all_presets_share_one_initial_population_seed():
    assert len({preset(n).initial_population_seed for n in PRESETS}) == 1


def _all_fields(model: type[BaseModel], prefix=""):
    for name, f in model.model_fields.items():
        yield prefix + name, f
        ann = f.annotation
        if isinstance(ann, type) and issubclass(ann, BaseModel):
            yield from _all_fields(ann, prefix + name + ".")


def test_every_field_has_a_description():
    missing = [n for n, f in _all_fields(EvolutionConfig) if not f.description]
    assert missing == []


def test_toml_file_with_preset_and_overrides(tmp_path):
    path = tmp_path / "run.toml"
    path.write_text('preset = "population1"\ngenerations = 150\n[fitness]\ns = 0.5\n')
    c = load_config(path)
    assert (c.name, c.worlds, c.generations, c.fitness.s, c.fitness.m) == \
        ("population1", ["train7"], 150, 0.5, 1.0)


@pytest.mark.parametrize(("text", "field"), [
    ('generations = 10\ncolour = "red"\n', "colour: unknown key"),
    ("[fitness]\nbeta = 2.0\n", "fitness.beta: unknown key"),
    ('generations = "many"\n', "generations"),
    ("population_size = 2\n", "population_size"),
    ('opponents = "swiss"\n', "opponents"),
    ("snapshot_interval = 100\n", "snapshot_interval"),
    ("[mutation]\nnew_type_p = [0.5, 0.5, 0.5, 0.5]\n", "mutation"),
    ('[simulation]\nmotion_model = "teleport"\n', "simulation.motion_model"),
    ("worlds = []\n", "worlds"),
])
def test_bad_toml_files_name_the_file_and_the_field(tmp_path, text, field):
    path = tmp_path / "bad.toml"
    path.write_text(text)
    with pytest.raises(ConfigError) as err:
        load_config(path)
    msg = str(err.value)
    assert msg.startswith(str(path) + ":") and field in msg and "\n" not in msg


def test_bad_json_value_names_the_file_and_field(tmp_path):
    path = tmp_path / "bad.json"
    path.write_text(json.dumps({"max_steps": -5}))
    with pytest.raises(ConfigError, match=r"bad\.json: max_steps"):
        load_config(path)


@pytest.mark.parametrize(("name", "text", "match"), [
    ("x.toml", "generations = ", "syntax error"),
    ("x.json", "{", "syntax error"),
    ("x.yaml", "a: 1", "unknown config format"),
    ("x.toml", 'preset = "population9"', "unknown preset"),
])
def test_unreadable_files_are_config_errors(tmp_path, name, text, match):
    path = tmp_path / name
    path.write_text(text)
    with pytest.raises(ConfigError, match=match):
        load_config(path)


def test_missing_file_is_a_config_error(tmp_path):
    with pytest.raises(ConfigError, match="cannot read"):
        load_config(tmp_path / "nope.toml")


def test_unknown_preset_name():
    with pytest.raises(ConfigError, match="population1, population2"):
        preset("population5")


def test_config_is_frozen():
    c = preset("population4")
    with pytest.raises(ValueError):
        c.seed = 3  # type: ignore[misc]


def test_base_preset_argument_is_overridden_by_the_files_own_preset():
    c = config_from_dict({"preset": "population2"}, base="population3")
    assert c.name == "population2"
    assert config_from_dict({}, base="population3").name == "population3"
