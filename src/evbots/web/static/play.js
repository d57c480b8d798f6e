// The play page: a person drives robot 0 of a team with the keyboard, a few steps per
// second; every step goes to the server, which plays the engine's step and records it.
"use strict";

const KEYS = { ArrowUp: "up", KeyW: "up", ArrowDown: "down", KeyS: "down",
               ArrowLeft: "left", KeyA: "left", ArrowRight: "right", KeyD: "right" };

const FIELDS = new Set(["INPUT", "SELECT", "TEXTAREA", "BUTTON"]);

const Play = {
  game: null, poses: [], held: new Set(), running: false, pending: new Set(),
  paused: null, loops: 0,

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

  // A game under way (running or paused, not over).
  active() { return Boolean(Play.game && Play.lastState && !Play.lastState.done); },

  // Keyboard focus back on the game (the visible canvas), away from any form control.
  focusGame() {
    const eye = document.getElementById("play-eye").checked;
    document.getElementById(eye ? "play-eyeview" : "play-canvas").focus({ preventScroll: true });
  },

  async start(ev) {
    if (ev) ev.preventDefault();
    const f = document.getElementById("play-form");
    Play.running = false; Play.loops++;
    const body = { world: f.world.value, team: f.team.value, teammate: f.teammate.value,
                   opponent: f.opponent.value, seed: Number(f.seed.value || 0),
                   max_steps: Number(f.max_steps.value || 400) };
    if (f.task.value && f.task.value !== "ctf") body.task = f.task.value;
    const g = await api("/api/human/new", { method: "POST", body: JSON.stringify(body) });
    Play.game = g; Play.poses = [g.poses]; Play.paused = null;
    document.getElementById("play-demo").textContent = "demonstration: " + g.demo;
    document.getElementById("play-pause").textContent = "pause";
    Play.show(g);
    Play.focusGame();
    Play.running = true;
    Play.loop(g.game).catch(showError);
  },

  async loop(id) {
    const mine = ++Play.loops;
    while (Play.running && Play.loops === mine && Play.game && Play.game.game === id) {
      if (document.hidden) { await Play.pause("hidden"); return; }
      const t0 = performance.now();
      const [left, right] = Play.command();
      let s;
      try {
        s = await api(`/api/human/${id}/step`, { method: "POST", body: JSON.stringify({ left, right }) });
      } catch (e) {
        if (Play.loops !== mine) return;  // paused meanwhile: the server refused the step
        throw e;
      }
      if (!Play.game || Play.game.game !== id) return;
      Play.poses.push(s.poses);
      Play.show(s);
      if (s.done) { Play.running = false; Results.load().catch(showError); return; }
      const rate = Number(document.getElementById("play-rate").value);
      const wait = 1000 / rate - (performance.now() - t0);
      if (wait > 0) await new Promise((r) => setTimeout(r, wait));
    }
  },

  // Stop stepping and record why in the demonstration (hidden, blur, tab, button).
  async pause(reason) {
    if (!Play.active() || !Play.running) return;
    Play.running = false; Play.loops++; Play.paused = reason;
    Play.held.clear(); Play.pending.clear();
    document.getElementById("play-pause").textContent = "resume";
    Play.note();
    await api(`/api/human/${Play.game.game}/pause`, { method: "POST", body: JSON.stringify({ paused: true, reason }) });
  },

  async resume() {
    if (!Play.active() || Play.running) return;
    await api(`/api/human/${Play.game.game}/pause`, { method: "POST", body: JSON.stringify({ paused: false }) });
    Play.paused = null; Play.running = true;
    document.getElementById("play-pause").textContent = "pause";
    Play.note(); Play.focusGame();
    Play.loop(Play.game.game).catch(showError);
  },

  note() {
    const el = document.getElementById("play-paused");
    el.textContent = Play.paused ? `Paused (${{ hidden: "the tab was hidden", blur: "the window lost focus", tab: "you left the Play page", button: "pause" }[Play.paused]}): press resume to go on.` : "";
    el.dataset.paused = Play.paused || "";
  },

  show(s) {
    Play.lastState = s;
    const g = Play.game, eye = document.getElementById("play-eye").checked;
    const canvas = document.getElementById("play-canvas"), eyeCanvas = document.getElementById("play-eyeview");
    canvas.classList.toggle("hidden", eye); eyeCanvas.classList.toggle("hidden", !eye);
    if (eye) drawEye(eyeCanvas, s.inputs, g.robot % 2, g.world.n_groups, g.extra_inputs);
    else drawScene(canvas, g.world, g.goals, Play.poses, Play.poses.length - 1, { selected: g.robot, inputs: s.inputs,
      food: s.food, eaten: s.food_eaten_at && s.food_eaten_at.map((at) => at > 0), foodRadius: g.food_radius,
      soundRings: g.sound_rings, extra: g.extra_inputs, gatherRadius: g.gather_radius, labels: Boolean(g.gather_radius) });
    drawStrip(document.getElementById("play-strip"), s.inputs, g.robot % 2, g.world.n_groups, g.extra_inputs);
    let text = `You: ${g.team} 0, with ${g.teammate}, against ${g.opponent}, in ${g.world.name}. Step ${s.steps}.`;
    if (s.finished) text += ` Game over: ${s.finished.result} (${s.finished.winner || "nobody"} won after ${s.finished.steps} steps).`;
    document.getElementById("play-info").textContent = text;
    document.getElementById("play-info").dataset.steps = String(s.steps);
    document.getElementById("play-info").dataset.done = String(s.done);
  },

  init() {
    document.getElementById("play-form").addEventListener("submit", (e) => Play.start(e).catch(showError));
    document.getElementById("play-pause").onclick = () =>
      (Play.running ? Play.pause("button") : Play.resume()).catch(showError);
    const playing = () => !document.getElementById("tab-play").classList.contains("hidden");
    // Capture phase: while a game is under way the drive keys go to the robot whatever
    // has focus (a form control loses it: arrows never change the seed or the pace).
    window.addEventListener("keydown", (e) => {
      if (!playing() || !KEYS[e.code] || e.ctrlKey || e.metaKey || e.altKey) return;
      const field = e.target && FIELDS.has(e.target.tagName);
      if (field && !Play.active()) return;  // no game: the keys edit the field
      e.preventDefault(); e.stopPropagation();
      if (field) Play.focusGame();
      Play.held.add(KEYS[e.code]); Play.pending.add(KEYS[e.code]);
    }, true);
    window.addEventListener("keyup", (e) => { if (KEYS[e.code]) Play.held.delete(KEYS[e.code]); }, true);
    document.addEventListener("visibilitychange", () => { if (document.hidden) Play.pause("hidden").catch(showError); });
    window.addEventListener("blur", () => Play.pause("blur").catch(showError));
    const refocus = () => { if (Play.active()) Play.focusGame(); };
    document.getElementById("play-rate").addEventListener("change", refocus);
    document.getElementById("play-eye").addEventListener("change", () => {
      if (Play.game && Play.lastState) Play.show(Play.lastState);
      refocus();
    });
  },
};
