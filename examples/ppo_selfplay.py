"""Train one shared policy for Capture the Flag by PPO self-play, and save it as an evbots
controller.

Every robot of every game is an agent of Stable-Baselines3's PPO
(:class:`evbots.envs.sb3.SelfPlayVecEnv`: ``--games`` games x 4 robots stepped in one
call), so one policy plays both teams, as the dissertation's one population does (5.3.3).
Rewards: +1 / -1 for a capture, plus ``--shaping`` times the change of the team's mode-1
fitness (eq 5.2-5.3). The policy is an MLP (``--hidden`` tanh units per layer, two layers)
from a robot's 150 inputs to its two wheel commands.

The trained policy is written to ``OUT/policy.npz`` (the weights) and ``OUT/policy.py``, a
controller file that evbots runs like any other (``python:OUT/policy.py:PPOPolicy``; its
action is the policy's mean, clipped to [-1, 1]; it holds the sha256 of the weights it was
exported with and refuses other ones), with ``OUT/training.json`` (the summary) and
``OUT/progress.csv`` (SB3's statistics per update; nothing is written elsewhere). An
``OUT`` that is a file or already holds an export is refused before training (exit 2)::

    python examples/ppo_selfplay.py --timesteps 2000000 --out ppo-run
    evbots evaluate python:ppo-run/policy.py:PPOPolicy --against kb --worlds test3

Needs the ``rl`` extra (``pip install 'evbots[rl]'``). See docs/rl.md, "Self-play".
A test runs it on a tiny budget (tests/envs/test_ppo_example.py).
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np

CONTROLLER = '''"""A PPO self-play policy (examples/ppo_selfplay.py): an MLP from a robot's
150 inputs to its two wheel commands, the weights in policy.npz beside this file."""

import numpy as np

from evbots.controllers.pinned import load_pinned_npz
from evbots.controllers.user import Controller

#: sha256 of the policy.npz exported with this file: other weights are refused.
WEIGHTS_SHA256 = "@WEIGHTS_SHA256@"
_W = load_pinned_npz(__file__, "policy.npz", WEIGHTS_SHA256)
LAYERS = [(_W[f"w{k}"], _W[f"b{k}"]) for k in range(int(_W["n_layers"]))]


def mlp_action(inputs):
    """The policy's mean action, clipped to [-1, 1]."""
    x = np.asarray(inputs, dtype=np.float32)
    for w, b in LAYERS[:-1]:
        x = np.tanh(w @ x + b)
    w, b = LAYERS[-1]
    return np.clip(w @ x + b, -1.0, 1.0)


class PPOPolicy(Controller):
    name = "ppo"

    def act(self, inputs):
        left, right = mlp_action(inputs)
        return float(left), float(right)
'''


def export(model, out: Path) -> None:
    """Write ``model``'s policy (SB3 ``MlpPolicy``, tanh layers) as OUT/policy.npz and
    OUT/policy.py."""
    import torch

    pol = model.policy
    layers = [m for m in pol.mlp_extractor.policy_net if isinstance(m, torch.nn.Linear)]
    layers.append(pol.action_net)
    arrays = {"n_layers": np.array(len(layers))}
    for k, lin in enumerate(layers):
        arrays[f"w{k}"] = lin.weight.detach().cpu().numpy().astype(np.float32)
        arrays[f"b{k}"] = lin.bias.detach().cpu().numpy().astype(np.float32)
    out.mkdir(parents=True, exist_ok=True)
    np.savez(out / "policy.npz", **arrays)
    (out / "policy.py").write_text(controller_file(out / "policy.npz"))


def controller_file(weights: Path) -> str:
    """The text of policy.py, pinned to the sha256 of ``weights`` (evbots.controllers.pinned)."""
    from evbots.controllers.pinned import sha256_of

    return CONTROLLER.replace("@WEIGHTS_SHA256@", sha256_of(weights))


#: What an export writes into OUT: an OUT holding any of them is refused before training.
EXPORT_FILES = ("policy.npz", "policy.py", "training.json", "progress.csv")


def out_refusal(out: Path) -> str:
    """Why ``--out`` cannot take the policy (a file, or an export already there), or ''."""
    if out.exists() and not out.is_dir():
        return f"--out {out}: is a file; give a directory for policy.npz and policy.py"
    taken = [n for n in EXPORT_FILES if (out / n).exists()]
    if taken:
        return f"--out {out}: already holds {', '.join(taken)}; choose another directory"
    return ""


def quiet_logger(out: Path):
    """SB3's logger writing its per-update statistics to OUT/progress.csv and nothing else.

    Without it, every ``learn()`` makes an empty ``$TMPDIR/SB3-<date>`` folder
    (``stable_baselines3.common.logger.configure`` with no folder)."""
    from stable_baselines3.common.logger import configure

    return configure(str(out), ["csv"])


def parse(argv: list[str] | None = None) -> argparse.Namespace:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--world", default="test3")
    p.add_argument("--games", type=int, default=64, help="games stepped at once (x4 agents)")
    p.add_argument("--max-steps", type=int, default=400)
    p.add_argument("--shaping", type=float, default=1.0)
    p.add_argument("--timesteps", type=int, default=1_000_000, help="agent-steps to train")
    p.add_argument("--n-steps", type=int, default=64, help="rollout steps per update")
    p.add_argument("--hidden", type=int, default=64)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--torch-threads", type=int, default=1,
                   help="torch's threads (1 is fastest on a loaded 2-core machine)")
    p.add_argument("--out", type=Path, required=True)
    p.add_argument("--json", action="store_true", help="print the summary as JSON")
    return p.parse_args(argv)


def make_model(args: argparse.Namespace):
    """SB3's PPO with a shared MlpPolicy on the self-play env of ``args``."""
    import torch
    from stable_baselines3 import PPO

    from evbots.envs.sb3 import SelfPlayVecEnv

    torch.set_num_threads(args.torch_threads)
    env = SelfPlayVecEnv(num_games=args.games, world=args.world, max_steps=args.max_steps,
                         shaping=args.shaping)
    env.seed(args.seed)
    n_envs = env.num_envs
    model = PPO("MlpPolicy", env, n_steps=args.n_steps,
                batch_size=min(4096, n_envs * args.n_steps), n_epochs=3,
                policy_kwargs={"net_arch": [args.hidden, args.hidden]}, seed=args.seed,
                device="cpu", verbose=0)
    return model


def main(argv: list[str] | None = None) -> int:
    args = parse(argv)
    refusal = out_refusal(args.out)
    if refusal:
        print(f"ppo_selfplay: {refusal}", file=sys.stderr)
        return 2
    model = make_model(args)
    model.set_logger(quiet_logger(args.out))
    wall, cpu = time.perf_counter(), time.process_time()
    model.learn(total_timesteps=args.timesteps)
    wall, cpu = time.perf_counter() - wall, time.process_time() - cpu
    export(model, args.out)
    summary = {"timesteps": int(model.num_timesteps), "wall_s": wall, "cpu_s": cpu,
               "steps_per_s": model.num_timesteps / wall, "games": args.games,
               "world": args.world, "out": str(args.out),
               "controller": f"python:{args.out / 'policy.py'}:PPOPolicy"}
    (args.out / "training.json").write_text(json.dumps(summary, indent=2) + "\n")
    if args.json:
        print(json.dumps(summary))
    else:
        print(f"{summary['timesteps']:,} agent-steps in {wall:.0f} s "
              f"({summary['steps_per_s']:,.0f}/s, {cpu:.0f} CPU-s); controller "
              f"{summary['controller']}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
