"""An OpenAI-style evolution strategy on the bimodal fitness (Salimans et al. 2017; not the
dissertation's method; docs/evolution.md, "An evolution strategy on the same fitness").

With ``optimizer = "es"`` a run searches the **values of the existing weights and biases**
of one fixed network, generation 0's individual 0 (Table 5.2's initial network): its
neurons, unit types, delays, outputs and connection mask never change, only the float64
vector θ of the weights at the mask's entries (row-major, the order of
:meth:`evbots.evolution.genomes.NetworkOps.pack`) moves. The population plays the same
tournaments and is scored by the same bimodal fitness F (eq 5.1-5.3) as the GA's; only the
step from a scored generation to the next differs. It is a control: if the ES, on the same
F and the same games, also loses to ``kb``, the metric is what fails, not the GA.

Generation g's population of P (odd) individuals, in index order::

    0          θ                      the centre (it plays, and can be the generation's best)
    2j + 1     θ + σ·ε_j              j = 0 … (P - 1)/2 - 1, ε_j ~ N(0, I)
    2j + 2     θ - σ·ε_j              antithetic: the exact mirror of 2j + 1 about θ

with ε drawn from ``generator(seed, Purpose.ES_NOISE, g)`` (:mod:`evbots.evolution.seeds`),
so no generator state is carried between generations. The update after generation g:

1. fitness shaping: centred ranks over the P - 1 perturbed individuals, s_i =
   rank_i / (P - 2) - 1/2 in [-1/2, 1/2], higher F a higher rank; individuals of equal F
   (and, with ``fitness.ties = "mode1"``, equal F₁) share their mean rank, so their
   perturbations weigh the same;
2. gradient estimate ĝ = Σ_i s_i ε_i / (n σ), n = P - 1, ε_i the signed perturbation of
   individual i (ε_j for 2j + 1, -ε_j for 2j + 2); the centre does not enter it;
3. ĝ ← ĝ - λ θ (``es.weight_decay``, 0 by default);
4. θ ← θ + α · Adam(ĝ) (β₁ = 0.9, β₂ = 0.999, ε = 1e-8, bias-corrected, the form of
   Salimans et al.'s code), or θ ← θ + α ĝ with ``es.step = "sgd"``. Higher F is better:
   the step ascends.

The state carried between generations, :class:`ESState` (θ, Adam's moments m and v, the
count of steps t), is part of the checkpoint, so a resumed run equals an uninterrupted one.

pycma is not used: its default generator is NumPy's global random state (evbots derives
every draw from the run seed, docs/limits.md), and full CMA-ES keeps an n x n covariance,
O(n²) memory and time in the ~7,000 weights of a Table 5.2 network.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Protocol

import numpy as np

from evbots.evolution.ga import Population
from evbots.evolution.seeds import Purpose, generator

__all__ = ["ESState", "ParameterOps", "perturbations", "population_parameters",
           "centred_ranks", "es_gradient", "es_step", "es_population", "BETA1", "BETA2",
           "ADAM_EPS"]

#: Adam's constants (Kingma & Ba 2015; the defaults of Salimans et al.'s code).
BETA1, BETA2, ADAM_EPS = 0.9, 0.999, 1e-8


class ParameterOps(Protocol):
    """What the ES needs of genomes beyond :class:`~evbots.evolution.genomes.GenomeOps`:
    a genome's weights as a vector, and the genome with other values in the same places."""

    def parameters(self, genome: Any) -> np.ndarray: ...

    def with_parameters(self, genome: Any, values: np.ndarray) -> Any: ...


def _ro(a: np.ndarray) -> np.ndarray:
    out = np.array(a, dtype=np.float64)
    out.flags.writeable = False
    return out


@dataclass(frozen=True, eq=False)
class ESState:
    """The evolution strategy between generations.

    Attributes:
        theta: (n,) float64, the centre θ: the weights of the next generation's individual 0.
        m: (n,) float64, Adam's first moment (zeros with step sgd).
        v: (n,) float64, Adam's second moment (zeros with step sgd).
        t: the number of updates made so far.
    """

    theta: np.ndarray
    m: np.ndarray
    v: np.ndarray
    t: int = 0

    def __post_init__(self) -> None:
        for name in ("theta", "m", "v"):
            object.__setattr__(self, name, _ro(getattr(self, name)))
            if getattr(self, name).shape != self.theta.shape or self.theta.ndim != 1:
                raise ValueError(f"ESState.{name} must be a vector the length of theta")
        object.__setattr__(self, "t", int(self.t))

    @classmethod
    def start(cls, theta: np.ndarray) -> ESState:
        """The state before the first update: θ, zero moments."""
        zeros = np.zeros(np.shape(theta))
        return cls(theta=theta, m=zeros, v=zeros, t=0)

    def equals(self, other: ESState) -> bool:
        return self.t == other.t and all(np.array_equal(getattr(self, f), getattr(other, f))
                                         for f in ("theta", "m", "v"))


def pairs_of(population_size: int) -> int:
    """Antithetic pairs in a population of ``population_size`` (odd: 1 + 2 · pairs)."""
    if population_size < 3 or population_size % 2 == 0:
        raise ValueError(f"the es population must be odd and >= 3, got {population_size}")
    return (population_size - 1) // 2


def perturbations(seed: int, generation: int, pairs: int, dim: int) -> np.ndarray:
    """(pairs, dim) standard normal ε of generation ``generation`` (``Purpose.ES_NOISE``)."""
    return generator(seed, Purpose.ES_NOISE, generation).standard_normal((pairs, dim))


def population_parameters(theta: np.ndarray, eps: np.ndarray, sigma: float) -> np.ndarray:
    """(1 + 2 · pairs, n): θ, then θ + σε_j and θ - σε_j for every pair j (module docstring)."""
    rows = np.empty((1 + 2 * eps.shape[0], theta.shape[0]))
    rows[0] = theta
    rows[1::2] = theta + sigma * eps
    rows[2::2] = theta - sigma * eps
    return rows


def centred_ranks(fitness: np.ndarray, tie_key: np.ndarray | None = None) -> np.ndarray:
    """Centred ranks in [-1/2, 1/2] (higher fitness, higher rank); equal (fitness,
    tie_key) share their mean rank. ``tie_key`` orders equal fitnesses (F₁ of
    ``fitness.ties = "mode1"``)."""
    fitness = np.asarray(fitness, dtype=np.float64)
    n = fitness.shape[0]
    if n < 2:
        raise ValueError("centred ranks need at least two values")
    keys = [fitness] if tie_key is None else [np.asarray(tie_key, np.float64), fitness]
    order = np.lexsort(keys)  # ascending; the last key is the primary one
    ordered = np.stack([k[order] for k in keys])
    starts = np.flatnonzero(np.r_[True, np.any(ordered[:, 1:] != ordered[:, :-1], axis=0)])
    ends = np.r_[starts[1:], n]
    ranks = np.empty(n)
    for a, b in zip(starts, ends, strict=True):
        ranks[order[a:b]] = (a + b - 1) / 2.0
    return ranks / (n - 1) - 0.5


def es_gradient(shaped: np.ndarray, eps: np.ndarray, sigma: float) -> np.ndarray:
    """ĝ = Σ_i s_i ε_i / (n σ) over the n = 2 · pairs perturbed individuals in population
    order (``shaped[2j]`` is θ + σε_j's, ``shaped[2j + 1]`` θ - σε_j's)."""
    shaped = np.asarray(shaped, dtype=np.float64)
    if shaped.shape != (2 * eps.shape[0],):
        raise ValueError(f"{shaped.shape[0]} shaped fitnesses for {eps.shape[0]} pairs")
    return (shaped[0::2] - shaped[1::2]) @ eps / (shaped.shape[0] * sigma)


def es_step(state: ESState, grad: np.ndarray, learning_rate: float, weight_decay: float,
            step: str) -> ESState:
    """θ moved uphill along ``grad`` less ``weight_decay`` · θ, by Adam or plain SGD."""
    g = grad - weight_decay * state.theta
    t = state.t + 1
    if step == "sgd":
        return ESState(theta=state.theta + learning_rate * g, m=state.m, v=state.v, t=t)
    m = BETA1 * state.m + (1.0 - BETA1) * g
    v = BETA2 * state.v + (1.0 - BETA2) * g * g
    a = learning_rate * np.sqrt(1.0 - BETA2 ** t) / (1.0 - BETA1 ** t)
    return ESState(theta=state.theta + a * m / (np.sqrt(v) + ADAM_EPS), m=m, v=v, t=t)


def es_population(ops: ParameterOps, template: Any, rows: np.ndarray, generation: int,
                  first_id: int, parent: int, lineage: int) -> Population:
    """The networks of ``rows`` (one weight vector each) on ``template``'s topology, ids
    from ``first_id``, all born in ``generation``, children of ``parent`` (the centre they
    were drawn around; -1 at generation 0), of ``template``'s ``lineage``."""
    p = rows.shape[0]
    return Population(genomes=tuple(ops.with_parameters(template, r) for r in rows),
                      ids=np.arange(first_id, first_id + p), lineage=np.full(p, lineage),
                      parent=np.full(p, parent), born=np.full(p, generation))
