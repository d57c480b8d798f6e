// Drawing on canvases: line charts, the world with robots, goals, paths and the sensor
// fan, the five-type input strip and the robot's-eye view. Plain canvas 2D, no library.
// A task's inputs after the 150 video ones (docs/tasks.md) come with their layout, the
// game's `extra_inputs` ({kind: "food" | "sound" | "stall" | "trail", start, labels},
// evbots.web.replay): the food block is a sixth type (a strip row, a fan colour, a bar in
// the eye), the four sound readings a labelled strip row and two meters in the eye, the
// stall input a strip row and a red frame round the eye, the trail memory's three
// readings strip cells and marks along the eye's bottom edge. Without it (ctf) every
// drawing is the drawing of before tasks, pixel for pixel.
"use strict";

const TEAM_COLOURS = ["#d32f2f", "#2e7d32"];
const GOAL_COLOURS = ["#ef9a9a", "#a5d6a7"];
// The foraging task's food items (docs/tasks.md): filled discs, hollow once eaten.
const FOOD_COLOUR = "#8d6e63";
const TYPE_NAMES = ["wall", "own robots", "opponent robots", "own goal", "opponent goal"];

// Short names of the sound task's readings (own goal left, right, opponent goal left, right).
const SOUND_SHORT = ["own L", "own R", "opp L", "opp R"];

// Colours of the five team-view input blocks for an observer of `team` (0 red, 1 green),
// and the food block's as a sixth.
function typeColours(team) {
  const own = TEAM_COLOURS[team], opp = TEAM_COLOURS[1 - team];
  return ["#546e7a", own, opp, GOAL_COLOURS[team], GOAL_COLOURS[1 - team], FOOD_COLOUR];
}

// The blocks of G range inputs: the five video types, and the food block in the foraging
// task (`extra` its layout). Returns the number of blocks (5 or 6).
function rangeBlocks(extra) {
  return extra && extra.kind === "food" ? 6 : 5;
}

// Round axis ticks: a step of 1, 2 or 5 times a power of ten giving about `n` intervals
// over [lo, hi] (at least 1 when `integer`), and the ticks from the step below lo to the
// step above hi. Returns {lo, hi, step, ticks, decimals}.
function niceTicks(lo, hi, n = 4, integer = false) {
  if (!(hi > lo)) { hi = lo + 1; lo -= integer ? 0 : 1; }
  const raw = (hi - lo) / n, p = Math.pow(10, Math.floor(Math.log10(raw)));
  let step = [1, 2, 5, 10].map((m) => m * p).find((st) => st >= raw * 0.999);
  if (integer) step = Math.max(1, Math.round(step));
  const a = Math.floor(lo / step + 1e-9) * step, b = Math.ceil(hi / step - 1e-9) * step;
  const ticks = [];
  for (let k = 0; a + k * step <= b + step * 1e-9; k++) ticks.push(+(a + k * step).toPrecision(12));
  const decimals = Math.max(0, -Math.floor(Math.log10(step) + 1e-9));
  return { lo: a, hi: b, step, ticks, decimals };
}

function tickLabel(v, t) {
  return Math.abs(v) >= 1e5 ? v.toExponential(1) : v.toFixed(t.decimals);
}

// A line chart. series: [{name, values, colour, dash}], x: generations. opts: hline {y,
// label}, zero (include 0), steps (a step line), integer (integer y ticks), ylabel (the
// quantity and its unit). The title and the legend sit above the plot, never over the
// data; ticks are round (niceTicks) on both axes. Hovering shows the values of the
// nearest generation; dragging across the plot zooms into those generations and a
// double click zooms out (the chart redraws itself from canvas._chart).
function lineChart(canvas, title, x, series, opts = {}) {
  canvas._chart = { title, x, series, opts };
  if (!canvas._wired) wireChart(canvas);
  const ctx = canvas.getContext("2d");
  const W = canvas.width, H = canvas.height, L = 58, R = 12, T = 40, B = 30;
  ctx.clearRect(0, 0, W, H);
  ctx.fillStyle = "#fff"; ctx.fillRect(0, 0, W, H);
  ctx.fillStyle = "#222"; ctx.font = "12px sans-serif"; ctx.fillText(title, 8, 14);
  const zoom = canvas._zoom;
  const shown = x.map((g, i) => i).filter((i) => !zoom || (x[i] >= zoom[0] && x[i] <= zoom[1]));
  let lo = Infinity, hi = -Infinity, n = 0;
  for (const s of series) for (const i of shown) {
    const v = s.values[i];
    if (v !== null && v !== undefined && isFinite(v)) { lo = Math.min(lo, v); hi = Math.max(hi, v); n++; }
  }
  if (!n || shown.length === 0) {
    ctx.fillStyle = "#999"; ctx.fillText("no data yet", L, H / 2);
    canvas.dataset.yticks = "[]"; canvas.dataset.xticks = "[]";
    return 0;
  }
  if (opts.hline) { lo = Math.min(lo, opts.hline.y); hi = Math.max(hi, opts.hline.y); }
  if (opts.zero) lo = Math.min(lo, 0);
  const yt = niceTicks(lo, hi, 4, opts.integer);
  const gx0 = x[shown[0]], gx1 = x[shown[shown.length - 1]];
  const xt = niceTicks(gx0, Math.max(gx1, gx0 + 1), Math.min(6, Math.max(1, gx1 - gx0)), true);
  const x0 = gx0, x1 = Math.max(gx1, gx0 + 1);
  const px = (g) => L + (W - L - R) * (g - x0) / (x1 - x0);
  const py = (v) => H - B - (H - T - B) * (v - yt.lo) / (yt.hi - yt.lo);
  canvas._map = { L, R, T, B, x0, x1, px };
  // grid, ticks and axis labels
  yAxis(ctx, yt, py, { L, R, T, B, W, H }, opts.ylabel);
  for (const g of xt.ticks) {
    if (g < x0 || g > x1) continue;
    ctx.strokeStyle = "#ccc"; ctx.beginPath(); ctx.moveTo(px(g), H - B); ctx.lineTo(px(g), H - B + 4); ctx.stroke();
    ctx.fillStyle = "#555"; const lab = String(g);
    ctx.fillText(lab, px(g) - ctx.measureText(lab).width / 2, H - B + 14);
  }
  ctx.strokeStyle = "#bbb"; ctx.strokeRect(L, T, W - L - R, H - T - B);
  ctx.fillStyle = "#444";
  const xl = zoom ? "generation (zoomed: double-click to see all)" : "generation";
  ctx.fillText(xl, L + (W - L - R - ctx.measureText(xl).width) / 2, H - 4);
  canvas.dataset.yticks = JSON.stringify(yt.ticks);
  canvas.dataset.xticks = JSON.stringify(xt.ticks.filter((g) => g >= x0 && g <= x1));
  // data, clipped to the plot
  ctx.save(); ctx.beginPath(); ctx.rect(L, T, W - L - R, H - T - B); ctx.clip();
  if (opts.hline) {
    ctx.setLineDash([4, 4]); ctx.strokeStyle = "#888"; ctx.beginPath();
    ctx.moveTo(L, py(opts.hline.y)); ctx.lineTo(W - R, py(opts.hline.y)); ctx.stroke();
    ctx.setLineDash([]);
  }
  let drawn = 0;
  for (const s of series) {
    ctx.strokeStyle = s.colour; ctx.lineWidth = 1.5; ctx.setLineDash(s.dash || []);
    ctx.beginPath(); let pen = false, prev = null;
    for (const i of shown) {
      const v = s.values[i];
      if (v === null || v === undefined || !isFinite(v)) { pen = false; continue; }
      if (opts.steps && pen) ctx.lineTo(px(x[i]), py(prev));
      if (pen) ctx.lineTo(px(x[i]), py(v)); else ctx.moveTo(px(x[i]), py(v));
      pen = true; prev = v; drawn++;
    }
    if (shown.length === 1 && prev !== null) ctx.arc(px(x[shown[0]]), py(prev), 2, 0, 2 * Math.PI);
    ctx.stroke(); ctx.setLineDash([]);
  }
  const hover = canvas._hover;
  if (hover !== undefined && hover !== null && shown.includes(hover)) {
    ctx.strokeStyle = "#90a4ae"; ctx.beginPath(); ctx.moveTo(px(x[hover]), T); ctx.lineTo(px(x[hover]), H - B); ctx.stroke();
  }
  ctx.restore();
  // the legend, between the title and the plot; the threshold is an entry of it
  const entries = series.map((s) => ({ name: s.name, colour: s.colour, dash: s.dash }));
  if (opts.hline) entries.push({ name: opts.hline.label, colour: "#888", dash: [4, 4] });
  legend(ctx, entries);
  // the hovered generation's values, top right
  if (hover !== undefined && hover !== null && shown.includes(hover)) {
    hoverBox(canvas, ctx, `gen ${x[hover]}: ` + series.map((s) => {
      const v = s.values[hover];
      return `${s.name} ${v === null || v === undefined ? "-" : +Number(v).toPrecision(4)}`;
    }).join(", "), W - R, T);
  }
  return drawn;
}

// The y axis of a chart: a grid line and a round label per tick, and the quantity with
// its unit along the left edge. f: the frame {L, R, T, B, W, H}; py: value -> canvas y.
function yAxis(ctx, yt, py, f, ylabel) {
  ctx.font = "10px sans-serif"; ctx.lineWidth = 1;
  for (const v of yt.ticks) {
    ctx.strokeStyle = "#eee"; ctx.beginPath(); ctx.moveTo(f.L, py(v)); ctx.lineTo(f.W - f.R, py(v)); ctx.stroke();
    ctx.fillStyle = "#555"; const lab = tickLabel(v, yt);
    ctx.fillText(lab, f.L - 4 - ctx.measureText(lab).width, py(v) + 3);
  }
  if (ylabel) {
    ctx.save(); ctx.fillStyle = "#444"; ctx.translate(11, f.T + (f.H - f.T - f.B) / 2); ctx.rotate(-Math.PI / 2);
    ctx.fillText(ylabel, -ctx.measureText(ylabel).width / 2, 0); ctx.restore();
  }
}

// A legend on one line between the title and the plot, never over the data. entries:
// [{name, colour, dash, bar, dot}]: a line sample, a filled box for a bar series, or a dot.
function legend(ctx, entries) {
  let lx = 8; ctx.font = "11px sans-serif";
  for (const e of entries) {
    if (e.dot) {
      disc(ctx, lx + 8, 28, 2.5, e.colour, null);
    } else if (e.bar) {
      ctx.fillStyle = e.colour; ctx.fillRect(lx + 2, 23, 12, 9);
      ctx.strokeStyle = "#37474f"; ctx.lineWidth = 1; ctx.strokeRect(lx + 2, 23, 12, 9);
    } else {
      ctx.strokeStyle = e.colour; ctx.lineWidth = 1.5; ctx.setLineDash(e.dash || []);
      ctx.beginPath(); ctx.moveTo(lx, 28); ctx.lineTo(lx + 16, 28); ctx.stroke(); ctx.setLineDash([]);
    }
    ctx.fillStyle = "#333"; ctx.fillText(e.name, lx + 20, 32); lx += 20 + ctx.measureText(e.name).width + 12;
  }
}

// What the pointer is over, in a box at the plot's top right (also canvas.dataset.hover).
function hoverBox(canvas, ctx, text, right, top) {
  canvas.dataset.hover = text;
  ctx.font = "10px sans-serif"; const w = ctx.measureText(text).width + 8;
  ctx.fillStyle = "rgba(255,255,255,0.92)"; ctx.fillRect(right - w, top + 2, w, 14);
  ctx.fillStyle = "#222"; ctx.fillText(text, right - w + 4, top + 12);
}

const finite = (v) => v !== null && v !== undefined && isFinite(v);

// A bar chart of groups side by side (Fig 6.2, 6.4): one bar per series in each group,
// with its 95 % interval as a whisker and every seed's value as a dot. groups: the names
// along x; series: [{name, colour, values: [per group], ci: [[lo, hi] per group],
// points: [[every seed's value] per group]}] (ci and points optional, null for none).
// opts: ylabel, xlabel, range [lo, hi] (fixed y range, e.g. [0, 1] for shares). The
// title, the legend and the axes are lineChart's (round ticks, legend outside the data);
// hovering a group shows its values.
function barChart(canvas, title, groups, series, opts = {}) {
  canvas._chart = { title, groups, series, opts };
  if (!canvas._barWired) {
    canvas._barWired = true;
    canvas.addEventListener("mousemove", (ev) => {
      const m = canvas._map; if (!m) return;
      const r = canvas.getBoundingClientRect(), cx = (ev.clientX - r.left) * canvas.width / r.width;
      const k = Math.floor((cx - m.L) / m.gw);
      canvas._hover = k >= 0 && k < groups.length ? k : null;
      const c = canvas._chart; barChart(canvas, c.title, c.groups, c.series, c.opts);
    });
    canvas.addEventListener("mouseleave", () => {
      canvas._hover = null; delete canvas.dataset.hover;
      const c = canvas._chart; barChart(canvas, c.title, c.groups, c.series, c.opts);
    });
  }
  const ctx = canvas.getContext("2d");
  const W = canvas.width, H = canvas.height, L = 58, R = 12, T = 40, B = 30;
  ctx.clearRect(0, 0, W, H);
  ctx.fillStyle = "#fff"; ctx.fillRect(0, 0, W, H);
  ctx.fillStyle = "#222"; ctx.font = "12px sans-serif"; ctx.fillText(title, 8, 14);
  const all = [];
  for (const s of series) groups.forEach((_, k) => {
    all.push(s.values[k]);
    if (s.ci && s.ci[k]) all.push(...s.ci[k]);
    if (s.points && s.points[k]) all.push(...s.points[k]);
  });
  const seen = all.filter(finite);
  canvas.dataset.groups = JSON.stringify(groups);
  canvas.dataset.series = String(series.length);
  if (!seen.length || !groups.length) {
    ctx.fillStyle = "#999"; ctx.fillText("no data yet", L, H / 2);
    canvas.dataset.yticks = "[]"; canvas.dataset.bars = "0"; canvas._map = null;
    return 0;
  }
  const [lo, hi] = opts.range || [Math.min(0, ...seen), Math.max(...seen)];
  const yt = niceTicks(lo, hi, 5, false);
  const py = (v) => H - B - (H - T - B) * (v - yt.lo) / (yt.hi - yt.lo);
  const gw = (W - L - R) / groups.length, bw = gw * 0.8 / series.length;
  canvas._map = { L, gw };
  yAxis(ctx, yt, py, { L, R, T, B, W, H }, opts.ylabel);
  ctx.strokeStyle = "#bbb"; ctx.strokeRect(L, T, W - L - R, H - T - B);
  ctx.font = "10px sans-serif"; ctx.fillStyle = "#555";
  groups.forEach((g, k) => {
    const lab = String(g), cx = L + gw * (k + 0.5);
    ctx.fillText(lab, cx - ctx.measureText(lab).width / 2, H - B + 14);
  });
  ctx.fillStyle = "#444";
  if (opts.xlabel) ctx.fillText(opts.xlabel, L + (W - L - R - ctx.measureText(opts.xlabel).width) / 2, H - 4);
  canvas.dataset.yticks = JSON.stringify(yt.ticks);
  let bars = 0;
  ctx.save(); ctx.beginPath(); ctx.rect(L, T, W - L - R, H - T - B); ctx.clip();
  series.forEach((s, j) => groups.forEach((_, k) => {
    const v = s.values[k], x0 = L + gw * k + gw * 0.1 + bw * j;
    if (!finite(v)) return;
    const base = py(Math.max(yt.lo, Math.min(0, yt.hi)));
    ctx.fillStyle = s.colour; ctx.fillRect(x0, Math.min(py(v), base), bw - 1, Math.abs(base - py(v)));
    ctx.strokeStyle = "#37474f"; ctx.lineWidth = 1; ctx.strokeRect(x0, Math.min(py(v), base), bw - 1, Math.abs(base - py(v)));
    bars++;
    const c = s.ci && s.ci[k], xm = x0 + (bw - 1) / 2;
    if (c && finite(c[0]) && finite(c[1])) {
      ctx.strokeStyle = "#000"; ctx.beginPath();
      ctx.moveTo(xm, py(c[0])); ctx.lineTo(xm, py(c[1]));
      ctx.moveTo(xm - 3, py(c[0])); ctx.lineTo(xm + 3, py(c[0]));
      ctx.moveTo(xm - 3, py(c[1])); ctx.lineTo(xm + 3, py(c[1])); ctx.stroke();
    }
    for (const p of (s.points && s.points[k]) || []) {
      if (!finite(p)) continue;
      disc(ctx, xm, py(p), 2, "#ff8f00", null);
    }
  }));
  ctx.restore();
  const entries = series.map((s) => ({ name: s.name, colour: s.colour, bar: true }));
  if (series.some((s) => s.ci)) entries.push({ name: "95 % CI", colour: "#000" });
  if (series.some((s) => s.points)) entries.push({ name: "seeds", colour: "#ff8f00", dot: true });
  legend(ctx, entries);
  const k = canvas._hover;
  if (k !== undefined && k !== null && k < groups.length) {
    hoverBox(canvas, ctx, `${groups[k]}: ` + series.map((s) => {
      const v = s.values[k], c = s.ci && s.ci[k];
      return `${s.name} ${finite(v) ? +Number(v).toPrecision(3) : "-"}` +
        (c && finite(c[0]) ? ` [${+Number(c[0]).toPrecision(3)}, ${+Number(c[1]).toPrecision(3)}]` : "");
    }).join(", "), W - R, T);
  }
  canvas.dataset.bars = String(bars);
  return bars;
}

// Hover, drag-to-zoom and double-click on a chart drawn by lineChart.
function wireChart(canvas) {
  canvas._wired = true;
  const redraw = () => { const c = canvas._chart; lineChart(canvas, c.title, c.x, c.series, c.opts); };
  const genAt = (ev) => {
    const m = canvas._map; if (!m) return null;
    const r = canvas.getBoundingClientRect(), cx = (ev.clientX - r.left) * canvas.width / r.width;
    return m.x0 + (cx - m.L) / (canvas.width - m.L - m.R) * (m.x1 - m.x0);
  };
  const nearest = (g) => {
    const x = canvas._chart.x; let best = null;
    x.forEach((v, i) => { if (best === null || Math.abs(v - g) < Math.abs(x[best] - g)) best = i; });
    return best;
  };
  canvas.addEventListener("mousemove", (ev) => {
    const g = genAt(ev); if (g === null) return;
    canvas._hover = nearest(g); redraw();
  });
  canvas.addEventListener("mouseleave", () => { canvas._hover = null; delete canvas.dataset.hover; redraw(); });
  canvas.addEventListener("mousedown", (ev) => { canvas._drag = genAt(ev); });
  canvas.addEventListener("mouseup", (ev) => {
    const a = canvas._drag, b = genAt(ev); canvas._drag = null;
    if (a === null || b === null || Math.abs(b - a) < 0.5) return;
    canvas._zoom = [Math.floor(Math.min(a, b)), Math.ceil(Math.max(a, b))];
    canvas.dataset.zoom = JSON.stringify(canvas._zoom); redraw();
  });
  canvas.addEventListener("dblclick", () => { canvas._zoom = null; delete canvas.dataset.zoom; redraw(); });
}

// World geometry -> canvas transform (y up in the world, down on the canvas).
function worldView(canvas, world) {
  const pad = 6;
  const s = Math.min((canvas.width - 2 * pad) / world.width, (canvas.height - 2 * pad) / world.height);
  return { s, X: (x) => pad + x * s, Y: (y) => pad + (world.height - y) * s };
}

// The walls are drawn once per world and canvas size into an off-screen canvas.
const wallCache = new Map();
function drawWorld(ctx, v, world) {
  const W = ctx.canvas.width, H = ctx.canvas.height, key = `${world.name}/${W}x${H}`;
  let img = wallCache.get(key);
  if (!img) {
    img = document.createElement("canvas"); img.width = W; img.height = H;
    const c2 = img.getContext("2d"), c = world.cell_size;
    c2.fillStyle = "#fff"; c2.fillRect(0, 0, W, H);
    c2.fillStyle = "#37474f";
    world.walls.forEach((row, j) => row.forEach((w, i) => {
      if (w) c2.fillRect(v.X(i * c), v.Y((j + 1) * c), c * v.s + 0.5, c * v.s + 0.5);
    }));
    wallCache.set(key, img);
  }
  ctx.drawImage(img, 0, 0);
}

function disc(ctx, x, y, r, fill, stroke) {
  ctx.beginPath(); ctx.arc(x, y, r, 0, 2 * Math.PI);
  if (fill) { ctx.fillStyle = fill; ctx.fill(); }
  if (stroke) { ctx.strokeStyle = stroke; ctx.lineWidth = 2; ctx.stroke(); }
}

// The sensor fan of robot `k`: one line per input group to the nearest object seen in it
// (coloured by its type), or to the range limit when nothing is seen.
function drawFan(ctx, v, world, pose, inputs, team, extra) {
  if (!inputs) return;
  const G = world.n_groups, rays = world.ray_angles, n = rays.length, colours = typeColours(team);
  const blocks = rangeBlocks(extra);
  for (let g = 0; g < G; g++) {
    const lo = Math.floor(n * g / G), hi = Math.floor(n * (g + 1) / G);
    const phi = 0.5 * (rays[lo] + rays[hi - 1]);
    let best = 1, type = -1;
    for (let b = 0; b < blocks; b++) { const r = inputs[b * G + g]; if (r < best) { best = r; type = b; } }
    const d = best * world.sensor_range, a = pose[2] + phi;
    ctx.strokeStyle = type < 0 ? "rgba(120,144,156,0.25)" : colours[type];
    ctx.globalAlpha = type < 0 ? 1 : 0.8; ctx.lineWidth = 1;
    ctx.beginPath(); ctx.moveTo(v.X(pose[0]), v.Y(pose[1]));
    ctx.lineTo(v.X(pose[0] + d * Math.cos(a)), v.Y(pose[1] + d * Math.sin(a))); ctx.stroke();
    ctx.globalAlpha = 1;
  }
}

// The sound task's goals as emitters (docs/tasks.md): faint rings in the goal's colour at
// `rings` inches (where its sound has fallen to 80, 50 and 20 % of its loudness).
function drawSoundRings(ctx, v, goals, rings) {
  ctx.globalAlpha = 0.4; ctx.lineWidth = 1;
  goals.forEach((g, k) => rings.forEach((r) => {
    ctx.strokeStyle = TEAM_COLOURS[k]; ctx.beginPath();
    ctx.arc(v.X(g[0]), v.Y(g[1]), r * v.s, 0, 2 * Math.PI); ctx.stroke();
  }));
  ctx.globalAlpha = 1;
}

// One frame: world, goals (none in a flocking game; opts.soundRings: the sound task's
// rings round them), food
// (opts.food: the foraging task's items, opts.eaten: whether each is eaten by now, drawn
// hollow and faint as the figures do; opts.foodRadius inches), paths up to frame t, robots
// with headings, the selected fan (opts.extra: the task's input layout); with
// opts.gatherRadius (flocking) each team's gathering circle, with opts.labels every robot's
// name (red0, green0, ...). Every robot of poseSeq is drawn (8 in a flocking game).
function drawScene(canvas, world, goals, poseSeq, t, opts = {}) {
  const ctx = canvas.getContext("2d"), v = worldView(canvas, world);
  drawWorld(ctx, v, world);
  if (opts.soundRings) drawSoundRings(ctx, v, goals, opts.soundRings);
  goals.forEach((g, k) => disc(ctx, v.X(g[0]), v.Y(g[1]), world.goal_radius * v.s, GOAL_COLOURS[k], TEAM_COLOURS[k]));
  const foodR = Math.max(2, (opts.foodRadius || 1) * v.s);
  (opts.food || []).forEach((f, i) => {
    if (!(opts.eaten && opts.eaten[i])) { disc(ctx, v.X(f[0]), v.Y(f[1]), foodR, FOOD_COLOUR, null); return; }
    ctx.globalAlpha = 0.6; ctx.strokeStyle = FOOD_COLOUR; ctx.lineWidth = 1.5; ctx.beginPath();
    ctx.arc(v.X(f[0]), v.Y(f[1]), foodR - 0.75, 0, 2 * Math.PI); ctx.stroke(); ctx.globalAlpha = 1;
  });
  for (let r = 0; r < poseSeq[0].length; r++) {
    ctx.strokeStyle = TEAM_COLOURS[r % 2]; ctx.globalAlpha = 0.35; ctx.lineWidth = 1; ctx.beginPath();
    for (let i = 0; i <= t; i++) {
      const p = poseSeq[i][r];
      if (i === 0) ctx.moveTo(v.X(p[0]), v.Y(p[1])); else ctx.lineTo(v.X(p[0]), v.Y(p[1]));
    }
    ctx.stroke(); ctx.globalAlpha = 1;
  }
  const poses = poseSeq[t];
  if (opts.gatherRadius) drawGathering(ctx, v, poses, opts.gatherRadius);
  if (opts.selected !== undefined && opts.inputs) drawFan(ctx, v, world, poses[opts.selected], opts.inputs, opts.selected % 2, opts.extra);
  poses.forEach((p, r) => {
    const rad = world.robot_radius * v.s;
    disc(ctx, v.X(p[0]), v.Y(p[1]), rad, TEAM_COLOURS[r % 2], r === opts.selected ? "#ffb300" : null);
    ctx.strokeStyle = "#fff"; ctx.lineWidth = 2; ctx.beginPath();
    ctx.moveTo(v.X(p[0]), v.Y(p[1]));
    ctx.lineTo(v.X(p[0] + 1.6 * world.robot_radius * Math.cos(p[2])), v.Y(p[1] + 1.6 * world.robot_radius * Math.sin(p[2])));
    ctx.stroke();
  });
  canvas.dataset.robots = JSON.stringify(poses.map((p, r) => robotName(r)));
  if (opts.labels) poses.forEach((p, r) => robotLabel(ctx, v, world, p, r));
  return v;
}

// A robot's name: its team and its index in the team (move order red0, green0, red1, ...).
function robotName(r) {
  return `${r % 2 ? "green" : "red"}${r >> 1}`;
}

// The robot's name beside it, in its team's colour (games of more robots: flocking).
function robotLabel(ctx, v, world, p, r) {
  const rad = world.robot_radius * v.s;
  ctx.font = "10px sans-serif"; ctx.fillStyle = TEAM_COLOURS[r % 2];
  ctx.fillText(robotName(r), v.X(p[0]) + rad + 2, v.Y(p[1]) - rad);
}

// The flocking task's end condition (docs/tasks.md, "Flocking"): a faint circle of the
// gathering radius round each team's centroid; a team wins once all its robots are inside.
// canvas.dataset.gathering holds each team's centroid and radius in canvas pixels.
function drawGathering(ctx, v, poses, radius) {
  const circles = [0, 1].map((team) => {
    const mine = poses.filter((p, r) => r % 2 === team);
    const cx = mine.reduce((a, p) => a + p[0], 0) / mine.length;
    const cy = mine.reduce((a, p) => a + p[1], 0) / mine.length;
    ctx.globalAlpha = 0.45; ctx.strokeStyle = TEAM_COLOURS[team]; ctx.lineWidth = 1.5;
    ctx.setLineDash([5, 4]); ctx.beginPath();
    ctx.arc(v.X(cx), v.Y(cy), radius * v.s, 0, 2 * Math.PI); ctx.stroke();
    ctx.setLineDash([]); ctx.globalAlpha = 1;
    disc(ctx, v.X(cx), v.Y(cy), 2, TEAM_COLOURS[team], null);
    return [v.X(cx), v.Y(cy), radius * v.s];
  });
  ctx.canvas.dataset.gathering = JSON.stringify(circles);
}

// The 150 inputs as five rows (types) of 30 cells (left to right): brightness = nearness.
// The task's extra inputs (`extra`, the game's extra_inputs) are one more row: the food
// block as a sixth type, or the four sound readings as four labelled cells (fuller =
// louder, in the goal's colour). canvas.dataset.rows names the rows drawn.
function drawStrip(canvas, inputs, team, G = 30, extra = null) {
  const ctx = canvas.getContext("2d"), W = canvas.width, H = canvas.height, L = 110;
  ctx.fillStyle = "#fff"; ctx.fillRect(0, 0, W, H);
  const blocks = rangeBlocks(extra), rows = extra ? 6 : 5;
  const colours = typeColours(team), cw = (W - L) / G, ch = H / rows;
  const row = extra && (extra.kind === "sound" || extra.kind === "trail") ? extra.kind : extra && extra.labels[0];
  const names = [...TYPE_NAMES, ...(extra ? [row] : [])];
  canvas.dataset.rows = JSON.stringify(names);
  ctx.font = "11px sans-serif";
  for (let b = 0; b < blocks; b++) {
    ctx.fillStyle = "#333"; ctx.fillText(names[b], 2, b * ch + ch / 2 + 4);
    for (let g = 0; g < G; g++) {
      const r = inputs ? inputs[b * G + g] : 1;
      ctx.fillStyle = "#eceff1"; ctx.fillRect(L + g * cw, b * ch + 1, cw - 1, ch - 2);
      if (r < 1) {
        ctx.globalAlpha = 0.15 + 0.85 * (1 - r); ctx.fillStyle = colours[b];
        ctx.fillRect(L + g * cw, b * ch + 1, cw - 1, ch - 2); ctx.globalAlpha = 1;
      }
    }
  }
  if (extra && extra.kind === "sound") drawSoundRow(ctx, inputs, team, extra, { L, W, y: 5 * ch, ch });
  if (extra && extra.kind === "stall") drawStallRow(ctx, inputs, extra, { L, W, y: 5 * ch, ch });
  if (extra && extra.kind === "trail") drawTrailRow(ctx, inputs, extra, { L, W, y: 5 * ch, ch });
}

// The stall input (the ctf-stall task, docs/tasks.md): one cell across the row, red and
// labelled "blocked" when the robot's last move was blocked (1.0), empty otherwise.
const STALL_COLOUR = "#c62828";
function stalled(inputs, extra) {
  const at = extra.kind === "trail" ? extra.stall : extra.start;
  return !!inputs && inputs[at] >= 0.5;
}
function drawStallRow(ctx, inputs, extra, f) {
  const on = stalled(inputs, extra);
  ctx.fillStyle = "#333"; ctx.fillText("stall", 2, f.y + f.ch / 2 + 4);
  ctx.fillStyle = on ? STALL_COLOUR : "#eceff1"; ctx.fillRect(f.L, f.y + 1, f.W - f.L - 1, f.ch - 2);
  ctx.fillStyle = on ? "#fff" : "#90a4ae"; ctx.fillText(on ? "blocked" : "not blocked", f.L + 6, f.y + f.ch / 2 + 4);
}

// The trail memory (the ctf-trail task, docs/tasks.md): the strip row "trail" holds a cell
// per probe (left, ahead, right), filled when the team has been at it (1.0), and the stall
// cell after them, red when the last move was blocked; canvas.dataset.trail names the
// cells.
const TRAIL_COLOUR = "#5e35b1", TRAIL_SHORT = ["left", "ahead", "right"];
function been(inputs, extra, i) { return !!inputs && inputs[extra.start + i] >= 0.5; }
function drawTrailRow(ctx, inputs, extra, f) {
  const cw = (f.W - f.L) / 4;
  ctx.canvas.dataset.trail = JSON.stringify([...extra.labels, "stall"]);
  ctx.fillStyle = "#333"; ctx.fillText("trail", 2, f.y + f.ch / 2 + 4);
  for (let i = 0; i < 4; i++) {
    const on = i < 3 ? been(inputs, extra, i) : stalled(inputs, extra), x = f.L + i * cw;
    ctx.fillStyle = on ? (i < 3 ? TRAIL_COLOUR : STALL_COLOUR) : "#eceff1";
    ctx.fillRect(x, f.y + 1, cw - 1, f.ch - 2);
    ctx.fillStyle = on ? "#fff" : "#90a4ae";
    ctx.fillText(i < 3 ? TRAIL_SHORT[i] : (on ? "blocked" : "stall"), x + 6, f.y + f.ch / 2 + 4);
  }
}

// The strip's sound row: a cell per reading, filled from the bottom as loud as it is, in
// the own or the opponent goal's colour, with its short name; canvas.dataset.sound holds
// the readings' full names.
function drawSoundRow(ctx, inputs, team, extra, f) {
  const cw = (f.W - f.L) / extra.labels.length;
  ctx.canvas.dataset.sound = JSON.stringify(extra.labels);
  ctx.fillStyle = "#333"; ctx.fillText("sound", 2, f.y + f.ch / 2 + 4);
  extra.labels.forEach((_, i) => {
    const a = inputs ? inputs[extra.start + i] : 0, x = f.L + i * cw, h = (f.ch - 2) * Math.max(0, Math.min(1, a));
    ctx.fillStyle = "#eceff1"; ctx.fillRect(x, f.y + 1, cw - 1, f.ch - 2);
    ctx.fillStyle = GOAL_COLOURS[i < 2 ? team : 1 - team]; ctx.fillRect(x, f.y + f.ch - 1 - h, cw - 1, h);
    ctx.fillStyle = "#333"; ctx.fillText(SOUND_SHORT[i], x + 3, f.y + f.ch / 2 + 4);
  });
}

// The robot's eye: what the 150 inputs say, as a camera-like view: per direction (left to
// right) a bar per type seen, taller when nearer, the nearest drawn in front. With the
// task's extra inputs (`extra`): the food as a sixth type of bar, or the sound as two
// meters per goal at the view's bottom corners (left microphones left, right ones right),
// labelled; canvas.dataset.extra names what is drawn beyond the video.
function drawEye(canvas, inputs, team, G = 30, extra = null) {
  const ctx = canvas.getContext("2d"), W = canvas.width, H = canvas.height;
  ctx.fillStyle = "#fffde7"; ctx.fillRect(0, 0, W, H);
  ctx.fillStyle = "#d7ccc8"; ctx.fillRect(0, H / 2, W, H / 2);
  const colours = typeColours(team), cw = W / G, blocks = rangeBlocks(extra);
  canvas.dataset.extra = JSON.stringify(extra ? extra.labels : []);
  for (let g = 0; g < G; g++) {
    const seen = [];
    for (let b = 0; b < blocks; b++) { const r = inputs[b * G + g]; if (r < 1) seen.push([r, b]); }
    seen.sort((a, b) => b[0] - a[0]);
    for (const [r, b] of seen) {
      const h = H * Math.min(1, 0.08 / Math.max(r, 0.01));
      ctx.fillStyle = colours[b]; ctx.fillRect(g * cw, H / 2 - h / 2, cw + 0.5, h);
    }
  }
  if (extra && extra.kind === "sound") drawEars(ctx, inputs, team, extra);
  if (extra && extra.kind === "trail") drawTrailMarks(ctx, inputs, extra);
  if (extra && (extra.kind === "stall" || extra.kind === "trail") && stalled(inputs, extra)) {  // a red frame, labelled
    ctx.strokeStyle = STALL_COLOUR; ctx.lineWidth = 4; ctx.strokeRect(2, 2, W - 4, H - 4);
    ctx.font = "11px sans-serif"; ctx.fillStyle = STALL_COLOUR; ctx.fillText("blocked", 8, 16);
  }
}

// The eye's trail marks: along the bottom edge, a square left, in the middle and right,
// filled where the team has been at that probe (outlined where it has not).
function drawTrailMarks(ctx, inputs, extra) {
  const W = ctx.canvas.width, H = ctx.canvas.height, s = 14;
  [0, 1, 2].forEach((i) => {
    const x = [10, (W - s) / 2, W - 10 - s][i], y = H - 10 - s;
    ctx.strokeStyle = TRAIL_COLOUR; ctx.lineWidth = 2; ctx.strokeRect(x, y, s, s);
    if (been(inputs, extra, i)) { ctx.fillStyle = TRAIL_COLOUR; ctx.fillRect(x, y, s, s); }
  });
}

// The eye's sound meters: for each microphone side a bar per goal (own, opponent), as tall
// as the reading is loud (a quarter of the view at most), with its short name.
function drawEars(ctx, inputs, team, extra) {
  const W = ctx.canvas.width, H = ctx.canvas.height, bw = 14, top = H - 4 - H / 4;
  ctx.font = "10px sans-serif";
  SOUND_SHORT.forEach((name, i) => {
    const side = i % 2, goal = i < 2 ? team : 1 - team, a = Math.max(0, Math.min(1, inputs[extra.start + i]));
    const x = side === 0 ? 6 + (i >> 1) * (bw + 4) : W - 6 - bw - (1 - (i >> 1)) * (bw + 4);
    ctx.strokeStyle = "#455a64"; ctx.lineWidth = 1; ctx.strokeRect(x, top, bw, H / 4);
    ctx.fillStyle = GOAL_COLOURS[goal]; ctx.fillRect(x, top + H / 4 * (1 - a), bw, H / 4 * a);
    const tx = Math.min(x, W - 2 - ctx.measureText(name).width);  // inside the view
    ctx.fillStyle = "#333"; ctx.fillText(name, tx, top - 3 - 10 * (i >> 1));
  });
}
