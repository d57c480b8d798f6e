// The runs page: the list of runs and studies, and a run's training curves (Fig 5.2-5.5),
// polled every two seconds for new generations while the run evolves.
"use strict";

const Runs = {
  current: null, data: null, timer: null,

  async list() {
    const src = await api("/api/sources");
    const body = document.querySelector("#run-list tbody");
    body.innerHTML = "";
    for (const r of src.runs) {
      const tr = document.createElement("tr");
      tr.dataset.run = r.id;
      if (r.error) {  // a damaged run: listed with its one-line error, nothing to open
        tr.className = "damaged";
        tr.innerHTML = "<td></td><td colspan=\"3\"></td>";
        tr.firstChild.textContent = r.label + (r.task ? ` (task ${r.task})` : ""); tr.lastChild.textContent = r.error;
        body.appendChild(tr);
        continue;
      }
      const target = r.generations_target ? "/" + r.generations_target : "";
      const wins = r.wins_rolling === null ? "" : r.wins_rolling.toFixed(1);
      tr.innerHTML = `<td></td><td>${r.generations_done}${target}</td><td>${r.world || ""}</td><td>${wins}</td>`;
      tr.firstChild.textContent = r.label + (r.task ? ` (task ${r.task})` : "");
      tr.onclick = () => Runs.open(r.id);
      if (r.id === Runs.current) tr.classList.add("selected");
      body.appendChild(tr);
    }
    return src;
  },

  async open(id) {
    Runs.current = id; Runs.data = null;
    document.querySelectorAll("#run-list tr").forEach((tr) => tr.classList.toggle("selected", tr.dataset.run === id));
    document.getElementById("panels").innerHTML = "";
    document.getElementById("panels-folded").textContent = "";
    await Runs.poll();
    clearInterval(Runs.timer);
    Runs.timer = setInterval(Runs.poll, 2000);
  },

  async poll() {
    const id = Runs.current;
    if (id === null) return;
    const since = Runs.data ? Runs.data.columns.generation.slice(-1)[0] ?? -1 : -1;
    const d = await api(`/api/runs/curves?run=${encodeURIComponent(id)}&since=${since}`);
    if (id !== Runs.current) return;
    if (!Runs.data) Runs.data = d;
    else if (d.columns.generation.length) {
      for (const k of Object.keys(d.columns)) Runs.data.columns[k] = (Runs.data.columns[k] || []).concat(d.columns[k]);
      Runs.data.diagnostics = d.diagnostics;
    } else return;
    Runs.draw();
  },

  panel(name) {
    let c = document.getElementById("panel-" + name);
    if (!c) {
      c = document.createElement("canvas"); c.id = "panel-" + name; c.width = 440; c.height = 220;
      document.getElementById("panels").appendChild(c);
    }
    return c;
  },

  // Whether a column holds nothing to plot: "never recorded" (no value at all) or
  // "constant at V" (one value over three or more generations); null otherwise.
  flat(values) {
    const seen = values.filter((v) => v !== null && v !== undefined && isFinite(v));
    if (!seen.length) return "never recorded";
    if (values.length >= 3 && seen.length === values.length && seen.every((v) => v === seen[0]))
      return `constant at ${+Number(seen[0]).toPrecision(4)}`;
    return null;
  },

  // One panel, unless every series of it is flat: then a line of the folded list instead
  // (The standard panels of Fig 5.2-5.5 are always drawn; `foldable` is for diagnostics.)
  chart(id, title, x, series, opts, folded, foldable) {
    const why = series.map((s) => Runs.flat(s.values));
    if (foldable && !document.getElementById("panel-" + id) && why.every((w) => w !== null)) {
      const same = why.every((w) => w === why[0]);
      folded.push(same ? `${title}: ${why[0]}` : `${title}: ` + series.map((s, k) => `${s.name} ${why[k]}`).join(", "));
      return 0;
    }
    return lineChart(Runs.panel(id), title, x, series, opts);
  },

  draw() {
    const d = Runs.data, c = d.columns, x = c.generation;
    document.getElementById("run-title").textContent = d.label;
    const last = x.length ? x[x.length - 1] : null;
    document.getElementById("run-info").textContent =
      `${x.length} generations` + (d.generations_target ? ` of ${d.generations_target}` : "") +
      (last !== null ? `; now in ${c.world[x.length - 1]}` : "") +
      `; population ${d.population_size}; worlds ${d.worlds.join(", ")}`;
    let drawn = 0;
    const folded = [];
    const chart = (id, title, series, opts = {}, foldable = false) => {
      drawn += Runs.chart(id, title, x, series, opts, folded, foldable);
    };
    chart("fitness", "fitness (Fig 5.2-5.5)", [
      { name: "best", values: c.fitness_best, colour: "#1565c0" },
      { name: "mean", values: c.fitness_mean, colour: "#6a1b9a" },
      { name: "worst", values: c.fitness_worst, colour: "#9e9e9e" }],
    { ylabel: "fitness (eq 5.1-5.3, higher is better)" });
    const thr = d.threshold;
    chart("wins", "wins per tournament", [
      { name: "wins", values: c.wins, colour: "#2e7d32" },
      { name: `rolling mean (${d.rolling_window})`, values: c.wins_rolling, colour: "#ef6c00" }],
    { hline: thr !== null && thr !== undefined ? { y: thr, label: `threshold ${thr}` } : null, zero: true,
      ylabel: "games won" });
    chart("world", "world level (" + d.worlds.join(" ") + ")",
      [{ name: "world", values: c.world_index.map((i) => i + 1), colour: "#37474f" }],
      { steps: true, integer: true, ylabel: "level (1 = first world)" });
    chart("sizes", "network sizes", [
      { name: "neurons mean", values: c.neurons_mean, colour: "#00838f" },
      { name: "neurons max", values: c.neurons_max, colour: "#00838f", dash: [3, 3] }],
    { ylabel: "neurons" });
    chart("connections", "connections", [
      { name: "mean", values: c.connections_mean, colour: "#5d4037" },
      { name: "max", values: c.connections_max, colour: "#5d4037", dash: [3, 3] },
      { name: "min", values: c.connections_min, colour: "#a1887f", dash: [1, 3] }],
    { ylabel: "connections" });
    chart("mode2", "share scored by mode 2 (eq 5.1)",
      [{ name: "mode 2 share", values: c.mode2_share, colour: "#c62828" }],
      { zero: true, ylabel: "share of tournaments" });
    for (const name of d.diagnostics)
      chart("diag-" + name, name + " (diagnostic)", [{ name, values: c[name], colour: "#283593" }],
        { ylabel: name, integer: (c[name] || []).every((v) => v === null || Number.isInteger(v)) }, true);
    const note = document.getElementById("panels-folded");
    note.textContent = folded.length ? "Not drawn (nothing to plot): " + folded.join("; ") + "." : "";
    document.getElementById("panels").dataset.points = String(drawn);
    document.getElementById("panels").dataset.generations = String(x.length);
  },
};
