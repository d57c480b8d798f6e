"""Imitation learning with laser range finders (3.1, eq 3.1-3.7, Fig 3.4; docs/chapter3.md).

Three stages, each a pure function of its inputs and an explicit generator:

1. :func:`record_wanderer` -- the rule-based wanderer (3.1.2) drives ``record_robots``
   non-interacting robots for 50 steps in `maze`; every (scaled laser readings, wheel
   commands) pair is one training example ("all robot agent sensor readings and associated
   motor output speed commands were recorded", 3.1.2). **Decision**: the text says "50
   time steps in Maze World" and several robots; we record 10 robots, 500 examples.
2. :func:`train_perceptron` -- the single-hidden-layer perceptron of Fig 3.3 (7 inputs,
   sigmoid hidden units, two linear outputs, no biases as in eq 3.2) trained by the
   population-of-one greedy mutation search of 3.1.3 (below).
3. :func:`test_controllers` -- the rule-based, random and trained controllers each drive
   10 robots × 3 simulations in `empty` (100 steps), `maze` and `aggregate` (1000 steps)
   from the same starts (3.1.4); the metric is the distance travelled (path length).

The training search (3.1.3)
===========================

The chromosome ``c`` (eq 3.5) is the vector of the network's weights, in the row-major
order of its connection mask (hidden neurons come before the outputs, so this lists the
hidden weights ``wh`` and then the output weights ``wo``, as eq 3.5). The error of example
``j`` is ``E_j = Σ_m (y_m(x_j) − y_im(x_j))² / M`` (eq 3.6) and the training error ``E`` is
its mean over the training set. One *iteration* per presented example ("mutation occurred
after presentation of each example"):

* every element of ``c`` mutates independently with probability
  ``MutateProb = BaseMutateProb + HB · E_current / E_base`` (eq 3.7, capped at 1), where
  ``BaseMutateProb = 1 / len(c)`` (one weight on average), ``HB`` = 1, and ``E_base`` is
  the training error of the initial network ("the training error calculated at the first
  iteration");
* a mutated element moves by a normal draw ``N(0, σ)`` with ``σ`` fixed for the whole
  training, chosen so that the mean magnitude ``σ·√(2/π)`` is ``magnitude`` (3 %) of the
  mean initial weight magnitude ("between 1 % and 5 % of the weight magnitudes at the
  start of training");
* the mutant ``c'`` replaces ``c`` only if it is better (greedy).
  ``acceptance="example"`` (default): its error ``E_j`` (eq 3.6) on the example ``j``
  just presented is lower, with ``E_current`` of eq 3.7 still the set error. This is the
  reading under which the text's "mutation occurred after presentation of each example
  ... rather than after presentation of the full training set" has an effect, and which
  lets the search step "out of a local minimum with respect to one training example with
  ... a mutation that reduces error for another training example" (3.1.3).
  ``acceptance="set"``: its mean error over the whole training set is lower; then the
  presented example plays no part and the search is plain greedy descent on the set
  error, which converges on the least-squares compromise between the wanderer's two
  rules and, under the collision rule, travels about a third less in `maze` than its
  teacher (measured over 10 seeds in docs/chapter3.md, "Why the trained network did no
  better than random").

An *epoch* presents every example once, in recording order. The error curve holds the
training error before training and after every epoch.
"""

from __future__ import annotations

import json
import math
import time
from collections.abc import Callable
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any, Literal

import numpy as np

from evbots.experiments.single_robot import (
    Controller,
    Trajectory,
    random_starts,
    run_robots,
)
from evbots.experiments.wanderers import (
    NeuralController,
    RandomController,
    RuleBasedWanderer,
    laser_sensor,
)
from evbots.networks.files import save_network_json, save_population
from evbots.networks.genome import LINEAR, SIGMOID, STEP, Network
from evbots.networks.initial import perceptron
from evbots.simulation.params import IMMOBILISED_STEPS
from evbots.worlds import load_world

__all__ = [
    "CONTROLLERS",
    "TEST_WORLDS",
    "FeedForwardPlan",
    "ImitationConfig",
    "TrainResult",
    "record_wanderer",
    "run_imitation",
    "test_controllers",
    "train_perceptron",
]

#: Controllers compared in 3.1.4, in the order of Fig 3.4.
CONTROLLERS = ("rule_based", "random", "trained")
#: Test worlds of 3.1.4 and their run lengths (steps).
TEST_WORLDS = {"empty": 100, "maze": 1000, "aggregate": 1000}


@dataclass(frozen=True)
class ImitationConfig:
    """Every parameter of the imitation experiment (defaults: the dissertation's)."""

    #: Run seed; all randomness comes from generators derived from it.
    seed: int = 0
    #: World of the training record (3.1.2: Maze World).
    record_world: str = "maze"
    #: Robots recorded at once (non-interacting).
    record_robots: int = 10
    #: Steps recorded (3.1.2: 50).
    record_steps: int = 50
    #: Laser sensors in the fan (dissertation 3.1.1).
    n_sensors: int = 7
    #: Hidden sigmoid neurons of the perceptron (Fig 3.3 leaves it open).
    n_hidden: int = 8
    #: Initial weights U(-init_range, init_range): "small random numbers" (3.1.3).
    init_range: float = 0.5
    #: Epochs of training (one iteration per example per epoch).
    epochs: int = 200
    #: HB of eq 3.7 ("generally close to unity").
    hb: float = 1.0
    #: Mean mutation magnitude as a fraction of the mean initial |weight| (1-5 %).
    magnitude: float = 0.03
    #: Greedy acceptance on the presented example's error (3.1.3, docs/chapter3.md) or on
    #: the set error.
    acceptance: Literal["set", "example"] = "example"
    #: Robots per test simulation and simulations per world (3.1.4: 10 and 3).
    test_robots: int = 10
    test_simulations: int = 3
    #: Test worlds and steps (3.1.4).
    test_steps: dict[str, int] = field(default_factory=lambda: dict(TEST_WORLDS))

    def __post_init__(self) -> None:
        for name in (
            "record_robots",
            "record_steps",
            "n_sensors",
            "n_hidden",
            "test_robots",
            "test_simulations",
        ):
            if int(getattr(self, name)) < 1:
                raise ValueError(f"{name} must be at least 1, got {getattr(self, name)}")
        if self.epochs < 0:
            raise ValueError(f"epochs must be >= 0, got {self.epochs}")
        if not (self.init_range > 0 and self.magnitude > 0 and self.hb >= 0):
            raise ValueError("init_range and magnitude must be > 0 and hb >= 0")
        if self.acceptance not in ("set", "example"):
            raise ValueError(f"acceptance must be 'set' or 'example', got {self.acceptance!r}")
        for w, steps in self.test_steps.items():
            if int(steps) < 1:
                raise ValueError(f"test steps for {w!r} must be at least 1, got {steps}")


# ------------------------------------------------------------------------ generators
def _rng(seed: int, *stream: int) -> np.random.Generator:
    """The generator of one named stream of a run (``SeedSequence([seed, *stream])``)."""
    return np.random.default_rng([int(seed), *stream])


_STREAM_RECORD, _STREAM_INIT, _STREAM_TRAIN, _STREAM_TEST, _STREAM_RANDOM = 1, 2, 3, 4, 5


# ------------------------------------------------------------------------ stage 1
def record_wanderer(
    world_name: str, starts: np.ndarray, steps: int, n_sensors: int = 7
) -> tuple[np.ndarray, np.ndarray, Trajectory]:
    """Record the rule-based wanderer (3.1.2) from ``starts`` for ``steps`` steps.

    Returns ``(X, Y, trajectory)``: inputs ``X`` (steps · n, n_sensors), the scaled laser
    readings, and targets ``Y`` (steps · n, 2), the commands given, step-major.
    """
    world = load_world(world_name)
    sensor = laser_sensor(n_sensors)
    traj = run_robots(
        world, starts, sensor, RuleBasedWanderer(sensor.angles), steps, keep_readings=True
    )
    assert traj.readings is not None
    X = traj.readings.reshape(-1, n_sensors)
    Y = traj.commands.reshape(-1, 2)
    return X, Y, traj


# ------------------------------------------------------------------------ stage 2
@dataclass(frozen=True, eq=False)
class FeedForwardPlan:
    """A network without delays or feedback, evaluated on a whole training set at once.

    Neurons are grouped by depth (inputs 0; otherwise 1 + the largest depth of their
    sources); a group is computed as one matrix product ``A[:, :N] @ W[group, :N].T`` plus
    the biases, which is exact because W is 0.0 outside the mask. Same maths as the
    reference update (eq 3.2-3.4) up to the summation order (BLAS): the tests check
    agreement to 1e-12.
    """

    net: Network
    groups: tuple[np.ndarray, ...]
    positions: np.ndarray  # flat indices of the chromosome in W (eq 3.5 order)

    @classmethod
    def of(cls, net: Network) -> FeedForwardPlan:
        N, L = net.n_neurons, net.n_inputs
        if np.any(net.delays != 0):
            raise ValueError("a FeedForwardPlan needs a network without delays")
        if np.any(np.triu(net.mask[:, :N], k=0)):
            raise ValueError("a FeedForwardPlan needs a network without feedback")
        depth = np.zeros(N, dtype=np.int64)
        for n in range(L, N):
            src = net.sources(n)
            depth[n] = 1 + (depth[src].max() if src.size else 0)
        groups = tuple(np.flatnonzero(depth == d) for d in range(1, int(depth.max()) + 1))
        return cls(net, tuple(g for g in groups if g.size), np.flatnonzero(net.mask))

    def chromosome(self) -> np.ndarray:
        """``c`` of eq 3.5: the existing weights (and biases), a copy."""
        return self.net.weights.reshape(-1)[self.positions].copy()

    def network(self, c: np.ndarray) -> Network:
        """The network with chromosome ``c``."""
        w = np.zeros(self.net.weights.size)
        w[self.positions] = c
        return self.net.replace(weights=w.reshape(self.net.weights.shape))

    def outputs(self, c: np.ndarray, X: np.ndarray) -> np.ndarray:
        """Outputs (B, 2) of the network with chromosome ``c`` on inputs ``X`` (B, L)."""
        N, L = self.net.n_neurons, self.net.n_inputs
        W: np.ndarray = np.zeros(self.net.weights.size)
        W[self.positions] = c
        W = W.reshape(N, N + 1)
        A = np.zeros((X.shape[0], N))
        A[:, :L] = X
        types = self.net.types
        for g in self.groups:
            U = A @ W[g, :N].T + W[g, N]
            out = np.empty_like(U)
            for k, n in enumerate(g):
                kind = types[n]
                if kind == SIGMOID:
                    out[:, k] = 1.0 / (1.0 + np.exp(-U[:, k]))
                elif kind == LINEAR:
                    out[:, k] = U[:, k]
                elif kind == STEP:
                    out[:, k] = (U[:, k] > 0.0).astype(np.float64)
                else:
                    raise ValueError("radial units are not supported by FeedForwardPlan")
            A[:, g] = out
        return A[:, self.net.outputs]


def example_errors(Y_pred: np.ndarray, Y: np.ndarray) -> np.ndarray:
    """``E_j`` of eq 3.6 for every example: the mean over the M outputs of the squared error."""
    return ((Y_pred - Y) ** 2).mean(axis=1)


@dataclass(frozen=True, eq=False)
class TrainResult:
    """The outcome of :func:`train_perceptron`.

    Attributes:
        initial, network: the network before and after training.
        errors: training error (mean of eq 3.6) before training and after each epoch.
        iterations, accepted: mutation iterations run and mutants kept.
        sigma: the standard deviation of the mutation magnitudes.
    """

    initial: Network
    network: Network
    errors: list[float]
    iterations: int
    accepted: int
    sigma: float


def train_perceptron(
    X: np.ndarray,
    Y: np.ndarray,
    config: ImitationConfig,
    rng_init: np.random.Generator,
    rng_train: np.random.Generator,
    progress: Callable[[int, int], None] | None = None,
) -> TrainResult:
    """Train the Fig 3.3 perceptron on ``(X, Y)`` by the greedy search of 3.1.3 (eq 3.5-3.7).

    The search is described in the module docstring. Draws from ``rng_train`` per
    iteration: ``len(c)`` uniforms (which elements mutate), then ``len(c)`` normals.
    ``progress(epochs_done, epochs)`` is called after every epoch.
    """
    X = np.ascontiguousarray(X, dtype=np.float64)
    Y = np.ascontiguousarray(Y, dtype=np.float64)
    net0 = perceptron(
        rng_init, X.shape[1], config.n_hidden, bias=False, weight_range=config.init_range
    )
    plan = FeedForwardPlan.of(net0)
    c = plan.chromosome()
    n = c.size
    sigma = config.magnitude * float(np.abs(c).mean()) * math.sqrt(math.pi / 2.0)
    base_p = 1.0 / n
    e_ex = example_errors(plan.outputs(c, X), Y)
    e_cur = float(e_ex.mean())
    e_base = e_cur if e_cur > 0 else 1.0
    errors = [e_cur]
    iterations = accepted = 0
    for _epoch in range(config.epochs):
        for j in range(X.shape[0]):
            p = min(1.0, base_p + config.hb * e_cur / e_base)  # eq 3.7
            hit = rng_train.random(n) < p
            step = rng_train.normal(0.0, sigma, n)
            iterations += 1
            if not hit.any():
                continue
            c2 = np.where(hit, c + step, c)
            e2 = example_errors(plan.outputs(c2, X), Y)
            better = (e2[j] < e_ex[j]) if config.acceptance == "example" else (e2.mean() < e_cur)
            if better:
                c, e_ex, e_cur = c2, e2, float(e2.mean())
                accepted += 1
        errors.append(e_cur)
        if progress is not None:
            progress(_epoch + 1, config.epochs)
    return TrainResult(
        initial=net0,
        network=plan.network(c),
        errors=errors,
        iterations=iterations,
        accepted=accepted,
        sigma=sigma,
    )


# ------------------------------------------------------------------------ stage 3
def test_controllers(
    config: ImitationConfig,
    trained: Network,
    random_mean: float,
    random_std: float,
    progress: Callable[[int, int], None] | None = None,
) -> tuple[dict, dict]:
    """Run the three controllers of 3.1.4 in the test worlds from shared starts.

    ``progress(runs_done, runs)`` is called after each controller's run of a simulation.

    For each world, ``test_simulations`` sets of ``test_robots`` starts are drawn once
    (stream 4 of the seed, one generator per world and simulation) and used by every
    controller. The random controller draws from its own stream (5, per world and
    simulation).

    Returns:
        ``(distance, trajectories)``: ``distance[controller][world]`` is
        ``{"mean", "std", "values"}`` over all test robots (population std, ``ddof=0``),
        and ``trajectories[controller][world]`` the list of one :class:`Trajectory` per
        simulation.
    """
    sensor = laser_sensor(config.n_sensors)
    distance: dict[str, dict[str, dict]] = {c: {} for c in CONTROLLERS}
    trajectories: dict[str, dict[str, list[Trajectory]]] = {c: {} for c in CONTROLLERS}
    runs = len(config.test_steps) * config.test_simulations * len(CONTROLLERS)
    runs_done = 0
    for w_index, (world_name, steps) in enumerate(config.test_steps.items()):
        world = load_world(world_name)
        per: dict[str, list[Trajectory]] = {c: [] for c in CONTROLLERS}
        for sim in range(config.test_simulations):
            starts = random_starts(
                world, _rng(config.seed, _STREAM_TEST, w_index, sim), config.test_robots
            )
            controllers: dict[str, Controller] = {
                "rule_based": RuleBasedWanderer(sensor.angles),
                "random": RandomController(
                    random_mean, random_std, _rng(config.seed, _STREAM_RANDOM, w_index, sim)
                ),
                "trained": NeuralController(trained),
            }
            for name, ctrl in controllers.items():
                per[name].append(run_robots(world, starts, sensor, ctrl, int(steps)))
                runs_done += 1
                if progress is not None:
                    progress(runs_done, runs)
        for name in CONTROLLERS:
            d = np.concatenate([t.distance() for t in per[name]])
            distance[name][world_name] = {
                "mean": float(d.mean()),
                "std": float(d.std()),
                "values": d.tolist(),
            }
            trajectories[name][world_name] = per[name]
    return distance, trajectories


# ------------------------------------------------------------------------ the experiment
def run_imitation(
    config: ImitationConfig,
    out: str | Path | None = None,
    figures: bool = True,
    progress: Callable[[int, int, str], None] | None = None,
) -> dict:
    """The whole experiment of 3.1; write its files into ``out`` (if given).

    ``progress(done, total, phase)`` reports the training epochs (phase ``"training
    epochs"``), then the test runs (``"test runs"``: controllers x simulations x worlds).

    Files: ``summary.json`` (the returned summary), ``trained.evnet`` (binary genome
    format) and ``trained.json`` (JSON controller), ``initial.json``, ``config.json``, and
    with ``figures``: ``training_error.png``, ``distance_bars.png`` (Fig 3.4),
    ``paths.png`` and ``record.png``.

    Returns:
        ``{"distance": {controller: {world: {"mean", "std"}}}, "training_error": [...],
        ...}`` plus the record's size, the random controller's parameters, training
        counts, the mean and s.d. of each test robot's greatest distance from its start
        (``max_offset``, in), the fraction of test robots immobilised (blocked on
        ``IMMOBILISED_STEPS`` = 10 consecutive steps at some point, docs/motion.md) and wall
        times (seconds).
    """
    t0 = time.perf_counter()
    record_world = load_world(config.record_world)
    starts = random_starts(record_world, _rng(config.seed, _STREAM_RECORD), config.record_robots)
    X, Y, record = record_wanderer(
        config.record_world, starts, config.record_steps, config.n_sensors
    )
    t1 = time.perf_counter()
    result = train_perceptron(
        X,
        Y,
        config,
        _rng(config.seed, _STREAM_INIT),
        _rng(config.seed, _STREAM_TRAIN),
        progress=None if progress is None else (lambda d, n: progress(d, n, "training epochs")),
    )
    t2 = time.perf_counter()
    # 3.1.4: "normally distributed values around the mean of the robot agent speeds when
    # operating under the knowledge-based controller" in the world of the record: the
    # mean speed command (L + R) / 2 and the spread of the wheel commands.
    random_mean, random_std = float(Y.mean()), float(Y.std())
    distance, trajectories = test_controllers(
        config,
        result.network,
        random_mean,
        random_std,
        progress=None if progress is None else (lambda d, n: progress(d, n, "test runs")),
    )
    t3 = time.perf_counter()
    summary: dict[str, Any] = {
        "distance": {
            c: {w: {"mean": v["mean"], "std": v["std"]} for w, v in per.items()}
            for c, per in distance.items()
        },
        "training_error": result.errors,
        "acceptance": config.acceptance,
        "examples": int(X.shape[0]),
        "weights": int(result.network.n_weights),
        "iterations": result.iterations,
        "accepted": result.accepted,
        "mutation_sigma": result.sigma,
        "random_controller": {"mean": random_mean, "std": random_std},
        "max_offset": {
            c: {
                w: {"mean": float(np.mean(o)), "std": float(np.std(o))}
                for w, o in (
                    (w, np.concatenate([t.max_offset() for t in trs])) for w, trs in per.items()
                )
            }
            for c, per in trajectories.items()
        },
        "immobilised_fraction": {
            c: {
                w: float(
                    np.mean(
                        np.concatenate([t.longest_blocked_run() for t in trs]) >= IMMOBILISED_STEPS
                    )
                )
                for w, trs in per.items()
            }
            for c, per in trajectories.items()
        },
        "seconds": {"record": t1 - t0, "train": t2 - t1, "test": t3 - t2},
    }
    if out is not None:
        out = Path(out)
        out.mkdir(parents=True, exist_ok=True)
        save_population(out / "trained.evnet", [result.network])
        save_network_json(out / "trained.json", result.network)
        save_network_json(out / "initial.json", result.initial)
        (out / "config.json").write_text(json.dumps(asdict(config), indent=1) + "\n")
        if figures:
            # local: it loads matplotlib (2 s), needed only here
            from evbots.experiments import figures as figs

            figs.training_error_figure(result.errors, out / "training_error.png")
            figs.distance_bars_figure(summary["distance"], out / "distance_bars.png")
            figs.paths_figure(trajectories, out / "paths.png")
            figs.record_figure(record_world, record, out / "record.png")
        summary["seconds"]["total"] = time.perf_counter() - t0
        (out / "summary.json").write_text(json.dumps(summary, indent=1) + "\n")
    else:
        summary["seconds"]["total"] = time.perf_counter() - t0
    return summary
