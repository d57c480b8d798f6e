"""The readings of Table 6.1 compared (docs/controllers.md, "Strength of both"): the
measurement's shape, its Markdown, and the measured table in the docs, which must hold
real values that meet the competent reading's criteria (at most 35 % self-play draws in
test3, coverage_100 at least 80 % of kb's)."""

from __future__ import annotations

import re
from pathlib import Path

from evbots.evaluation.strength import (
    READING_OPPONENTS,
    READINGS,
    readings_markdown,
    readings_strength,
)

DOC = Path(__file__).resolve().parents[2] / "docs" / "controllers.md"


def _row(games, wins, losses, draws, cover, homing, blocked):
    return {
        "games": games,
        "wins": wins,
        "losses": losses,
        "draws": draws,
        "coverage_100": cover,
        "homing_steps": homing,
        "blocked_share": blocked,
    }


def test_readings_strength_plays_every_reading_in_self_play_and_against_each_opponent() -> None:
    r = readings_strength(worlds=("test1",), pairs=1, max_steps=15)
    w = r["worlds"]["test1"]
    assert (r["pairs"], r["seed"], r["max_steps"]) == (1, 1, 15)
    assert list(w["self"]) == list(READINGS) == ["kb-table", "kb-table-literal", "kb"]
    for a in READINGS:
        assert set(w["against"][a]) == set(READING_OPPONENTS) - {a}
        for x in (w["self"][a], *w["against"][a].values()):
            assert x["games"] == 2 and x["wins"] + x["losses"] + x["draws"] == 2
            assert x["coverage_100"] >= 1.0 and 0.0 <= x["blocked_share"] <= 1.0


def test_readings_markdown_writes_the_self_play_and_head_to_head_tables() -> None:
    result = {
        "pairs": 120,
        "seed": 1,
        "max_steps": 400,
        "worlds": {
            "test3": {
                "self": {"kb-table": _row(240, 90, 98, 52, 57.0, 10.0, 0.082)},
                "against": {"kb-table": {"kb": _row(240, 76, 146, 18, 52.0, None, 0.1)}},
            }
        },
    }
    text = readings_markdown(result)
    assert "| `kb-table` | 52 of 240 (22 %) | 57.0 | 10.0 | 0.082 |" in text
    assert "| controller | vs `kb-table` | vs `kb-table-literal` | vs `kb` | vs `random` |" in text
    assert "| `kb-table` | - | - | 76-146-18 (52.0) | - |" in text
    assert "(120 positions of seed 1, colours swapped, 400 steps)" in text


def _self_play(world: str) -> dict[str, tuple[int, int, float]]:
    """The documented self-play rows of ``world``: name -> (draws, games, coverage_100)."""
    text = DOC.read_text()
    section = text.split(f"**`{world}`, self-play**", 1)[1].split("**", 1)[0]
    rows = re.findall(r"^\| `([a-z-]+)` \| (\d+) of (\d+) \(\d+ %\) \| ([\d.]+) \|", section, re.M)
    return {name: (int(d), int(g), float(c)) for name, d, g, c in rows}


def test_docs_strength_section_holds_measured_tables_not_a_placeholder() -> None:
    text = DOC.read_text()
    strength = text.split("### Strength of both", 1)[1].split("\n## ", 1)[0]
    assert "STRENGTH_TABLE" not in text and "TODO" not in strength
    for world in ("test3", "test2"):
        assert set(_self_play(world)) == set(READINGS)
        assert f"**`{world}`, head to head**" in strength


def test_documented_kb_table_meets_the_competent_reading_criteria_in_test3() -> None:
    rows = _self_play("test3")
    draws, games, cover = rows["kb-table"]
    assert games == 240 and draws / games <= 0.35
    assert cover >= 0.8 * rows["kb"][2]
    lit_draws, lit_games, _ = rows["kb-table-literal"]
    assert lit_games == 240 and lit_draws / lit_games > 0.5  # the reading it replaces
