// The replay page: ask the server for one recorded game and animate it: play, pause,
// step, scrub, speed; the sensor fan and the input strip of the selected robot (the 150
// video inputs and the task's extra ones).
"use strict";

const Replay = {
  game: null, t: 0, timer: null, selected: 0, view: null,

  async load(ev) {
    if (ev) ev.preventDefault();
    const f = document.getElementById("replay-form");
    let red = f.red.value;
    const gen = f.generation.value;
    if (gen !== "" && red.startsWith("run:")) red = red.split("@")[0] + "@" + gen;
    const q = new URLSearchParams({ red, green: f.green.value, world: f.world.value,
                                    seed: f.seed.value || "0", max_steps: f.max_steps.value || "400" });
    if (f.task.value && f.task.value !== "ctf") q.set("task", f.task.value);
    setStatus("playing the game…");
    const g = await api("/api/replay?" + q);
    setStatus("");
    history.replaceState(null, "", location.pathname + "#replay?" + q);
    Replay.game = g; Replay.t = 0;
    Replay.robots(g.poses[0].length);
    const scrub = document.getElementById("rp-scrub");
    scrub.max = String(g.steps); scrub.value = "0";
    Replay.show(); Replay.play();
  },

  // Fill the form from a deep link's parameters and play that game.
  async fromLink(q) {
    const f = document.getElementById("replay-form");
    const choose = (select, name) => {
      if (![...select.options].some((o) => o.value === name)) {
        const o = document.createElement("option"); o.value = name; o.textContent = name; select.appendChild(o);
      }
      select.value = name;
    };
    const task = q.get("task") || "ctf";
    if (f.task.value !== task) {
      choose(f.task, task);
      fillReplay(await controllersOf(task));
    }
    const [red, gen] = (q.get("red") || "kb").split("@");
    choose(f.red, red); f.generation.value = gen === undefined ? "" : gen;
    choose(f.green, q.get("green") || "kb");
    if (q.get("world")) f.world.value = q.get("world");
    f.seed.value = q.get("seed") || "0"; f.max_steps.value = q.get("max_steps") || "400";
    await Replay.load();
  },

  // The robot selector: one option per robot of the game ("red 0", "green 0", "red 1",
  // ...: 4 in Capture the Flag, 8 in a flocking game), the selection kept when it exists.
  robots(n) {
    const select = document.getElementById("rp-robot");
    if (select.options.length !== n) {
      select.replaceChildren(...Array.from({ length: n }, (_, r) => {
        const o = document.createElement("option");
        o.value = String(r); o.textContent = `${r % 2 ? "green" : "red"} ${r >> 1}`;
        return o;
      }));
    }
    if (Replay.selected >= n) Replay.selected = 0;
    select.value = String(Replay.selected);
  },

  show() {
    const g = Replay.game;
    if (!g) return;
    const t = Replay.t, k = Replay.selected;
    // inputs[t] are sensed at step t from poses[t]; the final frame shows the last inputs
    const inputs = g.steps ? g.inputs[Math.min(t, g.steps - 1)][k] : null;
    const canvas = document.getElementById("replay-canvas");
    // the foraging task's items, eaten by frame t or not (eaten at step s: hollow from frame s)
    const eaten = g.food ? g.food_eaten_at.map((s) => s > 0 && s <= t) : undefined;
    Replay.view = drawScene(canvas, g.world, g.goals, g.poses, t, { selected: k, inputs, food: g.food, eaten,
      foodRadius: g.food_radius, soundRings: g.sound_rings, extra: g.extra_inputs,
      gatherRadius: g.gather_radius, labels: Boolean(g.gather_radius) });
    drawStrip(document.getElementById("replay-strip"), inputs, k % 2, g.world.n_groups, g.extra_inputs);
    document.getElementById("rp-scrub").value = String(t);
    const who = g.winner ? `${g.winner} won` : "draw";
    document.getElementById("rp-info").textContent =
      `${g.red} (red) vs ${g.green} (green) in ${g.world.name}, seed ${g.seed}: ${who} after ${g.steps} steps. Step ${t}.`;
    canvas.dataset.frame = String(t);
  },

  play() {
    clearInterval(Replay.timer);
    const rate = Number(document.getElementById("rp-speed").value);
    Replay.timer = setInterval(() => {
      if (!Replay.game || Replay.t >= Replay.game.steps) { Replay.pause(); return; }
      Replay.t++; Replay.show();
    }, 1000 / rate);
  },

  pause() { clearInterval(Replay.timer); Replay.timer = null; },

  step(d) {
    if (!Replay.game) return;
    Replay.pause();
    Replay.t = Math.max(0, Math.min(Replay.game.steps, Replay.t + d));
    Replay.show();
  },

  click(ev) {
    const g = Replay.game, v = Replay.view;
    if (!g || !v) return;
    const rect = ev.target.getBoundingClientRect();
    const cx = (ev.clientX - rect.left) * ev.target.width / rect.width;
    const cy = (ev.clientY - rect.top) * ev.target.height / rect.height;
    let best = -1, bd = Infinity;
    g.poses[Replay.t].forEach((p, r) => {
      const d = Math.hypot(v.X(p[0]) - cx, v.Y(p[1]) - cy);
      if (d < bd) { bd = d; best = r; }
    });
    if (best >= 0 && bd < 30) { Replay.selected = best; document.getElementById("rp-robot").value = String(best); Replay.show(); }
  },

  init() {
    document.getElementById("replay-form").addEventListener("submit", (e) => Replay.load(e).catch(showError));
    document.getElementById("rp-play").onclick = () => Replay.play();
    document.getElementById("rp-pause").onclick = () => Replay.pause();
    document.getElementById("rp-step").onclick = () => Replay.step(1);
    document.getElementById("rp-back").onclick = () => Replay.step(-1);
    document.getElementById("rp-speed").onchange = () => { if (Replay.timer) Replay.play(); };
    document.getElementById("rp-scrub").oninput = (e) => { Replay.pause(); Replay.t = Number(e.target.value); Replay.show(); };
    document.getElementById("rp-robot").onchange = (e) => { Replay.selected = Number(e.target.value); Replay.show(); };
    document.getElementById("replay-canvas").onclick = (e) => Replay.click(e);
  },
};
