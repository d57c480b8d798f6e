"""Where a best's turning comes from: bias, scene or memory (issue 23; docs/results/
evolution-that-sees.md, "Where the turn comes from").

    PYTHONPATH=src python docs/results/sees-scripts/turn_sources.py TASK CTRL [CTRL ...]

Each network CTRL plays ``kb`` in test3: the 240 evaluation games of the studies
(evaluation seed 7, 120 positions with the colours swapped, 400 steps; the same games as
``gait.py``), recorded with the inputs. The network is then run again over its robots'
recorded inputs (the engine's compiled update, the reference's numbers) and its steering
signal is split into parts. The steering signal is ``s = (u_R - u_L) / 2``, half the
difference of the two output units' sums (eq 4.4): positive turns left. Linear in the
sources (each output unit's read in its own row, its delay), it splits exactly into

* ``bias``: ``(b_R - b_L) / 2``, the same at every step;
* ``scene``: the part read from the current and delayed inputs (what the input units
  hold: ``1 - x`` for nearness units);
* ``memory``: the part read from internal units (their activations carry the past).

With ``network.steering = "drive_turn"`` the outputs read the drive and turn units, so
the signal sits in ``memory``; the turn unit ``T`` (the output units' common source with
the largest ``|w_R - w_L|``) is then split the same way, its own sum ``u_T`` into
``T_bias``, ``T_scene`` and ``T_memory``.

For each part: its mean over the robot-steps of the first 100 steps (``*_mean``), signed
so that positive is the way the controller turns most (from ``s``), and its standard
deviation over the same steps (``*_sd``). A part that is large and steady against its
spread holds the robot to one side whatever it sees. ``scene_mirror`` is the scene
part's mean over the same inputs mirrored left to right (each block of 30 groups read in
reverse; the stall and trail-ahead inputs map to themselves, trail left and right swap),
signed the same way: a scene part that turns towards what it sees changes sign
(``scene_mirror`` near ``-scene_mean``), one that is one-handed does not. One JSON line
per controller, with ``at_rest_share``: the share of the robots' inputs that rest at 1.0
(the video groups) reading 1.0, nothing seen.
"""

import json
import sys

import numpy as np

from evbots.evaluation.search import recorded_chunks
from evbots.evaluation.tournament import evaluation_games, resolve
from evbots.evolution.config import EvolutionConfig, NetworkConfig
from evbots.evolution.generation import genome_ops_for
from evbots.game.types import GameOptions
from evbots.networks.packed import new_history, pack_population, robot_slots
from evbots.tasks import get_task
from evbots.worlds import load_world

WORLD, SEED, PAIRS, STEPS, WINDOW = "test3", 7, 120, 400, 100
GROUPS = 30


def mirror_index(n_inputs: int) -> np.ndarray:
    """Input ``i`` of the mirrored scene reads input ``mirror_index[i]``: the five video
    blocks of 30 groups reversed; 150 (stall, or trail ahead-left in ctf-trail) and the
    rest as in docs/tasks.md."""
    m = np.arange(n_inputs)
    for b in range(5):
        m[b * GROUPS:(b + 1) * GROUPS] = np.arange((b + 1) * GROUPS - 1, b * GROUPS - 1, -1)
    if n_inputs == 154:  # ctf-trail: 150-152 trail ahead-left, ahead, ahead-right; 153 stall
        m[150], m[152] = 152, 150
    return m


def forward(net, inputs: np.ndarray) -> np.ndarray:
    """Activations ``(T, R, N)`` of ``net`` over inputs ``(T, R, L)``: the engine's
    compiled update (eq 4.8, bit for bit the reference), every robot from a zero history;
    the input neurons' rows hold what the units hold (``1 - x`` for a nearness unit)."""
    T, R, _ = inputs.shape
    packed = pack_population([net])
    robot_net = np.zeros(R, dtype=np.int64)
    history = new_history(packed, robot_net)
    block, lane = robot_slots(packed, robot_net)
    acts = np.zeros((T, R, net.n_neurons))
    for t in range(T):
        packed.step(np.ascontiguousarray(inputs[t]), history, robot_net)
        row = history[block, 0, packed.max_neurons, 0].astype(np.int64)  # row 0's place
        acts[t] = history[block, row, :net.n_neurons, lane]
    return acts


def view(acts: np.ndarray, n: int, tau: int) -> np.ndarray:
    """What unit ``n`` with delay ``tau`` reads at each step (eq 4.8): the activations of
    ``tau`` steps before for sources below ``n``, of ``tau + 1`` before for the others
    (zeros before the first step)."""
    def back(k: int) -> np.ndarray:
        out = np.zeros_like(acts)
        if k < acts.shape[0]:
            out[k:] = acts[:acts.shape[0] - k]
        return out
    return np.concatenate([back(tau)[..., :n], back(tau + 1)[..., n:]], axis=-1)


def split(net, c: np.ndarray, bias: float, seen: np.ndarray, mirror: np.ndarray) -> dict:
    """The parts of ``sum_j c_j seen_j + bias``, ``seen`` what the unit reads."""
    L = net.n_inputs
    return {"bias": np.full(seen.shape[:2], bias), "scene": seen[..., :L] @ c[:L],
            "memory": seen[..., L:] @ c[L:], "scene_mirror": seen[..., :L][..., mirror] @ c[:L]}


def network(task: str, spec: str):
    """``spec``'s network: a controller spec (``RUN@GEN``, a file), or ``initial:SEED``
    / ``initial-nearness:SEED``, an unevolved network of the default design drawn from
    ``default_rng(SEED)`` (Table 5.2, bounded outputs), with distance or nearness inputs
    (docs/networks.md, "Nearness inputs")."""
    kind, _, seed = spec.partition(":")
    if kind in ("initial", "initial-nearness"):
        inputs = "nearness" if kind == "initial-nearness" else "distance"
        cfg = EvolutionConfig(task=task, network=NetworkConfig(inputs=inputs))
        return genome_ops_for(cfg).initial(np.random.default_rng(int(seed)))
    return resolve(spec, n_inputs=get_task(task).n_inputs())[0]


def turn_sources(task: str, spec: str) -> dict:
    n_in = get_task(task).n_inputs()
    net = network(task, spec)
    kb, _ = resolve("kb", n_inputs=n_in)
    world = load_world(WORLD)
    robots, goals, seeds, focal_team = evaluation_games(world, WORLD, PAIRS, SEED)
    streams = []
    for a, b, out in recorded_chunks(world, robots, goals, seeds, focal_team, [net, kb],
                                     STEPS, GameOptions(task=task)):
        for i, g in enumerate(range(a, b)):
            n = min(WINDOW, int(out.results.steps[i]))
            for k in range(out.record.poses.shape[2]):
                if k % 2 == focal_team[g]:
                    x = np.ones((WINDOW, n_in))
                    x[:n] = out.record.inputs[i, :n, k]
                    cmd = np.zeros((WINDOW, 2))
                    cmd[:n] = out.record.commands[i, :n, k]
                    streams.append((x, n, cmd))
    inputs = np.stack([x for x, _, _ in streams], axis=1)  # (WINDOW, R, L)
    commands = np.stack([c for _, _, c in streams], axis=1)
    valid = np.zeros(inputs.shape[:2], dtype=bool)
    for r, (_, n, _) in enumerate(streams):
        valid[:n, r] = True
    acts = forward(net, inputs)
    N = net.n_neurons
    lo, ro = int(net.outputs[0]), int(net.outputs[1])
    # the pass again reproduces the commands as played (a check of the pass itself)
    replay_error = float(np.abs(acts[..., [lo, ro]] - commands)[valid].max())
    wl = net.weights[lo, :N] * net.mask[lo, :N]
    wr = net.weights[ro, :N] * net.mask[ro, :N]
    bias = (net.weights[ro, N] * net.mask[ro, N] - net.weights[lo, N] * net.mask[lo, N]) / 2
    mirror = mirror_index(n_in)
    # each output unit reads its own row (its delay): the parts of u_R / 2 and of -u_L / 2
    right = split(net, wr / 2, bias, view(acts, ro, int(net.delays[ro])), mirror)
    left = split(net, -wl / 2, 0.0, view(acts, lo, int(net.delays[lo])), mirror)
    parts = {k: right[k] + left[k] for k in right}
    s = parts["bias"] + parts["scene"] + parts["memory"]
    sign = 1.0 if np.mean(s[valid] > 0) >= 0.5 else -1.0
    row: dict = {"run": spec, "task": task, "robots": len(streams),
                 "left_share": round(float(np.mean(s[valid] > 0)), 3),
                 "replay_error": replay_error,
                 "at_rest_share": round(float(np.mean(
                     inputs[valid][:, get_task(task).nothing_sensed() == 1.0] == 1.0)), 3)}

    def put(prefix: str, p: dict) -> None:
        for name in ("bias", "scene", "memory"):
            v = sign * p[name][valid]
            row[f"{prefix}{name}_mean"] = round(float(v.mean()), 3)
            row[f"{prefix}{name}_sd"] = round(float(v.std()), 3)
        row[f"{prefix}scene_mirror"] = round(float(sign * p["scene_mirror"][valid].mean()), 3)

    put("", parts)
    c = (wr - wl) / 2
    internal = np.arange(net.n_inputs, N)
    internal = internal[(internal != lo) & (internal != ro)]
    t = int(internal[np.argmax(np.abs(c[internal]))])
    if abs(c[t]) >= 0.5 * np.abs(c).sum():  # one unit carries the steering: a turn unit
        wt = net.weights[t, :N] * net.mask[t, :N]
        tb = float(net.weights[t, N] * net.mask[t, N])
        tsign = np.sign(c[t])
        tp = split(net, wt * tsign, tb * tsign, view(acts, t, int(net.delays[t])), mirror)
        row["turn_unit"] = t
        row["turn_unit_delay"] = int(net.delays[t])
        row["turn_unit_share_of_c"] = round(float(abs(c[t]) / np.abs(c).sum()), 3)
        put("T_", tp)
    return row


def main(argv: list[str]) -> int:
    if len(argv) < 2:
        print("usage: turn_sources.py TASK CTRL [CTRL ...]", file=sys.stderr)
        return 2
    for spec in argv[1:]:
        print(json.dumps(turn_sources(argv[0], spec)), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
