"""The top-level API (README, "Python API"): ``import evbots`` names the functions behind
the commands, each the very object of its home module, imported only when first used."""

import importlib
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

import evbots

ROOT = Path(__file__).resolve().parent.parent


@pytest.mark.parametrize("name", sorted(evbots._LAZY))
def test_each_api_name_is_the_object_of_its_home_module_and_documented(name):
    home = importlib.import_module(evbots._LAZY[name])
    assert getattr(evbots, name) is getattr(home, name)
    assert getattr(home, name).__module__ == home.__name__  # defined there, not re-exported
    assert (getattr(home, name).__doc__ or "").strip()
    assert f"``{name}``" in evbots.__doc__


def test_all_lists_every_api_name_and_dir_shows_them():
    assert set(evbots.__all__) == {"__version__", *evbots._LAZY}
    assert set(evbots._LAZY) <= set(dir(evbots))


def test_an_unknown_name_is_an_attribute_error():
    with pytest.raises(AttributeError, match="no attribute 'evolution_run'"):
        evbots.evolution_run  # noqa: B018


def test_import_evbots_loads_neither_numpy_nor_the_api_modules():
    code = ("import sys, evbots; print(sorted(m for m in sys.modules "
            "if m.split('.')[0] in ('numpy', 'numba', 'pydantic') or m.startswith('evbots.')))")
    env = {**os.environ, "PYTHONPATH": str(ROOT / "src")}
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         env=env, check=True).stdout
    assert out.strip() == "[]"


def _readme_scripts() -> list[str]:
    text = (ROOT / "README.md").read_text()
    api = text.split("## Python API", 1)[1].split("\n## ", 1)[0]
    return re.findall(r"```python\n(.*?)```", api, re.S)


#: (the README's text, what the test runs instead): tiny sizes, same calls.
TINY = [
    ('{"generations": 50}',
     '{"generations": 2, "population_size": 4, "max_steps": 20, "worlds": ["train1"]}'),
    ('best_of_run("run")', 'best_of_run("run", tournaments=1, max_steps=20)'),
    ('against="kb",', 'against="kb", worlds=["test3"], pairs=1, max_steps=20,'),
    ("games=1000", "games=2, worlds=['test3'], max_steps=20"),
]


def _tiny(script: str) -> str:
    for readme, tiny in TINY:
        script = script.replace(readme, tiny)
    return script


def test_the_readme_names_the_sizes_the_test_shrinks():
    text = "".join(_readme_scripts())
    assert [readme for readme, _ in TINY if readme not in text] == []


def test_the_readme_scripts_run_with_tiny_sizes(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    evolve_script, league_script = _readme_scripts()
    exec(compile(_tiny(evolve_script), "README.md", "exec"), {})
    gen, index, wins = capsys.readouterr().out.splitlines()[-1].split()
    assert (int(gen), 0 <= int(index) < 4, 0 <= int(wins) <= 2) == (2, True, True)
    assert {"config.json", "run.sqlite"} <= {p.name for p in (tmp_path / "run").iterdir()}
    exec(compile(_tiny(league_script), "README.md", "exec"), {})
    entrants = capsys.readouterr().out.splitlines()[-1]
    assert all(name in entrants for name in ("'kb'", "'random'", "'run-best'"))
