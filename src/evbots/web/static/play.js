// The play page: a person drives robot 0 of a team with the keyboard, a few steps per
// second; every step goes to the server, which plays the engine's step and records it.
"use strict";

const KEYS = { ArrowUp: "up", KeyW: "up", ArrowDown: "down", KeyS: "down",
               ArrowLeft: "left", KeyA: "left", ArrowRight: "right", KeyD: "right" };

const Play = {
  game: null, poses: [], held: new Set(), running: false, pending: new Set(),

  // Wheel commands from the keys held (and tapped since the last step).
  command() {
    const on = (k) => Play.held.has(k) || Play.pending.has(k);
    const f = on("up") ? 1 : on("down") ? -1 : 0;
    const turn = on("left") ? 1 : on("right") ? -1 : 0;
    Play.pending.clear();
    if (f === 0) return [-0.6 * turn, 0.6 * turn];
    const clip = (v) => Math.max(-1, Math.min(1, v));
    return [clip(f - 0.6 * turn), clip(f + 0.6 * turn)];
  },

  async start(ev) {
    if (ev) ev.preventDefault();
    const f = document.getElementById("play-form");
    Play.running = false;
    const body = { world: f.world.value, team: f.team.value, teammate: f.teammate.value,
                   opponent: f.opponent.value, seed: Number(f.seed.value || 0),
                   max_steps: Number(f.max_steps.value || 400) };
    const g = await api("/api/human/new", { method: "POST", body: JSON.stringify(body),
                                            headers: { "Content-Type": "application/json" } });
    Play.game = g; Play.poses = [g.poses];
    document.getElementById("play-demo").textContent = "demonstration: " + g.demo;
    Play.show(g);
    Play.running = true;
    document.getElementById("play-canvas").focus();
    Play.loop(g.game);
  },

  async loop(id) {
    while (Play.running && Play.game && Play.game.game === id) {
      const t0 = performance.now();
      const [left, right] = Play.command();
      const s = await api(`/api/human/${id}/step`, { method: "POST", body: JSON.stringify({ left, right }),
                                                     headers: { "Content-Type": "application/json" } });
      if (!Play.game || Play.game.game !== id) return;
      Play.poses.push(s.poses);
      Play.show(s);
      if (s.done) { Play.running = false; Results.load(); return; }
      const rate = Number(document.getElementById("play-rate").value);
      const wait = 1000 / rate - (performance.now() - t0);
      if (wait > 0) await new Promise((r) => setTimeout(r, wait));
    }
  },

  show(s) {
    Play.lastState = s;
    const g = Play.game, eye = document.getElementById("play-eye").checked;
    const canvas = document.getElementById("play-canvas"), eyeCanvas = document.getElementById("play-eyeview");
    canvas.classList.toggle("hidden", eye); eyeCanvas.classList.toggle("hidden", !eye);
    if (eye) drawEye(eyeCanvas, s.inputs, g.robot % 2, g.world.n_groups);
    else drawScene(canvas, g.world, g.goals, Play.poses, Play.poses.length - 1, { selected: g.robot, inputs: s.inputs });
    drawStrip(document.getElementById("play-strip"), s.inputs, g.robot % 2, g.world.n_groups);
    let text = `You: ${g.team} 0, with ${g.teammate}, against ${g.opponent}, in ${g.world.name}. Step ${s.steps}.`;
    if (s.finished) text += ` Game over: ${s.finished.result} (${s.finished.winner || "nobody"} won after ${s.finished.steps} steps).`;
    document.getElementById("play-info").textContent = text;
    document.getElementById("play-info").dataset.steps = String(s.steps);
    document.getElementById("play-info").dataset.done = String(s.done);
  },

  init() {
    document.getElementById("play-form").addEventListener("submit", (e) => Play.start(e).catch(showError));
    document.getElementById("play-pause").onclick = () => {
      if (!Play.game || Play.game.done) return;
      Play.running = !Play.running;
      document.getElementById("play-pause").textContent = Play.running ? "pause" : "resume";
      if (Play.running) Play.loop(Play.game.game).catch(showError);
    };
    const playing = () => !document.getElementById("tab-play").classList.contains("hidden");
    window.addEventListener("keydown", (e) => {
      if (!playing() || !KEYS[e.code] || e.target.tagName === "INPUT" || e.target.tagName === "SELECT") return;
      e.preventDefault(); Play.held.add(KEYS[e.code]); Play.pending.add(KEYS[e.code]);
    });
    window.addEventListener("keyup", (e) => { if (KEYS[e.code]) Play.held.delete(KEYS[e.code]); });
    document.getElementById("play-eye").onchange = () => {
      if (Play.game && Play.poses.length) Play.show(Play.lastState || { inputs: null, steps: 0 });
    };
  },
};
