"""The study page (issue 26, defect 13): a study's conditions side by side from
``study.sqlite`` and its runs, the factor tests and claims with their verdicts, the
panels of Fig 6.2-6.4, every seed's curves and a replay for every evaluated best; read
without writing a byte."""

from __future__ import annotations

import json
import shutil

import pytest
from web_helpers import CHROMIUM, local_client, tree_digest

#: Win share of each condition's seeds: the four cells of Table 5.3.
SHARES = {
    "population1": [0.20, 0.25, 0.15],
    "population2": [0.10, 0.05, 0.20],
    "population3": [0.50, 0.55, 0.45],
    "population4": [0.60, 0.70, 0.55],
}


@pytest.fixture(scope="module")
def evaluated_study(tmp_path_factory, web_run):
    """Four conditions of three seeds (each a copy of the web run) evaluated at
    generations 1 and 2 against kb in test3, the final best against generation 1's in
    test3 (Fig 6.4), and a league of kb and idle."""
    from evbots.studies.design import design_from_dict, design_toml
    from evbots.studies.studydb import StudyDB

    out = tmp_path_factory.mktemp("web") / "study"
    design = design_from_dict(
        {
            "name": "four",
            "conditions": {p: {"preset": f"{p}-sees"} for p in SHARES},
            "seeds": 3,
            "generations": 2,
            "evaluate_generations": [1],
            "opponents": ["kb"],
            "worlds": ["test3"],
            "pairs": 10,
            "best_tournaments": 1,
        }
    )
    out.mkdir()
    (out / "design.toml").write_text(design_toml(design))
    with StudyDB(out / "study.sqlite", create=True) as db:
        for name, shares in SHARES.items():
            for seed, share in zip(design.seeds, shares, strict=True):
                shutil.copytree(web_run, out / "runs" / name / f"seed_{seed}")
                for g in (1, 2):
                    wins = round(20 * share * g / 2)
                    rec = {"wins": wins, "losses": 20 - wins, "draws": 0, "games": 20}
                    db.write_unit(
                        name,
                        seed,
                        {
                            "generation": g,
                            "best_index": 0,
                            "best_wins": 1,
                            "records": {"test3": {"kb": rec}},
                        },
                    )
                # Fig 6.4: the final best (generation 2) against generation 1's best
                final = round(20 * share)
                db.write_fig64(name, seed, {
                    "final_generation": 2, "generation": 1, "world": "test3",
                    "record": {"wins": final, "losses": 20 - final - 2, "draws": 2, "games": 20},
                })
    from evbots.league.entrants import add_entrant
    from evbots.league.play import play_league

    for name in ("kb", "idle"):
        add_entrant(out / "league", name, name)
    play_league(out / "league", games=4, worlds=["test1"], max_steps=20)
    return out


@pytest.fixture
def study_client(evaluated_study, demos):
    from evbots.web import create_app

    return local_client(create_app([evaluated_study], demos))


def test_the_study_page_has_every_condition_its_tests_and_claims(study_client):
    r = study_client.get("/api/study", params={"study": "0"})
    assert r.status_code == 200, r.text
    v = r.json()
    stats = v["stats"]
    assert list(stats["conditions"]) == list(SHARES)
    p4 = stats["conditions"]["population4"]["worlds"]["test3"]["kb"]
    assert [s["win_share"] for s in p4["per_seed"]] == pytest.approx([0.6, 0.7, 0.55])
    assert [t["effect"] for t in stats["tests"]] == [
        "incremental_vs_single_world",
        "random_vs_constant_opponent",
        "interaction",
    ]
    assert all("verdict" in c for c in stats["claims"])
    # every seed's curves, from its run
    assert sorted(v["seeds"]) == sorted(SHARES)
    curve = v["seeds"]["population1"][0]
    assert curve["generation"] == [0, 1, 2] and len(curve["wins_rolling"]) == 3
    # the study's league, when it has one
    league = v["league"]
    assert league["games"] == 4
    assert sorted(e["name"] for e in league["entrants"]) == ["idle", "kb"]


def test_every_evaluated_best_has_its_replay(study_client):
    bests = study_client.get("/api/study", params={"study": "0"}).json()["bests"]
    assert len(bests) == 4 * 3 * 2
    b = next(
        x
        for x in bests
        if x["condition"] == "population3" and x["seed"] == 2 and x["generation"] == 1
    )
    assert b["red"] == "run:0/population3/seed_2@1" and b["opponent"] == "kb"
    g = study_client.get(
        "/api/replay",
        params={"red": b["red"], "green": b["opponent"], "world": b["world"], "max_steps": 10},
    )
    assert g.status_code == 200 and g.json()["red"] == b["red"]


def test_reading_the_study_writes_nothing(evaluated_study, study_client):
    before = tree_digest(evaluated_study)
    for _ in range(2):
        assert study_client.get("/api/study", params={"study": "0"}).status_code == 200
    assert tree_digest(evaluated_study) == before


def test_an_unknown_study_is_404_and_a_study_without_a_design_says_why(
    study_client, tmp_path, web_run, demos
):
    from evbots.web import create_app

    r = study_client.get("/api/study", params={"study": "7"})
    assert r.status_code == 404 and r.json()["error"] == "no study '7'"
    bare = tmp_path / "bare"
    (bare / "runs" / "c").mkdir(parents=True)
    (bare / "design.toml").write_text("not = [valid")
    shutil.copytree(web_run, bare / "runs" / "c" / "seed_1")
    v = local_client(create_app([bare], demos)).get("/api/study", params={"study": "0"})
    assert v.status_code == 200
    body = v.json()
    assert body["stats"] is None and "\n" not in body["error"] and body["error"]
    assert body["league"] is None
    assert body["seeds"]["c"][0]["generation"] == [0, 1, 2]


def stats_of(pg):
    """The statistics the study page shows, as the page received them."""
    return pg.evaluate("api('/api/study?study=0').then((v) => v.stats)")


@pytest.mark.slow
@pytest.mark.skipif(not CHROMIUM.exists(), reason=f"browser tests need Chromium at {CHROMIUM}")
def test_the_study_page_shows_the_conditions_and_links_each_best_to_its_replay(
    browser, evaluated_study, demos
):
    from web_helpers import serving

    from evbots.web import create_app

    with serving(create_app([evaluated_study], demos)) as url:
        pg = browser.new_page(viewport={"width": 1400, "height": 900})
        errors: list[str] = []
        pg.on("pageerror", lambda e: errors.append(str(e)))
        pg.goto(url)
        pg.click("nav button[data-tab=study]")
        pg.wait_for_selector("#study-bests tbody tr")
        rows = pg.locator("#study-conditions tbody tr")
        assert rows.count() == 4
        assert pg.inner_text("#study-conditions tbody tr:nth-child(4) td") == "population4"
        assert pg.locator("#study-tests tbody tr").count() == 3
        assert pg.locator("#study-curves canvas").count() == 4
        sweep = "#study-sweep-test3-kb"
        assert json.loads(pg.get_attribute(sweep, "data-xticks")) == [1, 2]
        p4 = pg.evaluate(f"document.querySelector('{sweep}')._chart.series[3]")
        assert p4["name"] == "population4"
        assert p4["values"] == pytest.approx([(6 + 7 + 6) / 60, (12 + 14 + 11) / 60])
        # Fig 6.2: per world and opponent a panel of each condition's won / lost / drawn
        fig62 = "#study-fig62-test3-kb"
        assert pg.locator("#study-fig62 canvas").count() == 1
        assert json.loads(pg.get_attribute(fig62, "data-groups")) == list(SHARES)
        assert pg.get_attribute(fig62, "data-series") == "3"
        assert pg.get_attribute(fig62, "data-bars") == str(4 * 3)
        assert json.loads(pg.get_attribute(fig62, "data-yticks")) == [0, 0.2, 0.4, 0.6, 0.8, 1]
        won = pg.evaluate(f"document.querySelector('{fig62}')._chart.series[0]")
        assert [s["name"] for s in pg.evaluate(
            f"document.querySelector('{fig62}')._chart.series")] == ["won", "kb won", "drawn"]
        assert won["values"][3] == pytest.approx((12 + 14 + 11) / 60)
        assert won["points"][3] == pytest.approx([0.6, 0.7, 0.55])  # every seed
        assert won["ci"][3] == pytest.approx(
            stats_of(pg)["conditions"]["population4"]["worlds"]["test3"]["kb"]["ci95"])
        # Fig 6.4: per condition a panel of the earlier bests' and the final best's wins
        assert pg.locator("#study-fig64-panels canvas").count() == 4
        fig64 = "#study-fig64-population4"
        assert json.loads(pg.get_attribute(fig64, "data-groups")) == ["1"]
        assert pg.get_attribute(fig64, "data-series") == "3"
        assert json.loads(pg.get_attribute(fig64, "data-yticks")) == [0, 5, 10, 15, 20]
        final = pg.evaluate(f"document.querySelector('{fig64}')._chart.series[1]")
        assert final["name"] == "final best won"
        assert final["values"] == pytest.approx([(12 + 14 + 11) / 3])
        assert final["points"] == [[12, 14, 11]]
        pg.hover(fig64, position={"x": 200, "y": 120})
        assert pg.get_attribute(fig64, "data-hover").startswith("1: earlier best won 5.67 [")
        assert pg.locator("#study-bests tbody tr").count() == 24
        assert pg.locator("#study-league tbody tr").count() == 2
        link = pg.locator("#study-bests tbody tr a").first
        href = link.get_attribute("href")
        assert href.startswith("#replay?red=run%3A0%2Fpopulation1%2Fseed_1%401&green=kb")
        link.click()
        frame = "Number(document.getElementById('replay-canvas').dataset.frame)"
        pg.wait_for_function(f"{frame} >= 1", timeout=60000)
        assert pg.evaluate("Replay.game.red") == "run:0/population1/seed_1@1"
        assert pg.input_value("#replay-gen") == "1"
        # the deep link reproduces the game in a tab of its own
        other = browser.new_page()
        other.goto(url + "/" + href)
        other.wait_for_function("Replay.game !== null", timeout=60000)
        assert other.evaluate(
            "[Replay.game.red, Replay.game.green, Replay.game.steps]"
        ) == pg.evaluate("[Replay.game.red, Replay.game.green, Replay.game.steps]")
        other.close()
        pg.close()
        assert errors == []
