// Drawing on canvases: line charts, the world with robots, goals, paths and the sensor
// fan, the five-type input strip and the robot's-eye view. Plain canvas 2D, no library.
"use strict";

const TEAM_COLOURS = ["#d32f2f", "#2e7d32"];
const GOAL_COLOURS = ["#ef9a9a", "#a5d6a7"];
const TYPE_NAMES = ["wall", "own robots", "opponent robots", "own goal", "opponent goal"];

// Colours of the five team-view input blocks for an observer of `team` (0 red, 1 green).
function typeColours(team) {
  const own = TEAM_COLOURS[team], opp = TEAM_COLOURS[1 - team];
  return ["#546e7a", own, opp, GOAL_COLOURS[team], GOAL_COLOURS[1 - team]];
}

// A line chart. series: [{name, values, colour, dash}], x: generations; opts.hline: {y, label}.
function lineChart(canvas, title, x, series, opts = {}) {
  const ctx = canvas.getContext("2d");
  const W = canvas.width, H = canvas.height, L = 48, R = 10, T = 22, B = 26;
  ctx.clearRect(0, 0, W, H);
  ctx.fillStyle = "#fff"; ctx.fillRect(0, 0, W, H);
  ctx.fillStyle = "#222"; ctx.font = "12px sans-serif"; ctx.fillText(title, L, 14);
  let lo = Infinity, hi = -Infinity, n = 0;
  for (const s of series) for (const v of s.values) if (v !== null && isFinite(v)) {
    lo = Math.min(lo, v); hi = Math.max(hi, v); n++;
  }
  if (opts.hline) { lo = Math.min(lo, opts.hline.y); hi = Math.max(hi, opts.hline.y); }
  if (opts.zero) lo = Math.min(lo, 0);
  if (!n || x.length === 0) { ctx.fillStyle = "#999"; ctx.fillText("no data yet", L, H / 2); return 0; }
  if (hi === lo) { hi += 1; lo -= 1; }
  const x0 = x[0], x1 = Math.max(x[x.length - 1], x0 + 1);
  const px = (g) => L + (W - L - R) * (g - x0) / (x1 - x0);
  const py = (v) => H - B - (H - T - B) * (v - lo) / (hi - lo);
  ctx.strokeStyle = "#bbb"; ctx.lineWidth = 1;
  ctx.strokeRect(L, T, W - L - R, H - T - B);
  ctx.fillStyle = "#555"; ctx.font = "10px sans-serif";
  for (let k = 0; k <= 4; k++) {
    const v = lo + (hi - lo) * k / 4;
    const label = Math.max(Math.abs(lo), Math.abs(hi)) >= 1e5 ? v.toExponential(1)
      : hi - lo >= 20 ? v.toFixed(0) : v.toFixed(2);
    ctx.fillText(label, 2, py(v) + 3);
  }
  ctx.fillText(String(x0), L, H - 8); ctx.fillText(String(x1), W - R - 20, H - 8);
  ctx.fillText("generation", (W - L) / 2, H - 8);
  if (opts.hline) {
    ctx.setLineDash([4, 4]); ctx.strokeStyle = "#888"; ctx.beginPath();
    ctx.moveTo(L, py(opts.hline.y)); ctx.lineTo(W - R, py(opts.hline.y)); ctx.stroke();
    ctx.setLineDash([]); ctx.fillText(opts.hline.label, W - R - 90, py(opts.hline.y) - 3);
  }
  let drawn = 0, lx = L + 6;
  for (const s of series) {
    ctx.strokeStyle = s.colour; ctx.lineWidth = 1.5; ctx.setLineDash(s.dash || []);
    ctx.beginPath(); let pen = false;
    s.values.forEach((v, i) => {
      if (v === null || !isFinite(v)) { pen = false; return; }
      if (opts.steps && pen && i > 0) ctx.lineTo(px(x[i]), py(s.values[i - 1]));
      if (pen) ctx.lineTo(px(x[i]), py(v)); else ctx.moveTo(px(x[i]), py(v));
      pen = true; drawn++;
    });
    ctx.stroke(); ctx.setLineDash([]);
    ctx.fillStyle = s.colour; ctx.fillText(s.name, lx, T + 12); lx += ctx.measureText(s.name).width + 12;
  }
  return drawn;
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
function drawFan(ctx, v, world, pose, inputs, team) {
  if (!inputs) return;
  const G = world.n_groups, rays = world.ray_angles, n = rays.length, colours = typeColours(team);
  for (let g = 0; g < G; g++) {
    const lo = Math.floor(n * g / G), hi = Math.floor(n * (g + 1) / G);
    const phi = 0.5 * (rays[lo] + rays[hi - 1]);
    let best = 1, type = -1;
    for (let b = 0; b < 5; b++) { const r = inputs[b * G + g]; if (r < best) { best = r; type = b; } }
    const d = best * world.sensor_range, a = pose[2] + phi;
    ctx.strokeStyle = type < 0 ? "rgba(120,144,156,0.25)" : colours[type];
    ctx.globalAlpha = type < 0 ? 1 : 0.8; ctx.lineWidth = 1;
    ctx.beginPath(); ctx.moveTo(v.X(pose[0]), v.Y(pose[1]));
    ctx.lineTo(v.X(pose[0] + d * Math.cos(a)), v.Y(pose[1] + d * Math.sin(a))); ctx.stroke();
    ctx.globalAlpha = 1;
  }
}

// One frame: world, goals, paths up to frame t, robots with headings, the selected fan.
function drawScene(canvas, world, goals, poseSeq, t, opts = {}) {
  const ctx = canvas.getContext("2d"), v = worldView(canvas, world);
  drawWorld(ctx, v, world);
  goals.forEach((g, k) => disc(ctx, v.X(g[0]), v.Y(g[1]), world.goal_radius * v.s, GOAL_COLOURS[k], TEAM_COLOURS[k]));
  for (let r = 0; r < 4; r++) {
    ctx.strokeStyle = TEAM_COLOURS[r % 2]; ctx.globalAlpha = 0.35; ctx.lineWidth = 1; ctx.beginPath();
    for (let i = 0; i <= t; i++) {
      const p = poseSeq[i][r];
      if (i === 0) ctx.moveTo(v.X(p[0]), v.Y(p[1])); else ctx.lineTo(v.X(p[0]), v.Y(p[1]));
    }
    ctx.stroke(); ctx.globalAlpha = 1;
  }
  const poses = poseSeq[t];
  if (opts.selected !== undefined && opts.inputs) drawFan(ctx, v, world, poses[opts.selected], opts.inputs, opts.selected % 2);
  poses.forEach((p, r) => {
    const rad = world.robot_radius * v.s;
    disc(ctx, v.X(p[0]), v.Y(p[1]), rad, TEAM_COLOURS[r % 2], r === opts.selected ? "#ffb300" : null);
    ctx.strokeStyle = "#fff"; ctx.lineWidth = 2; ctx.beginPath();
    ctx.moveTo(v.X(p[0]), v.Y(p[1]));
    ctx.lineTo(v.X(p[0] + 1.6 * world.robot_radius * Math.cos(p[2])), v.Y(p[1] + 1.6 * world.robot_radius * Math.sin(p[2])));
    ctx.stroke();
  });
  return v;
}

// The 150 inputs as five rows (types) of 30 cells (left to right): brightness = nearness.
function drawStrip(canvas, inputs, team, G = 30) {
  const ctx = canvas.getContext("2d"), W = canvas.width, H = canvas.height, L = 110;
  ctx.fillStyle = "#fff"; ctx.fillRect(0, 0, W, H);
  const colours = typeColours(team), cw = (W - L) / G, ch = H / 5;
  ctx.font = "11px sans-serif";
  for (let b = 0; b < 5; b++) {
    ctx.fillStyle = "#333"; ctx.fillText(TYPE_NAMES[b], 2, b * ch + ch / 2 + 4);
    for (let g = 0; g < G; g++) {
      const r = inputs ? inputs[b * G + g] : 1;
      ctx.fillStyle = "#eceff1"; ctx.fillRect(L + g * cw, b * ch + 1, cw - 1, ch - 2);
      if (r < 1) {
        ctx.globalAlpha = 0.15 + 0.85 * (1 - r); ctx.fillStyle = colours[b];
        ctx.fillRect(L + g * cw, b * ch + 1, cw - 1, ch - 2); ctx.globalAlpha = 1;
      }
    }
  }
}

// The robot's eye: what the 150 inputs say, as a camera-like view: per direction (left to
// right) a bar per type seen, taller when nearer, the nearest drawn in front.
function drawEye(canvas, inputs, team, G = 30) {
  const ctx = canvas.getContext("2d"), W = canvas.width, H = canvas.height;
  ctx.fillStyle = "#fffde7"; ctx.fillRect(0, 0, W, H);
  ctx.fillStyle = "#d7ccc8"; ctx.fillRect(0, H / 2, W, H / 2);
  const colours = typeColours(team), cw = W / G;
  for (let g = 0; g < G; g++) {
    const seen = [];
    for (let b = 0; b < 5; b++) { const r = inputs[b * G + g]; if (r < 1) seen.push([r, b]); }
    seen.sort((a, b) => b[0] - a[0]);
    for (const [r, b] of seen) {
      const h = H * Math.min(1, 0.08 / Math.max(r, 0.01));
      ctx.fillStyle = colours[b]; ctx.fillRect(g * cw, H / 2 - h / 2, cw + 0.5, h);
    }
  }
}
