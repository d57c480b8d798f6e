"""Tactile maze wandering with time-delay networks (3.2, eq 3.8-3.16; docs/chapter3.md).

Robots sense the world only through the five binary whiskers of dissertation 3.2 and are driven by
layered time-delay networks (3.2.1) whose weights evolve in a mutation-only (μ + λ)
scheme (eq 3.15) under the functional fitness of eq 3.16.

The network (3.2.1, Fig 3.8)
============================
:func:`evbots.networks.initial.time_delay_network` with the 5 whisker inputs, one hidden
layer of 6 sigmoid units and 2 linear outputs (left, right wheel; linear so that a wheel
can go backwards), every feedforward connection duplicated at delay levels t = 0 … 4
(the source's value t steps ago), a bias on every non-input unit, no recurrence: 5·6·5 +
6·2·5 + 8 = 218 evolvable weights (the text's best network has 220). Layers are labelled
m = 1 (input → hidden) and m = M = 2 (hidden → output); t is the delay level and s the
recurrence level (0 here; ``recurrence`` adds Elman/Jordan feedback).

Weight initialisation (eq 3.11)
    ``w = R · μ(m) · τ(t) · σ(s)``, R ~ U(−1, 1) per weight, with
    ``μ(m) = (M + 1 − m) / M`` (linearly decreasing, μ(1) = 1), ``τ(t) = exp(−t / λ_t)``
    and ``σ(s) = exp(−s / λ_s)`` (decreasing exponentials with maxima 1).
    **Decision**: λ_t = 2, λ_s = 1; biases take μ(m) (t = s = 0).

Mutation (eq 3.13, 3.14)
    The evolvable weights fall into the sub-matrices ``W_{m,t,s}`` of eq 3.8-3.9 (one per
    layer, delay level and recurrence level; **decision**: the biases of a layer form a
    sub-matrix of their own, N × 1). A weight of a sub-matrix of N × I entries mutates with
    probability ``Rate = Base_rate / (N · I)`` (eq 3.13, so about ``Base_rate`` mutations
    per sub-matrix; ``Base_rate`` = 1) by ``Δc = η · R · μ'(m) · τ'(t) · σ'(s)``, R ~ U(−1, 1)
    (eq 3.14); **decision**: μ', τ', σ' are the functions of eq 3.11 and η = 1 (chosen
    over 0.5, 1.5 and 2 on 5-10 seeds: the fewest robots immobilised in long runs).

Selection (eq 3.15)
    The population (n individuals) is ordered fittest first; with ``m = n / 4``:
    ``P(k) = {p_1 … p_m} ∪ {p'_1 … p'_m} ∪ {p_{m+1} … p_{n−m−1}} ∪ {p_1(k − 2)}``: the m
    fittest unchanged, mutants of the m fittest, the fittest remaining members, and the
    fittest individual of two generations back (n-elitism). **Decision**: the text says
    "the remainder ... is made up of the fittest remaining members" and the scheme is a
    greedy (μ + λ)-EA that replaces 25 %; eq 3.15 as printed indexes the third set from
    2m + 1, which would drop ranks m + 1 … 2m instead of the worst; we follow the words.
    In the first generation, where no k − 2 exists, the next fittest member takes its
    place. Every individual is evaluated afresh in every generation (the starts change),
    which is why the fittest of two generations back is worth keeping.

Fitness (eq 3.16)
    ``F = k1 · total_curve_length + k2 · net_offset + k3 · max_offset − k4 · stuck`` with
    k1 = 0, k2 = 20, k3 = 20, k4 = 50, averaged over 3 simulations of 40 steps from random
    starts in `maze` (the same starts for every individual of a generation).
    **Decisions**: lengths are in units of the world's greatest dimension D (120 in for
    `maze`), so that the stuck penalty of 50 weighs against offsets of about one world
    width (40 steps at 4 in/s are 160 in, "travel from one side of the environment to the
    other without time for a return trip"); ``stuck`` is 1 if the robot was blocked on
    ``stuck_steps`` = 5 consecutive steps at some point (the 10 of docs/motion.md would be a
    quarter of the run), else 0. Higher fitness is better.

Randomness: generation g draws its starts from ``SeedSequence([seed, 11, g])`` and its
mutations from ``[seed, 12, g]``; the initial population from ``[seed, 10]``. A run is a
pure function of its configuration; it is fast (see docs/chapter3.md), so it is not
checkpointed.
"""

from __future__ import annotations

import json
import math
import time
from collections.abc import Callable
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from evbots.experiments.single_robot import Trajectory, random_starts, run_robots
from evbots.experiments.wanderers import NeuralController, whisker_sensor
from evbots.networks.files import save_network_json, save_population
from evbots.networks.genome import LINEAR, Network
from evbots.networks.initial import TimeDelayNetwork, time_delay_network
from evbots.simulation.params import IMMOBILISED_STEPS
from evbots.worlds import load_world
from evbots.worlds.world import World

__all__ = [
    "Chromosomes",
    "TactileConfig",
    "evaluate_population",
    "fitness_of",
    "mutate_chromosomes",
    "next_generation",
    "run_tactile",
    "scale_function",
]

_STREAM_INIT, _STREAM_STARTS, _STREAM_MUTATE, _STREAM_FINAL, _STREAM_LONG = 10, 11, 12, 13, 14


@dataclass(frozen=True)
class TactileConfig:
    """Every parameter of the tactile experiment (defaults: the dissertation's)."""

    #: Run seed.
    seed: int = 0
    #: Generations of evolution (3.2.3: 350).
    generations: int = 350
    #: Population size n (3.2.3: 20 to 100 work).
    population: int = 40
    #: Fraction m / n mutated and replaced each generation (3.2.3: 1/4).
    replace_fraction: float = 0.25
    #: Evolution world.
    world: str = "maze"
    #: Simulations averaged per fitness evaluation and their length (3.2.3: 3 × 40).
    simulations: int = 3
    steps: int = 40
    #: Hidden layer sizes (3.2.1: 1-3 layers of 5-10 units), delay levels T (2-4) and
    #: recurrence levels S.
    hidden: tuple[int, ...] = (6,)
    delays: int = 4
    recurrence: int = 0
    #: eq 3.11 / 3.14 scale functions: decay lengths of τ(t) and σ(s).
    tau_decay: float = 2.0
    sigma_decay: float = 1.0
    #: eq 3.13 Base_rate (a whole number) and eq 3.14 step size η.
    base_rate: int = 1
    eta: float = 1.0
    #: eq 3.16 weights (k4 is the stuck penalty, subtracted).
    k1: float = 0.0
    k2: float = 20.0
    k3: float = 20.0
    k4: float = 50.0
    #: Consecutive blocked steps that count as stuck in eq 3.16.
    stuck_steps: int = 5
    #: Fresh validation simulations (and their length) on which the candidates (the final
    #: population and the fittest individual of every generation) are ranked to pick the
    #: best controller.
    final_simulations: int = 10
    final_steps: int = 200
    #: Long runs of the best controller (Fig 3.9): worlds and steps.
    long_worlds: tuple[str, ...] = ("maze", "maze", "maze")
    long_steps: int = 1000
    #: Robots of the wandering statistics of the best controller (1000 steps each).
    stats_robots: int = 30

    def __post_init__(self) -> None:
        for name in ("generations", "population", "simulations", "steps", "base_rate",
                     "stuck_steps", "final_simulations", "final_steps", "long_steps",
                     "stats_robots"):
            if int(getattr(self, name)) < 1:
                raise ValueError(f"{name} must be at least 1, got {getattr(self, name)}")
        m = int(round(self.population * self.replace_fraction))
        if m < 1 or self.population < 2 * m + 1:
            raise ValueError(f"population {self.population} with replace fraction "
                             f"{self.replace_fraction:g} leaves no room for eq 3.15 "
                             "(need n >= 2m + 1 with m = round(n · fraction) >= 1)")
        if not self.hidden or min(self.hidden) < 1 or self.delays < 0 or self.recurrence < 0:
            raise ValueError("hidden layers must be non-empty; delays and recurrence >= 0")
        if not (self.eta > 0 and self.tau_decay > 0 and self.sigma_decay > 0):
            raise ValueError("eta, tau_decay and sigma_decay must be > 0")

    @property
    def n_replaced(self) -> int:
        """m of eq 3.15."""
        return int(round(self.population * self.replace_fraction))


def _rng(seed: int, *stream: int) -> np.random.Generator:
    return np.random.default_rng([int(seed), *stream])


# ------------------------------------------------------------------------ eq 3.11, 3.14
def scale_function(n_layers: int, tau_decay: float,
                   sigma_decay: float) -> Callable[[int, int, int], float]:
    """``μ(m) · τ(t) · σ(s)`` of eq 3.11 (and μ' τ' σ' of eq 3.14), see the module doc."""
    def scale(m: int, t: int, s: int) -> float:
        mu = (n_layers + 1 - m) / n_layers
        return mu * math.exp(-t / tau_decay) * math.exp(-s / sigma_decay)
    return scale


@dataclass(frozen=True, eq=False)
class Chromosomes:
    """The chromosome layout of one layered time-delay architecture (eq 3.12).

    Attributes:
        template: the :class:`TimeDelayNetwork` (labels and fixed delay-line weights).
        positions: flat indices into W of the evolvable weights, row-major (eq 3.12).
        scale: (g,) ``μ(m) τ(t) σ(s)`` of each weight (eq 3.11, 3.14).
        rate: (g,) mutation probability of each weight (eq 3.13).
        group: (g,) index of each weight's sub-matrix ``W_{m,t,s}`` (biases apart).
    """

    template: TimeDelayNetwork
    positions: np.ndarray
    scale: np.ndarray
    rate: np.ndarray
    group: np.ndarray

    @classmethod
    def of(cls, config: TactileConfig, rng: np.random.Generator) -> Chromosomes:
        """Build the architecture of ``config`` (its random weights are not used)."""
        n_layers = len(config.hidden) + 1
        scale = scale_function(n_layers, config.tau_decay, config.sigma_decay)
        tdn = time_delay_network(rng, 5, config.hidden, n_delays=config.delays,
                                 recurrence=config.recurrence, output_type=LINEAR,
                                 bias=True, weight_scale=scale)
        net = tdn.network
        N = net.n_neurons
        positions = np.flatnonzero(tdn.evolvable)
        rows, cols = np.unravel_index(positions, tdn.evolvable.shape)
        m = tdn.level_m[rows, cols].astype(np.int64)
        t = tdn.level_t[rows, cols].astype(np.int64)
        s = tdn.level_s[rows, cols].astype(np.int64)
        bias = (cols == N).astype(np.int64)
        keys = np.stack([m, t, s, bias], axis=1)
        _, group, counts = np.unique(keys, axis=0, return_inverse=True, return_counts=True)
        group = group.reshape(-1)
        rate = np.minimum(1.0, config.base_rate / counts[group])
        sc = np.array([scale(int(a), int(b), int(c)) for a, b, c in zip(m, t, s, strict=True)])
        return cls(tdn, positions, sc, rate, group)

    @property
    def size(self) -> int:
        """g, the number of evolvable weights."""
        return int(self.positions.size)

    def initial(self, rng: np.random.Generator, n: int) -> np.ndarray:
        """``n`` chromosomes drawn by eq 3.11: ``R · μ(m) τ(t) σ(s)``, (n, g)."""
        return rng.uniform(-1.0, 1.0, size=(n, self.size)) * self.scale

    def network(self, c: np.ndarray) -> Network:
        """The network of chromosome ``c`` (fixed delay-line weights kept)."""
        w = self.template.network.weights.copy().reshape(-1)
        w[self.positions] = c
        return self.template.network.replace(weights=w.reshape(self.template.network.weights.shape))

    def tdn(self, c: np.ndarray) -> TimeDelayNetwork:
        """The :class:`TimeDelayNetwork` of chromosome ``c`` (for drawings)."""
        t = self.template
        return TimeDelayNetwork(self.network(c), t.layer, t.level_m, t.level_t, t.level_s,
                                t.evolvable)


def mutate_chromosomes(layout: Chromosomes, parents: np.ndarray, eta: float,
                       rng: np.random.Generator) -> np.ndarray:
    """Mutants of ``parents`` (k, g) by eq 3.13-3.14.

    Draws: (k, g) uniforms for P (weight mutates iff u < Rate), then (k, g) uniforms for R.
    """
    parents = np.atleast_2d(parents)
    p = rng.random(parents.shape) < layout.rate
    r = rng.uniform(-1.0, 1.0, size=parents.shape)
    return parents + eta * r * p * layout.scale


# ------------------------------------------------------------------------ eq 3.16
def fitness_of(traj: Trajectory, world: World, config: TactileConfig) -> np.ndarray:
    """eq 3.16 of every robot of a run, (n,). Lengths in units of the world's greatest
    dimension; ``stuck`` = blocked on ``stuck_steps`` consecutive steps at some point."""
    D = world.greatest_dimension
    stuck = traj.longest_blocked_run() >= config.stuck_steps
    return (config.k1 * traj.distance() / D + config.k2 * traj.net_offset() / D
            + config.k3 * traj.max_offset() / D - config.k4 * stuck)


def evaluate_population(layout: Chromosomes, chromosomes: np.ndarray, world: World,
                        starts: np.ndarray, config: TactileConfig,
                        steps: int | None = None) -> np.ndarray:
    """Mean eq 3.16 fitness of each chromosome over the simulations ``starts`` (S, 3), (P,).

    All P · S robots run in one batch: robot ``i · S + s`` runs chromosome i from start s
    (whiskers, network and motion compiled and batched, :func:`run_robots`).
    """
    P, S = chromosomes.shape[0], starts.shape[0]
    nets = [layout.network(c) for c in chromosomes]
    ctrl = NeuralController(nets, robot_net=np.repeat(np.arange(P), S))
    all_starts = np.tile(starts, (P, 1))
    traj = run_robots(world, all_starts, whisker_sensor, ctrl, steps or config.steps)
    return fitness_of(traj, world, config).reshape(P, S).mean(axis=1)


# ------------------------------------------------------------------------ eq 3.15
def next_generation(ranked: np.ndarray, mutants: np.ndarray,
                    elder: np.ndarray | None) -> np.ndarray:
    """eq 3.15: ``ranked`` (n, g) fittest first, ``mutants`` (m, g) of ``ranked[:m]``,
    ``elder`` the fittest of two generations back (None in the first generation)."""
    n, m = ranked.shape[0], mutants.shape[0]
    rest = ranked[m:n - m - 1] if elder is not None else ranked[m:n - m]
    parts = [ranked[:m], mutants, rest] + ([elder[None, :]] if elder is not None else [])
    out = np.concatenate(parts, axis=0)
    assert out.shape == ranked.shape
    return out


# ------------------------------------------------------------------------ the experiment
@dataclass
class _History:
    best: list[float] = field(default_factory=list)
    mean: list[float] = field(default_factory=list)
    worst: list[float] = field(default_factory=list)


def _contact_window(traj: Trajectory, tol: float = 0.02) -> dict | None:
    """A clean wall encounter of robot 0 (Fig 3.10), as step indices, or None.

    ``contact``: a step with some whisker on after at least 3 steps with none;
    ``released``: the first step after it with every whisker off again; ``settled``: the
    first step from ``released`` on from which the commands change by less than ``tol``
    on both wheels for 2 steps, with no new contact before it. ``start`` / ``end`` frame
    the close-up (3 steps before contact, 4 after settling). The first encounter in which
    the robot backs up (mean wheel command < 0) while in contact is preferred, as in
    Fig 3.10; otherwise the first clean encounter.
    """
    assert traj.readings is not None
    on = np.asarray(traj.readings[:, 0, :].any(axis=1))
    cmds = np.clip(traj.commands[:, 0, :], -1.0, 1.0)
    T = on.size
    first = None
    for t in range(3, T - 10):
        if not on[t] or on[t - 3:t].any():
            continue
        u = t
        while u < T and on[u]:
            u += 1
        v = u
        while v < T - 2 and not (np.abs(cmds[v] - cmds[v - 1]).max() < tol
                                 and np.abs(cmds[v + 1] - cmds[v]).max() < tol):
            v += 1
        if v >= T - 2 or on[u:v + 1].any():
            continue
        win = {"start": t - 3, "contact": t, "released": u, "settled": v,
               "end": min(v + 4, T)}
        if cmds[t:u].mean(axis=1).min() < 0.0:
            return win
        first = first or win
    return first


def run_tactile(config: TactileConfig, out: str | Path | None = None,
                figures: bool = True,
                progress: Callable[[int, float], None] | None = None) -> dict:
    """Evolve the tactile wanderer of 3.2 and write its files into ``out`` (if given).

    Files: ``best.evnet`` and ``best.json`` (the best controller), ``initial.json`` (the
    generation-0 network it descends from), ``population.evnet`` (the final population),
    ``summary.json``, ``config.json``; with ``figures``: ``fitness.png``, ``network.png``
    (Fig 3.8), ``long_runs.png`` (Fig 3.9), ``wall_encounter.png`` (Fig 3.10).
    ``progress(generation, best)`` is called after each generation.

    Returns:
        The summary: ``fitness_best`` / ``fitness_mean`` / ``fitness_worst`` per
        generation, ``best`` (path of ``best.json`` or None), the final ranking fitness,
        long-run and wandering statistics, and wall times (seconds).
    """
    t0 = time.perf_counter()
    world = load_world(config.world)
    layout = Chromosomes.of(config, _rng(config.seed, _STREAM_INIT, 0))
    pop = layout.initial(_rng(config.seed, _STREAM_INIT, 1), config.population)
    origin = np.arange(config.population)  # generation-0 ancestor of each individual
    initial_pop = pop.copy()
    hist = _History()
    elders: list[np.ndarray] = []
    elder_origins: list[np.ndarray] = []
    m = config.n_replaced
    fit = np.zeros(config.population)
    for g in range(config.generations):
        starts = random_starts(world, _rng(config.seed, _STREAM_STARTS, g), config.simulations)
        fit = evaluate_population(layout, pop, world, starts, config)
        order = np.argsort(-fit, kind="stable")
        hist.best.append(float(fit[order[0]]))
        hist.mean.append(float(fit.mean()))
        hist.worst.append(float(fit[order[-1]]))
        elders.append(pop[order[0]].copy())
        elder_origins.append(origin[order[0]:order[0] + 1].copy())
        if progress is not None:
            progress(g, hist.best[-1])
        if g == config.generations - 1:
            break
        ranked, ranked_origin = pop[order], origin[order]
        mutants = mutate_chromosomes(layout, ranked[:m], config.eta,
                                     _rng(config.seed, _STREAM_MUTATE, g))
        elder = elders[-2] if len(elders) >= 2 else None
        pop = next_generation(ranked, mutants, elder)
        origin = next_generation(ranked_origin[:, None], ranked_origin[:m, None],
                                 None if elder is None else elder_origins[-2])[:, 0]
    t1 = time.perf_counter()

    # Pick the best controller on fresh, longer validation runs (the evolution's fitness
    # is a 3-run, 40-step average with new starts every generation, hence noisy, and a
    # short run cannot show a rare way of getting stuck). Candidates: the final population
    # and the fittest individual of every generation.
    candidates = np.concatenate([pop, np.array(elders)], axis=0)
    cand_origin = np.concatenate([origin, np.concatenate(elder_origins)])
    final_starts = random_starts(world, _rng(config.seed, _STREAM_FINAL),
                                 config.final_simulations)
    final_fit = evaluate_population(layout, candidates, world, final_starts, config,
                                    steps=config.final_steps)
    best_i = int(np.argmax(final_fit))
    best_c = candidates[best_i]
    best_net = layout.network(best_c)
    before_c = initial_pop[cand_origin[best_i]]
    best_generation = (config.generations - 1 if best_i < config.population
                       else best_i - config.population)

    # Long runs (Fig 3.9) and wandering statistics of the best controller.
    long_runs = []
    for k, wname in enumerate(config.long_worlds):
        w = load_world(wname)
        st = random_starts(w, _rng(config.seed, _STREAM_LONG, k), 1)
        ctrl = NeuralController(best_net)
        traj = run_robots(w, st, whisker_sensor, ctrl, config.long_steps, keep_readings=True)
        long_runs.append((w, traj))
    stats_starts = random_starts(world, _rng(config.seed, _STREAM_LONG, 99), config.stats_robots)
    stats = run_robots(world, stats_starts, whisker_sensor, NeuralController(best_net),
                       config.long_steps)
    t2 = time.perf_counter()

    lb = stats.longest_blocked_run()
    summary: dict[str, Any] = {
        "fitness_best": hist.best,
        "fitness_mean": hist.mean,
        "fitness_worst": hist.worst,
        "best": None,
        "best_validation_fitness": float(final_fit[best_i]),
        "best_from_generation": int(best_generation),
        "weights": layout.size,
        "wandering": {
            "robots": config.stats_robots,
            "steps": config.long_steps,
            "distance_mean": float(stats.distance().mean()),
            "max_offset_mean": float(stats.max_offset().mean()),
            "blocked_fraction": float(stats.blocked.mean()),
            "longest_blocked_run_max": int(lb.max()),
            "immobilised_fraction": float(np.mean(lb >= IMMOBILISED_STEPS)),
        },
        "long_runs": [{"world": w.name, "distance": float(t.distance()[0]),
                       "blocked_steps": int(t.blocked.sum()),
                       "longest_blocked_run": int(t.longest_blocked_run()[0])}
                      for w, t in long_runs],
        "seconds": {"evolution": t1 - t0, "after": t2 - t1},
    }
    window = None
    for w, t in long_runs:
        win = _contact_window(t)
        if win is not None:
            window = (w, t, win)
            summary["wall_encounter"] = {
                "world": w.name, **win,
                "moves_in_contact": win["released"] - win["contact"],
                "moves_after_contact_before_steady": win["settled"] - win["released"]}
            break
    if out is not None:
        out = Path(out)
        out.mkdir(parents=True, exist_ok=True)
        save_population(out / "best.evnet", [best_net])
        save_network_json(out / "best.json", best_net)
        save_network_json(out / "initial.json", layout.network(before_c))
        save_population(out / "population.evnet", [layout.network(c) for c in pop])
        (out / "config.json").write_text(json.dumps(asdict(config), indent=1) + "\n")
        summary["best"] = str(out / "best.json")
        if figures:
            # local: it loads matplotlib (2 s), needed only here
            from evbots.experiments import figures as figs

            figs.fitness_figure(hist.best, hist.mean, hist.worst, out / "fitness.png")
            figs.time_delay_network_figure(
                [(layout.tdn(before_c), "(a) before evolution (generation 0 ancestor)"),
                 (layout.tdn(best_c), f"(b) after evolution (best controller, generation "
                                      f"{best_generation} of {config.generations})")],
                out / "network.png")
            figs.long_runs_figure(
                [(w, t.poses, f"run {k + 1} in {w.name}: {t.steps} steps, "
                  f"{t.distance()[0]:.0f} in travelled, blocked {int(t.blocked.sum())} steps")
                 for k, (w, t) in enumerate(long_runs)], out / "long_runs.png")
            if window is not None:
                w, t, win = window
                a, z = win["start"], win["end"]
                readings = t.readings
                assert readings is not None  # the encounter was found in them
                # pose p is where command p was given: in contact iff its readings were on
                contact = np.asarray(readings[a:z + 1, 0, :].any(axis=1)) if z < t.steps else \
                    np.concatenate([readings[a:z, 0, :].any(axis=1), [False]])
                figs.wall_encounter_figure(
                    w, t.poses[a:z + 1, 0, :], contact[:z + 1 - a], win["released"] - a,
                    win["settled"] - a,
                    out / "wall_encounter.png",
                    title=f"Wall encounter in {w.name}, steps {a}-{z}:\n"
                          f"{win['released'] - win['contact']} move(s) in contact, "
                          f"{win['settled'] - win['released']} after it before the "
                          "commands are steady")
        summary["seconds"]["total"] = time.perf_counter() - t0
        (out / "summary.json").write_text(json.dumps(summary, indent=1) + "\n")
    else:
        summary["seconds"]["total"] = time.perf_counter() - t0
    return summary

