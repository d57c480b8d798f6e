"""The package's imports go down its layers and never round in a circle
(docs/architecture.md; the graph and the layers are tools/import_graph.py)."""

import importlib.util
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
_spec = importlib.util.spec_from_file_location("import_graph", ROOT / "tools/import_graph.py")
ig = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(ig)

#: Imports allowed up the layers, each with its reason. Keep this short: the fix for an
#: upward import is to move what both sides need down to where it belongs.
ALLOWED_UPWARD: dict[tuple[str, str], str] = {}


@pytest.fixture(scope="module")
def graph() -> dict[str, set[str]]:
    return ig.import_graph()


def _lines(edges) -> str:
    return "\n".join(f"  {a} -> {b} (layer {ig.layer_of(a)} -> {ig.layer_of(b)})"
                     for a, b in edges)


def test_every_module_lies_in_a_declared_layer(graph):
    assert [m for m in sorted(graph) if ig.layer_of(m) is None] == []


def test_no_module_imports_one_of_a_higher_layer(graph):
    offending = [e for e in ig.upward(graph) if e not in ALLOWED_UPWARD]
    assert not offending, "imports up the layers:\n" + _lines(offending)


def test_every_allowed_upward_import_still_exists(graph):
    stale = [e for e in ALLOWED_UPWARD if e not in set(ig.upward(graph))]
    assert stale == []


def test_no_import_cycles(graph):
    found = ig.cycles(graph)
    assert not found, "import cycles:\n" + "\n".join("  " + " <-> ".join(c) for c in found)


def test_the_root_imports_nothing_and_its_lazy_names_name_modules_of_the_package(graph):
    api = ig.lazy_api()
    assert graph["evbots"] == set()
    assert {"evolve", "best_of_run", "evaluate"} <= set(api)
    assert [m for m in api.values() if m not in graph] == []


def test_lazy_names_are_read_from_the_table_and_are_not_edges(tmp_path):
    g = _package(tmp_path, {
        "__init__.py": '_LAZY: dict[str, str] = {"play": "evbots.game.engine"}\n',
        "game/__init__.py": "",
        "game/engine.py": "",
    })
    assert ig.lazy_api(tmp_path) == {"play": "evbots.game.engine"}
    assert g["evbots"] == set()


def test_the_diagram_in_docs_architecture_is_the_codes(graph):
    page = (ROOT / "docs" / "architecture.md").read_text()
    assert ig.embedded(page) == ig.diagram(graph), \
        "docs/architecture.md: regenerate the diagram with python tools/import_graph.py"


def test_the_diagram_draws_each_layer_and_no_arrow_implied_by_others(graph):
    text = ig.mermaid(graph)
    assert all(f'subgraph L{i}["{i}: {name}"]' in text
               for i, (name, _, _) in enumerate(ig.LAYERS))
    assert "    game --> simulation" in text and "    evolution --> game" in text
    assert "    evolution --> simulation" not in text  # implied: evolution -> game -> ...


def test_reduction_keeps_only_edges_no_longer_path_implies():
    edges = {("a", "b"), ("b", "c"), ("a", "c"), ("a", "d")}
    assert ig.reduced(edges) == {("a", "b"), ("b", "c"), ("a", "d")}


# ---------------------------------------------------------------- the graph builder itself


def _package(tmp_path: Path, files: dict[str, str]) -> dict[str, set[str]]:
    for name, text in files.items():
        path = tmp_path / "evbots" / name
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text)
    return ig.import_graph(tmp_path)


def test_function_local_and_type_checking_imports_are_edges(tmp_path):
    g = _package(tmp_path, {
        "__init__.py": "",
        "worlds/__init__.py": "",
        "worlds/a.py": "def f():\n    from evbots.game import engine\n",
        "worlds/b.py": "from typing import TYPE_CHECKING\nif TYPE_CHECKING:\n"
                       "    import evbots.game.engine\n",
        "game/__init__.py": "",
        "game/engine.py": "",
    })
    assert g["evbots.worlds.a"] == {"evbots.game.engine"}
    assert g["evbots.worlds.b"] == {"evbots.game.engine"}
    assert ig.upward(g) == [("evbots.worlds.a", "evbots.game.engine"),
                            ("evbots.worlds.b", "evbots.game.engine")]


def test_from_import_names_the_submodule_or_else_the_package(tmp_path):
    g = _package(tmp_path, {
        "__init__.py": "",
        "game/__init__.py": "X = 1\n",
        "game/engine.py": "",
        "game/stepper.py": "from evbots.game import engine, X\nfrom evbots.game.engine import Y\n",
    })
    assert g["evbots.game.stepper"] == {"evbots.game.engine", "evbots.game"}


def test_a_circle_of_three_modules_is_one_cycle(tmp_path):
    g = _package(tmp_path, {
        "__init__.py": "",
        "game/__init__.py": "",
        "game/a.py": "import evbots.game.b\n",
        "game/b.py": "def f():\n    import evbots.game.c\n",
        "game/c.py": "from evbots.game.a import thing\n",
        "game/d.py": "import evbots.game.a\n",
    })
    assert ig.cycles(g) == [["evbots.game.a", "evbots.game.b", "evbots.game.c"]]


def test_a_new_top_level_module_is_in_no_layer_until_placed():
    assert ig.layer_of("evbots.newthing") is None
    assert ig.layer_of("evbots") == 0
    assert ig.layer_of("evbots.simulation.params") < ig.layer_of("evbots.simulation.motion")
