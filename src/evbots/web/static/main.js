// Tabs, the shared fetch helper, the controller and world selects, the results table.
"use strict";

function setStatus(text) { document.getElementById("status").textContent = text; }
function showError(e) { setStatus(String(e.message || e)); }

// The per-launch write token: from the URL `evbots serve` printed (/?token=...), kept for
// this tab in sessionStorage and dropped from the address bar; sent with every write.
const TOKEN = (() => {
  const q = new URLSearchParams(location.search), t = q.get("token");
  if (t) {
    sessionStorage.setItem("evbots-token", t);
    q.delete("token");
    history.replaceState(null, "", location.pathname + (q.toString() ? "?" + q : "") + location.hash);
  }
  return t || sessionStorage.getItem("evbots-token") || "";
})();

async function api(url, init) {
  init = init || {};
  if (init.method && init.method !== "GET") {
    init.headers = Object.assign({ "Content-Type": "application/json", "X-Evbots-Token": TOKEN }, init.headers || {});
  }
  const r = await fetch(url, init);
  const body = await r.json().catch(() => ({ error: `HTTP ${r.status}` }));
  if (!r.ok) throw new Error(body.error || `HTTP ${r.status}`);
  return body;
}

const Results = {
  async load() {
    const d = await api("/api/human/results");
    const body = document.querySelector("#results-table tbody");
    body.innerHTML = "";
    const pct = (ci) => `${(100 * ci[0]).toFixed(0)}-${(100 * ci[1]).toFixed(0)} %`;
    for (const r of d.rows) {
      const tr = document.createElement("tr");
      tr.innerHTML = `<td></td><td>${r.games}</td><td>${r.wins}</td><td>${r.losses}</td>` +
        `<td>${r.draws}</td><td>${(100 * r.wins / r.games).toFixed(0)} % (${pct(r.wins_ci95)})</td>` +
        `<td>${(100 * r.losses / r.games).toFixed(0)} % (${pct(r.losses_ci95)})</td>`;
      tr.firstChild.textContent = r.opponent;
      body.appendChild(tr);
    }
    document.getElementById("results-file").textContent = "kept in " + d.file;
  },
};

function fill(select, options, value) {
  select.innerHTML = "";
  for (const o of options) {
    const opt = document.createElement("option");
    opt.value = o.name; opt.textContent = o.label; select.appendChild(opt);
  }
  if (value !== undefined && options.some((o) => o.name === value)) select.value = value;
}

function showTab(name) {
  document.querySelector(`nav button[data-tab=${name}]`).click();
}

// A deep link: #replay?red=...&green=...&world=...&seed=...&max_steps=... opens the
// Replay page and plays that game (the page writes it into the address bar as it plays).
function openLink(hash) {
  if (!hash.startsWith("#replay?")) return;
  showTab("replay");
  Replay.fromLink(new URLSearchParams(hash.slice("#replay?".length))).catch(showError);
}

function firstRunOf(ctrls) {
  const run = ctrls.find((c) => c.name.startsWith("run:"));
  return run ? run.name : "kb";
}

function fillReplay(ctrls) {
  fill(document.getElementById("replay-red"), ctrls, firstRunOf(ctrls));
  fill(document.getElementById("replay-green"), ctrls, "kb");
}

function fillPlay(ctrls) {
  fill(document.getElementById("play-mate"), ctrls, "kb");
  fill(document.getElementById("play-opp"), ctrls, firstRunOf(ctrls));
}

async function controllersOf(task) {
  return (await api("/api/sources?" + new URLSearchParams({ task }))).controllers;
}

async function init() {
  let src = { studies: [] };
  document.querySelectorAll("nav button").forEach((b) => b.onclick = () => {
    document.querySelectorAll("nav button").forEach((x) => x.classList.toggle("active", x === b));
    document.querySelectorAll(".tab").forEach((s) => s.classList.toggle("hidden", s.id !== "tab-" + b.dataset.tab));
    if (b.dataset.tab !== "play") Play.pause("tab").catch(showError);
    if (b.dataset.tab === "results") Results.load().catch(showError);
    if (b.dataset.tab === "study" && Study.current === null && src.studies.length)
      Study.load(document.getElementById("study-pick").value).catch(showError);
  });
  Replay.init(); Play.init();
  src = await Runs.list();
  Study.init(src.studies);
  fillReplay(src.controllers);
  fillPlay(src.controllers);
  // The task of a game (docs/tasks.md): each form's controllers are the task's.
  const tasks = (src.tasks || ["ctf"]).map((t) => ({ name: t, label: t }));
  document.querySelectorAll("select.tasks").forEach((s) => fill(s, tasks, "ctf"));
  document.getElementById("replay-task").onchange = (ev) =>
    controllersOf(ev.target.value).then(fillReplay).catch(showError);
  document.getElementById("play-task").onchange = (ev) =>
    controllersOf(ev.target.value).then(fillPlay).catch(showError);
  document.querySelectorAll("select.worlds").forEach((s) => fill(s, src.worlds.map((w) => ({ name: w, label: w })), "test3"));
  if (src.runs.length) Runs.open(src.runs[0].id).catch(showError);
  openLink(location.hash);
  window.addEventListener("hashchange", () => openLink(location.hash));
  setInterval(() => Runs.list().catch(showError), 5000);
}

init().catch(showError);
