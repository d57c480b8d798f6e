"""Train a linear team policy for Capture the Flag with CMA-ES on the Gymnasium vector env.

The policy maps a robot's 150 team-view inputs to its two wheel commands,
``tanh(W x + b)`` (W: 2 x 150, b: 2; 302 numbers), and is shared by both robots of the
learner's team (5.3.3). Each generation, CMA-ES (the ``cma`` library) proposes
``--popsize`` policies; every policy plays ``--episodes`` games against ``--opponent`` in
one vector environment (all policies on the same placements, half of the games as red and
half as green), and its score is its mean return: +1 / -1 for a capture, plus the
shaped mode-1 reward (eq 5.2-5.3) with weight ``--shaping``. Then the best policy plays a
final ``--eval-games`` games without shaping.

With ``--out OUT`` the best policy is written as ``OUT/policy.npz`` (W, b) and
``OUT/policy.py``, a controller file that evbots runs like any other
(``python:OUT/policy.py:CMAPolicy``), and ``OUT/training.json`` records the settings, the
training's CPU time and the final record::

    python examples/train_cma.py --generations 30 --popsize 16 --episodes 6 --out cma-run
    evbots evaluate python:cma-run/policy.py:CMAPolicy --against kb --worlds test3

See docs/rl.md, "Example: CMA-ES". A test runs it with a tiny budget
(tests/envs/test_example.py).
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path
from typing import Any

import cma
import numpy as np

from evbots.controllers.pinned import sha256_of
from evbots.envs import CaptureTheFlagVectorEnv

N_INPUTS, N_OUTPUTS = 150, 2
N_PARAMS = N_OUTPUTS * N_INPUTS + N_OUTPUTS

CONTROLLER = '''"""A linear CMA-ES policy (examples/train_cma.py): a robot's two wheel commands
tanh(W x + b) from its 150 inputs x, with W (2 x 150) and b (2) in policy.npz beside this
file."""

import numpy as np

from evbots.controllers.pinned import load_pinned_npz
from evbots.controllers.user import Controller

#: sha256 of the policy.npz exported with this file: other weights are refused.
WEIGHTS_SHA256 = "@WEIGHTS_SHA256@"
_P = load_pinned_npz(__file__, "policy.npz", WEIGHTS_SHA256)
W, B = _P["W"], _P["b"]


class CMAPolicy(Controller):
    name = "cma"

    def act(self, inputs):
        # einsum, as in training (train_cma.policy_actions): the same sums, bit for bit,
        # where W @ x rounds differently in the last bit.
        x = np.asarray(inputs, dtype=np.float64)
        left, right = np.tanh(np.einsum("i,oi->o", x, W) + B)
        return float(left), float(right)
'''


def policy_actions(params: np.ndarray, obs: np.ndarray) -> np.ndarray:
    """Actions ``(G, 2, 2)`` of per-game linear policies ``params (G, 302)`` from ``obs
    (G, 2, 150)``."""
    w = params[:, : N_OUTPUTS * N_INPUTS].reshape(-1, N_OUTPUTS, N_INPUTS)
    b = params[:, N_OUTPUTS * N_INPUTS:]
    return np.tanh(np.einsum("gri,goi->gro", obs, w) + b[:, None, :])


def play(env: CaptureTheFlagVectorEnv, params: np.ndarray, seeds: np.ndarray
         ) -> tuple[np.ndarray, np.ndarray]:
    """Play one game per row of ``params`` (game g on ``seeds[g]``); each game's return and
    winner code (-1 draw, 0 red, 1 green)."""
    obs, _ = env.reset(options={"seeds": seeds})
    returns = np.zeros(env.num_envs)
    winner = np.full(env.num_envs, -1, dtype=np.int8)
    live = np.ones(env.num_envs, dtype=bool)
    while live.any():
        obs, reward, term, trunc, info = env.step(policy_actions(params, obs))
        returns += np.where(live, reward, 0.0)
        ended = live & (term | trunc)
        winner[ended] = info["winner"][ended]
        live &= ~ended
    return returns, winner


def train(world: str = "test3", opponent: str = "kb", generations: int = 10,
          popsize: int = 8, episodes: int = 4, max_steps: int = 400, shaping: float = 1.0,
          sigma: float = 0.3, eval_games: int = 40, seed: int = 0) -> dict[str, Any]:
    """CMA-ES over linear policies; returns the history, the best policy and its record."""
    if episodes % 2:
        raise ValueError("--episodes must be even (half the games as red, half as green)")
    env = CaptureTheFlagVectorEnv(num_envs=popsize * episodes, world=world, opponent=opponent,
                                  team="alternate", max_steps=max_steps, shaping=shaping)
    es = cma.CMAEvolutionStrategy(np.zeros(N_PARAMS), sigma,
                                  {"popsize": popsize, "seed": seed + 1, "verbose": -9})
    rng = np.random.default_rng(seed)
    history = []
    for gen in range(generations):
        candidates = np.array(es.ask())
        # The same placements for every candidate: game e of each plays seed base + e.
        base = int(rng.integers(2**62))
        seeds = np.tile(base + np.arange(episodes), popsize)
        returns, _ = play(env, np.repeat(candidates, episodes, axis=0), seeds)
        score = returns.reshape(popsize, episodes).mean(axis=1)
        es.tell(list(candidates), list(-score))  # cma minimises
        history.append({"generation": gen, "best": float(score.max()),
                        "mean": float(score.mean())})
        print(f"generation {gen}: best {score.max():+.3f}, mean {score.mean():+.3f}",
              file=sys.stderr)
    best = np.asarray(es.result.xbest if es.result.xbest is not None else es.mean)
    final = CaptureTheFlagVectorEnv(num_envs=eval_games, world=world, opponent=opponent,
                                    team="alternate", max_steps=max_steps)
    seeds = int(rng.integers(2**62)) + np.arange(eval_games)
    _, winner = play(final, np.repeat(best[None], eval_games, axis=0), seeds)
    mine = np.arange(eval_games) % 2  # the learner's colour in game g
    record = {"wins": int((winner == mine).sum()), "draws": int((winner < 0).sum()),
              "losses": int(((winner >= 0) & (winner != mine)).sum())}
    return {"world": world, "opponent": opponent, "history": history, "evaluation": record,
            "policy": best}


def export(policy: np.ndarray, out: Path) -> None:
    """Write the 302 numbers of ``policy`` as OUT/policy.npz (W, b) and the controller file
    OUT/policy.py that plays them."""
    out.mkdir(parents=True, exist_ok=True)
    np.savez(out / "policy.npz", W=policy[: N_OUTPUTS * N_INPUTS].reshape(N_OUTPUTS, N_INPUTS),
             b=policy[N_OUTPUTS * N_INPUTS:])
    (out / "policy.py").write_text(controller_file(out / "policy.npz"))


def controller_file(weights: Path) -> str:
    """The text of policy.py, pinned to the sha256 of ``weights`` (evbots.controllers.pinned)."""
    return CONTROLLER.replace("@WEIGHTS_SHA256@", sha256_of(weights))


def out_refusal(out: Path | None) -> str:
    """Why ``--out`` cannot take the policy (a file, or a policy already there), or ''."""
    if out is None:
        return ""
    if out.exists() and not out.is_dir():
        return f"--out {out}: is a file; give a directory for policy.npz and policy.py"
    taken = [n for n in ("policy.npz", "policy.py", "training.json") if (out / n).exists()]
    if taken:
        return f"--out {out}: already holds {', '.join(taken)}; choose another directory"
    return ""


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--world", default="test3")
    ap.add_argument("--opponent", default="kb")
    ap.add_argument("--generations", type=int, default=10)
    ap.add_argument("--popsize", type=int, default=8)
    ap.add_argument("--episodes", type=int, default=4, help="games per policy (even)")
    ap.add_argument("--max-steps", type=int, default=400)
    ap.add_argument("--shaping", type=float, default=1.0)
    ap.add_argument("--sigma", type=float, default=0.3)
    ap.add_argument("--eval-games", type=int, default=40)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--out", type=Path, default=None,
                    help="write the best policy to OUT/policy.npz and the controller file "
                         "OUT/policy.py (class CMAPolicy), with OUT/training.json")
    ap.add_argument("--json", action="store_true", help="print the summary as JSON")
    a = ap.parse_args(argv)
    refusal = out_refusal(a.out)
    if refusal:
        print(f"train_cma: {refusal}", file=sys.stderr)
        return 2
    wall, cpu = time.perf_counter(), time.process_time()
    try:
        out = train(a.world, a.opponent, a.generations, a.popsize, a.episodes, a.max_steps,
                    a.shaping, a.sigma, a.eval_games, a.seed)
    except ValueError as exc:
        print(f"train_cma: {exc}", file=sys.stderr)
        return 2
    wall, cpu = time.perf_counter() - wall, time.process_time() - cpu
    policy = out.pop("policy")
    if a.out is not None:
        export(policy, a.out)
        settings = {k: (str(v) if isinstance(v, Path) else v) for k, v in vars(a).items()
                    if k not in ("out", "json")}
        out["controller"] = f"python:{a.out / 'policy.py'}:CMAPolicy"
        training = {"settings": settings, "games_played": a.generations * a.popsize
                    * a.episodes + a.eval_games, "wall_s": wall, "cpu_s": cpu,
                    "evaluation": out["evaluation"], "controller": out["controller"],
                    "history": out["history"]}
        (a.out / "training.json").write_text(json.dumps(training, indent=2) + "\n")
    if a.json:
        print(json.dumps(out, indent=2))
    else:
        e = out["evaluation"]
        print(f"best policy against {a.opponent} in {a.world}: {e['wins']} wins, "
              f"{e['draws']} draws, {e['losses']} losses")
    return 0


if __name__ == "__main__":
    sys.exit(main())
