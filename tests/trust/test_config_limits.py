"""Config values are bounded (issue 12): a run accepts only values its own files can be
read back with, and no infinity, huge integer or deep nesting gets through."""

from __future__ import annotations

import re

import pytest

from evbots import limits
from evbots.evolution.config import ConfigError, config_from_dict, load_config


@pytest.mark.parametrize("data, field", [
    ({"seed": 10**30}, "seed"),
    ({"population_size": 10**6}, "population_size"),
    ({"max_steps": 10**9}, "max_steps"),
    ({"tournaments_per_generation": 10**5}, "tournaments_per_generation"),
    ({"network": {"n_internal": 3950}}, "network.n_internal"),
    ({"network": {"n_internal": 3900}, "generations": 450}, "n_internal + generations"),
    ({"threshold": float("inf")}, "threshold"),
    ({"fitness": {"s": float("nan")}}, "fitness.s"),
])
def test_out_of_range_config_values_are_refused_naming_the_field(data, field):
    with pytest.raises(ConfigError, match=re.escape(field)):
        config_from_dict(data, base="population4")


def test_largest_accepted_network_fits_a_network_file():
    cfg = config_from_dict({"network": {"n_internal": 3400}, "generations": 450},
                           base="population4")
    assert (limits.NETWORK_INPUTS_AND_OUTPUTS + cfg.network.n_internal + cfg.generations
            <= limits.MAX_NEURONS)


@pytest.mark.parametrize("text, why", [
    ('{"seed": Infinity}', "seed"),
    ("[" * 100_000 + "]" * 100_000, "nested too deeply"),
    ('{"seed": ' + "9" * 5000 + "}", "digits"),
])
def test_hostile_json_config_files_are_one_line(tmp_path, text, why):
    path = tmp_path / "c.json"
    path.write_text(text)
    with pytest.raises(ConfigError, match=why):
        load_config(path)


def test_inf_in_toml_config_is_refused(tmp_path):
    path = tmp_path / "c.toml"
    path.write_text('preset = "population4"\nthreshold = inf\n')
    with pytest.raises(ConfigError, match="threshold: Input should be a finite number"):
        load_config(path)
