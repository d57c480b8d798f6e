"""pyproject.toml gives compatible ranges, constraints.txt the exact tested versions inside
them (README, "Dependencies"; tools/constraints.py)."""

import importlib.util
from pathlib import Path

from packaging.requirements import Requirement
from packaging.utils import canonicalize_name

ROOT = Path(__file__).resolve().parent.parent
_spec = importlib.util.spec_from_file_location("constraints_tool", ROOT / "tools/constraints.py")
constraints_tool = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(constraints_tool)


def _requirements() -> list[Requirement]:
    return constraints_tool.project_requirements(ROOT / "pyproject.toml")


def _pins() -> dict[str, str]:
    return constraints_tool.parse((ROOT / "constraints.txt").read_text())


def test_no_dependency_is_pinned_exactly_in_pyproject():
    exact = [str(r) for r in _requirements() if any(s.operator == "==" for s in r.specifier)]
    assert exact == []


def test_every_dependency_has_a_floor():
    floorless = [str(r) for r in _requirements()
                 if not any(s.operator == ">=" for s in r.specifier)]
    assert floorless == []


def test_every_dependency_is_pinned_in_constraints_inside_its_range():
    pins = _pins()
    outside = [f"{r} (pinned {pins.get(canonicalize_name(r.name))})" for r in _requirements()
               if pins.get(canonicalize_name(r.name)) not in r.specifier]
    assert outside == []


def test_floors_are_the_pinned_versions():
    pins = _pins()
    floors = {canonicalize_name(r.name): s.version
              for r in _requirements() for s in r.specifier if s.operator == ">="}
    assert {n: v for n, v in floors.items() if pins[n] != v} == {}


def test_check_names_a_missing_and_a_changed_pin():
    committed = {"numpy": "2.4.6", "scipy": "1.17.1"}
    installed = {"numpy": "2.5.0", "scipy": "1.17.1", "rich": "15.0.0"}
    assert constraints_tool.differences(committed, installed) == [
        "numpy: constraints.txt pins 2.4.6, installed 2.5.0",
        "rich: installed 15.0.0, not in constraints.txt",
    ]


def test_a_local_version_label_matches_its_public_pin():
    assert constraints_tool.differences({"torch": "2.13.0"}, {"torch": "2.13.0+cpu"}) == []
    assert constraints_tool.render({"torch": "2.13.0+cpu"}).endswith("torch==2.13.0\n")
