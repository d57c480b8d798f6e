// The study page: a study's conditions side by side (Fig 6.2-6.4 as tables and panels,
// Table 5.3's factor tests and the claims with their verdicts), the league table when
// the study has one, every seed's training curves, and a replay link (a deep link to the
// Replay page) for every evaluated best. Panels are drawn by draw.js (lineChart,
// barChart), as the run panels.
"use strict";

const SEED_COLOURS = ["#1565c0", "#2e7d32", "#c62828", "#6a1b9a", "#ef6c00", "#00838f",
                      "#5d4037", "#283593", "#9e9d24", "#ad1457"];

function cell(tr, text, cls) {
  const td = document.createElement("td"); td.textContent = text;
  if (cls) td.className = cls;
  tr.appendChild(td); return td;
}

function table(id, head, rows) {
  const t = document.getElementById(id);
  t.innerHTML = "";
  const h = document.createElement("tr");
  for (const x of head) { const th = document.createElement("th"); th.textContent = x; h.appendChild(th); }
  const thead = document.createElement("thead"); thead.appendChild(h); t.appendChild(thead);
  const body = document.createElement("tbody");
  for (const r of rows) { const tr = document.createElement("tr"); r(tr); body.appendChild(tr); }
  t.appendChild(body);
  t.classList.toggle("hidden", rows.length === 0);
}

const num = (v, d = 3) => (v === null || v === undefined ? "-" : Number(v).toFixed(d));
const mean = (xs) => (xs.length ? xs.reduce((a, b) => a + b, 0) / xs.length : null);
const ci = (c) => (c ? `[${num(c[0], 2)}, ${num(c[1], 2)}]` : "");

// The Replay page's URL for a game: it reproduces the game when opened.
function replayLink(red, green, world, seed = 0, steps = 400) {
  return "#replay?" + new URLSearchParams({ red, green, world, seed: String(seed), max_steps: String(steps) });
}

const Study = {
  current: null,

  async load(id) {
    Study.current = id;
    const v = await api(`/api/study?study=${encodeURIComponent(id)}`);
    if (id !== Study.current) return;
    document.getElementById("study-title").textContent = v.label;
    document.getElementById("study-error").textContent = v.error || "";
    const s = v.stats;
    const conds = s ? Object.entries(s.conditions) : [];
    const pairs = [];
    for (const [, c] of conds.slice(0, 1))
      for (const [w, byOpp] of Object.entries(c.worlds)) for (const o of Object.keys(byOpp)) pairs.push([w, o]);
    table("study-conditions",
      ["condition", "worlds", "opponents", "seeds", ...pairs.map(([w, o]) => `win share vs ${o} in ${w} (Fig 6.2-6.3)`)],
      conds.map(([name, c]) => (tr) => {
        cell(tr, name); cell(tr, c.factors.worlds); cell(tr, c.factors.opponents); cell(tr, String(c.seeds));
        for (const [w, o] of pairs) {
          const x = c.worlds[w][o];
          cell(tr, `${num(x.win_share_mean)} ${ci(x.ci95)}`);
        }
      }));
    table("study-tests", ["effect (Table 5.3)", "world", "opponent", "seeds", "difference", "p adjusted", "effect size d_z"],
      (s ? s.tests : []).map((t) => (tr) => {
        cell(tr, t.effect); cell(tr, t.world); cell(tr, t.opponent); cell(tr, String(t.n));
        cell(tr, num(t.difference)); cell(tr, num(t.p_adjusted)); cell(tr, num(t.effect_size, 2));
      }));
    table("study-claims", ["claim", "source", "answer", "verdict"],
      (s ? s.claims : []).map((c) => (tr) => {
        cell(tr, c.claim); cell(tr, c.source || ""); cell(tr, c.answer || "");
        cell(tr, c.verdict, "verdict verdict-" + String(c.verdict).split(" ")[0]);
      }));
    const f64 = s ? Object.entries(s.fig64) : [];
    table("study-fig64", ["condition (Fig 6.4)", "world", "earlier generation", "final best's wins", "earlier best's wins", "seeds"],
      f64.flatMap(([name, c]) => Object.entries(c.generations).map(([g, p]) => (tr) => {
        cell(tr, name); cell(tr, c.world); cell(tr, g);
        cell(tr, `${num(p.final_wins_mean, 1)} ${ci(p.ci95.final_wins)}`);
        cell(tr, `${num(p.earlier_wins_mean, 1)} ${ci(p.ci95.earlier_wins)}`); cell(tr, String(p.n));
      })));
    const lg = v.league;
    document.getElementById("study-league-title").classList.toggle("hidden", !lg);
    table("study-league", ["rank", "entrant", "controller", "rating (mu - 3 sigma)", "mu", "sigma", "games", "wins", "losses", "draws", "Bradley-Terry rank"],
      (lg ? lg.entrants : []).map((e) => (tr) => {
        cell(tr, String(e.rank)); cell(tr, e.name); cell(tr, e.spec); cell(tr, num(e.ordinal, 2));
        cell(tr, num(e.mu, 2)); cell(tr, num(e.sigma, 2));
        for (const k of ["games", "wins", "losses", "draws"]) cell(tr, String(e[k]));
        cell(tr, e.bt_rank === null ? "-" : String(e.bt_rank));
      }));
    Study.fig62(conds, pairs);
    Study.fig64(f64);
    Study.sweep(conds);
    Study.curves(v.seeds);
    table("study-bests", ["condition", "seed", "generation", "world", "opponent", "wins", "losses", "draws", "replay"],
      v.bests.map((b) => (tr) => {
        for (const k of ["condition", "seed", "generation", "world", "opponent", "wins", "losses", "draws"]) cell(tr, String(b[k]));
        const td = cell(tr, "");
        if (b.red) {
          const a = document.createElement("a"); a.textContent = "replay";
          a.href = replayLink(b.red, b.opponent, b.world); td.appendChild(a);
        }
      }));
  },

  // Fig 6.2: per world and opponent, each condition's final best's games as shares won,
  // lost (the opponent won) and drawn, mean over seeds, with the 95 % interval of the win
  // share and every seed's value.
  fig62(conds, pairs) {
    const box = document.getElementById("study-fig62");
    box.innerHTML = "";
    for (const [w, o] of pairs) {
      const cells = conds.map(([, c]) => c.worlds[w][o]);
      const share = (x, k) => x.per_seed.filter((p) => p.games > 0).map((p) => p[k] / p.games);
      const part = (name, k, colour, withCi) => ({
        name, colour,
        values: cells.map((x) => (k === "wins" ? x.win_share_mean : mean(share(x, k)))),
        ci: withCi ? cells.map((x) => x.ci95) : null,
        points: cells.map((x) => share(x, k)),
      });
      const c = document.createElement("canvas"); c.width = 440; c.height = 220;
      c.id = `study-fig62-${w}-${o}`; box.appendChild(c);
      barChart(c, `final best against ${o} in ${w} (Fig 6.2)`, conds.map(([name]) => name),
        [part("won", "wins", "#37474f", true), part(`${o} won`, "losses", "#b0bec5", false),
         part("drawn", "draws", "#ffffff", false)],
        { range: [0, 1], ylabel: "share of games", xlabel: "condition" });
    }
  },

  // Fig 6.4: per condition, the final best against the best of each earlier evaluated
  // generation in the hardest world: both sides' wins and the draws, mean over seeds,
  // with 95 % intervals and every seed's value. Conditions with no tournament yet are
  // left to the table.
  fig64(f64) {
    const box = document.getElementById("study-fig64-panels");
    box.innerHTML = "";
    for (const [name, c] of f64) {
      const gens = Object.entries(c.generations);
      if (!gens.some(([, p]) => p.n > 0)) continue;
      const games = gens[0][1].games;
      const part = (label, k, colour, ciKey) => ({
        name: label, colour,
        values: gens.map(([, p]) => p[k + "_mean"]),
        ci: ciKey ? gens.map(([, p]) => p.ci95[ciKey]) : null,
        points: gens.map(([, p]) => p.per_seed.map((x) => x[k])),
      });
      const cv = document.createElement("canvas"); cv.width = 440; cv.height = 220;
      cv.id = "study-fig64-" + name; box.appendChild(cv);
      barChart(cv, `${name}: final best (gen ${c.final_generation}) against earlier bests in ${c.world} (Fig 6.4)`,
        gens.map(([g]) => g),
        [part("earlier best won", "earlier_wins", "#37474f", "earlier_wins"),
         part("final best won", "final_wins", "#b0bec5", "final_wins"),
         part("drawn", "draws", "#ffffff", null)],
        { range: [0, games], ylabel: `games won (of ${games})`, xlabel: "earlier generation" });
    }
  },

  // Fig 6.3: per world and opponent, each condition's mean win share of the best of
  // every evaluated generation.
  sweep(conds) {
    const box = document.getElementById("study-sweep");
    box.innerHTML = "";
    if (!conds.length) return;
    const [, first] = conds[0];
    for (const [w, byOpp] of Object.entries(first.sweep)) for (const [o, points] of Object.entries(byOpp)) {
      const c = document.createElement("canvas"); c.width = 440; c.height = 220;
      c.id = `study-sweep-${w}-${o}`; box.appendChild(c);
      lineChart(c, `win share vs ${o} in ${w}, best of each evaluated generation (Fig 6.3)`,
        points.map((p) => p.generation),
        conds.map(([name, cd], k) => ({ name, values: cd.sweep[w][o].map((p) => p.win_share_mean),
                                        colour: SEED_COLOURS[k % SEED_COLOURS.length] })),
        { zero: true, ylabel: "wins / games" });
    }
  },

  // Per condition, one panel with every seed's rolling mean of wins.
  curves(seeds) {
    const box = document.getElementById("study-curves");
    box.innerHTML = "";
    for (const [cond, runs] of Object.entries(seeds)) {
      const c = document.createElement("canvas"); c.width = 440; c.height = 220;
      c.id = "study-curve-" + cond; box.appendChild(c);
      const ok = runs.filter((r) => !r.error);
      const longest = ok.reduce((a, r) => (r.generation.length > a.length ? r.generation : a), []);
      lineChart(c, `${cond}: wins per tournament, rolling mean, every seed`, longest,
        ok.map((r, k) => ({ name: "seed " + r.seed, values: r.wins_rolling, colour: SEED_COLOURS[k % SEED_COLOURS.length] })),
        { zero: true, ylabel: "games won" });
    }
  },

  init(studies) {
    const sel = document.getElementById("study-pick");
    fill(sel, studies.map((s) => ({ name: s.id, label: s.label })));
    document.getElementById("nav-study").classList.toggle("hidden", studies.length === 0);
    sel.onchange = () => Study.load(sel.value).catch(showError);
  },
};
