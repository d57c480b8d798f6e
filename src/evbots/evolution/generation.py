"""One run's generation loop: :class:`Evolution`, ask and tell (dissertation 5.2-5.3,
4.5.3; docs/evolution.md).

:class:`Evolution` owns all the bookkeeping of a generation in one place (evosax-style
ask/tell): :meth:`Evolution.ask` returns the generation's tournaments (5.3.2) and their
game batches (placements, opponents and game seeds all derived from the run seed,
:mod:`evbots.evolution.seeds`) as an explicit :class:`~evbots.evolution.asked.Asked`;
:meth:`Evolution.tell` takes it back with the engine's results, scores them with the
bimodal fitness (5.2), updates the world schedule (5.3.1), breeds the next generation (the
GA of :mod:`~evbots.evolution.ga`, 4.5.3 and 5.3.3, or with ``optimizer = "es"`` the
evolution strategy of :mod:`~evbots.evolution.es`) and returns a :class:`GenerationRecord`.
Higher fitness is better. Beside it: :func:`genome_ops_for`, the real networks' genome
operations a run uses by default. The drivers that write a run directory around it are
:mod:`evbots.evolution.run`.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Sequence
from typing import Any, cast

import numpy as np

from evbots.evolution.asked import Asked, check_asked
from evbots.evolution.checkpoint import EvolutionState
from evbots.evolution.config import EvolutionConfig
from evbots.evolution.diagnostics import population_measures
from evbots.evolution.es import (
    ESState,
    ParameterOps,
    centred_ranks,
    es_gradient,
    es_population,
    es_step,
    pairs_of,
    perturbations,
    population_parameters,
)
from evbots.evolution.fitness import FitnessConstants, bimodal_fitness, mean_fitness, mean_mode1
from evbots.evolution.ga import GASizes, Population, initial_population, next_generation, rank
from evbots.evolution.genomes import GenomeOps, NetworkOps
from evbots.evolution.incremental import Schedule, WorldState, advance
from evbots.evolution.lockstep import step_together
from evbots.evolution.protection import inactive_neurons, protection_measures, split_counts
from evbots.evolution.record import GenerationRecord
from evbots.evolution.run_dir import RunError
from evbots.evolution.seeds import Purpose, game_seeds, generator
from evbots.evolution.tournament import (
    Tournament,
    build_hall_tournament,
    build_tournament,
    focal_outcomes,
    focal_win_quality,
    path_map,
)
from evbots.game.types import GameBatch, GameOptions, GameResults, PlayFn, goal_distance
from evbots.tasks import get_task

__all__ = ["Evolution", "WorldLoader", "genome_ops_for"]

WorldLoader = Callable[[str], Any]


def _default_world_loader(name: str) -> Any:
    # local: it loads Numba (1 s), needed only here
    from evbots.worlds import load_world

    return load_world(name)


class Evolution:
    """One evolving population: ask for the generation's games, tell their results."""

    def __init__(self, config: EvolutionConfig, ops: GenomeOps, state: EvolutionState,
                 world_loader: WorldLoader | None = None) -> None:
        self.config = config
        self.ops = ops
        self.state = state
        self.schedule = Schedule(worlds=tuple(config.worlds), enabled=config.incremental,
                                 threshold=config.threshold, window=config.rolling_window,
                                 min_stay=config.min_stay)
        self.sizes = GASizes.for_population(config.population_size)
        self.constants: FitnessConstants = config.fitness
        self.options = GameOptions(**config.simulation.model_dump(), task=config.task)
        self._trainers = _trainers(config.trainers.names)
        self._load = world_loader or _default_world_loader
        self._worlds: dict[str, Any] = {}
        if not 0 <= state.world.index < len(self.schedule.worlds):
            raise RunError(f"world index {state.world.index} outside the world sequence")
        if len(state.population) != config.population_size:
            raise RunError(f"population of {len(state.population)}, config says "
                           f"{config.population_size}")
        if (config.optimizer == "es") != (state.es is not None):
            raise RunError(f"optimizer {config.optimizer}, but the state "
                           f"{'lacks' if state.es is None else 'carries'} an es state")

    @staticmethod
    def initial_state(config: EvolutionConfig, ops: GenomeOps) -> EvolutionState:
        """Generation 0: built from the initial-population seed only (5.3.3), so every
        condition with the same ``initial_population_seed`` starts from the same networks.
        With ``optimizer = "es"``: θ is the weights of the GA's individual 0, and the
        population θ and its pairs around it (:mod:`evbots.evolution.es`)."""
        seed = config.initial_population_seed
        if config.optimizer == "es":
            template = ops.initial(generator(seed, Purpose.INITIAL, 0))
            es = ESState.start(_parameter_ops(ops).parameters(template))
            pop = _es_generation(ops, template, es.theta, config, 0, 0, parent=-1, lineage=0)
            return EvolutionState(generation=0, population=pop, elite=None,
                                  world=WorldState(), next_id=config.population_size, es=es)
        pop = initial_population(lambda i: ops.initial(generator(seed, Purpose.INITIAL, i)),
                                 config.population_size)
        return EvolutionState(generation=0, population=pop, elite=None, world=WorldState(),
                              next_id=config.population_size)

    def world(self, name: str | None = None) -> Any:
        name = name or self.world_name
        if name not in self._worlds:
            self._worlds[name] = self._load(name)
        return self._worlds[name]

    @property
    def world_name(self) -> str:
        return self.schedule.worlds[self.state.world.index]

    def ask(self) -> Asked:
        """The current generation's tournaments and their game batches (one per
        tournament): an :class:`~evbots.evolution.asked.Asked`, to play as the sequence of
        its batches and hand back to :meth:`tell` with the results."""
        # local: it loads Numba (1 s), needed only here
        from evbots.simulation.sight import goal_unseen_placement
        from evbots.worlds.placement import random_placement

        place = goal_unseen_placement if self.config.placement == "goal_unseen" \
            else random_placement
        g, seed, p = self.state.generation, self.config.seed, self.config.population_size
        world = self.world()
        tours, batches = [], []
        n_pop = self.config.tournaments_per_generation
        hall = len(self.state.hall)
        n_hall = self.config.hall_of_fame.tournaments if hall else 0
        n_train = self.config.trainers.tournaments if self._trainers else 0
        for t in range(n_pop + n_hall + n_train):
            placement = place(world, generator(seed, Purpose.PLACEMENT, g, t))
            if t < n_pop:
                tour = build_tournament(p, self.config.opponents,
                                        generator(seed, Purpose.OPPONENTS, g, t))
            elif t < n_pop + n_hall:  # the hall of fame: its members are networks p, p + 1, ...
                tour = build_hall_tournament(p, hall,
                                             generator(seed, Purpose.HALL, g, t - n_pop))
            else:  # the trainers: networks p + hall, p + hall + 1, ...
                tour = build_hall_tournament(p, len(self._trainers),
                                             generator(seed, Purpose.TRAINERS, g,
                                                       t - n_pop - n_hall), first=p + hall)
            tours.append(tour)
            batches.append(GameBatch(world=world, placement=placement, red_net=tour.red_net,
                                     green_net=tour.green_net,
                                     seeds=game_seeds(seed, g, t, tour.n_games),
                                     max_steps=self.config.max_steps, options=self.options,
                                     record_activity=self.config.mutation.protect_inactive))
        return Asked(generation=g, tournaments=tuple(tours), batches=tuple(batches),
                     owner=self)

    def tell(self, asked: Asked, results: Sequence[GameResults]) -> GenerationRecord:
        """Score the generation ``asked`` for (what :meth:`ask` returned, refused with
        :class:`~evbots.evolution.asked.AskTellError` when it is another generation's or
        another Evolution's), move the world schedule, breed the next one."""
        g = check_asked(asked, self, self.state.generation).generation
        tours = asked.tournaments
        if len(results) != len(tours):
            raise ValueError(f"{len(results)} results for {len(tours)} tournaments")
        state, cfg, ops = self.state, self.config, self.ops
        half_dim = self.world().greatest_dimension / 2.0
        views = [(tour, res, focal_outcomes(tour, res, self.constants, half_dimension=half_dim,
                                            max_steps=cfg.max_steps,
                                            start_goal=_start_goal(batch),
                                            path_map=self._path_map(batch, res)))
                 for tour, res, batch in zip(tours, results, asked.batches, strict=True)]
        parts = [bimodal_fitness(*view, half_dim, self.constants,
                                 self._win_quality(tour, res, view[0]))
                 for tour, res, view in views]
        fitness, mode2_fraction = mean_fitness(parts)
        # wins within the population (the world schedule's measure, 5.3.1): games
        # against the hall of fame and the trainers count in F only
        within = parts[:cfg.tournaments_per_generation]
        individual_wins = np.sum([pt.wins for pt in within], axis=0)
        wins_total = int(individual_wins.sum())
        wins = wins_total / len(within)
        world_state, rolling, moved = advance(self.schedule, state.world, wins)

        pop = state.population
        tie_key = mean_mode1(parts) if self.constants.ties == "mode1" else None
        order = rank(fitness, generator(cfg.seed, Purpose.RANKING, g), tie_key)
        nxt = (self._es_next(g, fitness, tie_key) if cfg.optimizer == "es"
               else self._ga_next(g, fitness, order, mode2_fraction, tours, results))
        births = [g - ops.birth(x) for x in pop.genomes]
        n_born = sum(b.size for b in births)
        record = GenerationRecord(
            generation=g, world=self.world_name, world_index=state.world.index,
            world_changed=moved, fitness=fitness, mode2_fraction=mode2_fraction,
            individual_wins=individual_wins, wins=wins, wins_total=wins_total,
            wins_rolling=rolling,
            neurons=np.array([ops.n_neurons(x) for x in pop.genomes]),
            connections=np.array([ops.n_connections(x) for x in pop.genomes]),
            neuron_age_mean=float(sum(b.sum() for b in births) / n_born) if n_born else 0.0,
            mutations=nxt.mutations, population=pop, order=order,
            **population_measures(tours, results, self.constants), **nxt.extra)
        self.state = EvolutionState(generation=g + 1, population=nxt.population,
                                    elite=nxt.elite, world=world_state, next_id=nxt.next_id,
                                    hall=self._next_hall(g, pop.genomes[int(order[0])]),
                                    es=nxt.es)
        return record

    def _ga_next(self, g: int, fitness: np.ndarray, order: np.ndarray,
                 mode2_fraction: np.ndarray, tours: Sequence[Tournament],
                 results: Sequence[GameResults]) -> _Next:
        """The GA's next generation (4.5.3), with its mutation counts and, with
        ``mutation.protect_inactive``, the protection measures (7.3.4)."""
        state, cfg, ops = self.state, self.config, self.ops
        inactive = self._inactive(tours, results)
        protected: list[np.ndarray] = []
        # every offspring's generator, made before any mutation: each is its own
        # SeedSequence, so the order they are made in changes no draw, and made in one
        # go they cost about a fifth of what they cost between mutations (cold caches)
        rngs = [generator(cfg.seed, Purpose.MUTATION, g, k) for k in range(self.sizes.parents)]

        def mutate(genome: Any, k: int) -> tuple[Any, dict[str, int]]:
            rng = rngs[k]
            i = int(order[k])
            if inactive is not None and mode2_fraction[i] > 0:  # 7.3.4: a mode-2 parent
                protected.append(inactive[i])
                return ops.mutate(genome, rng, g + 1, inactive=inactive[i])
            return ops.mutate(genome, rng, g + 1)

        breeding = next_generation(state.population, fitness, None, mutate, g, state.elite,
                                   state.next_id, self.sizes, order=order)
        mutations, discarded = split_counts(breeding.mutations)
        extra = ({} if inactive is None
                 else protection_measures(mutations, discarded, protected))
        return _Next(population=breeding.population, elite=breeding.best,
                     next_id=breeding.next_id, mutations=mutations, extra=extra)

    def _es_next(self, g: int, fitness: np.ndarray, tie_key: np.ndarray | None) -> _Next:
        """The evolution strategy's next generation (:mod:`evbots.evolution.es`): θ moved
        by the centred-rank gradient of generation g's perturbed individuals, then
        generation g + 1's centre and pairs around it; no mutation, no elite."""
        state, cfg = self.state, self.config
        es = state.es
        assert es is not None  # checked in __init__
        pairs = pairs_of(cfg.population_size)
        shaped = centred_ranks(fitness[1:], None if tie_key is None else tie_key[1:])
        eps = perturbations(cfg.seed, g, pairs, es.theta.shape[0])
        grad = es_gradient(shaped, eps, cfg.es.sigma)
        moved = es_step(es, grad, cfg.es.learning_rate, cfg.es.weight_decay, cfg.es.step)
        population = _es_generation(self.ops, state.population.genomes[0], moved.theta,
                                    cfg, g + 1, state.next_id,
                                    parent=int(state.population.ids[0]),
                                    lineage=int(state.population.lineage[0]))
        return _Next(population=population, elite=None,
                     next_id=state.next_id + cfg.population_size, mutations={}, extra={},
                     es=moved)

    def networks(self) -> tuple[Any, ...]:
        """The controllers of the generation's batches: the population, then the hall of
        fame (network ``population_size + k`` is hall member k), then the trainers (named
        controllers of :mod:`evbots.controllers.registry`)."""
        return tuple(self.state.population.genomes) + tuple(self.state.hall) + self._trainers

    def _next_hall(self, g: int, fittest: Any) -> tuple[Any, ...]:
        """The hall after generation g: its fittest enters every ``interval`` generations,
        the oldest leaving beyond ``size``."""
        hof = self.config.hall_of_fame
        if hof.size == 0 or (g + 1) % hof.interval:
            return self.state.hall
        return (*self.state.hall, fittest)[-hof.size:]

    def _path_map(self, batch: GameBatch, res: GameResults
                  ) -> tuple[np.ndarray, np.ndarray] | None:
        """The path map of ``batch``'s placement under ``displacement = "path"``, else
        None (no work under the other readings)."""
        if self.constants.displacement != "path" or res.visited is None:
            return None
        robots = np.asarray(batch.placement.robots)
        if robots.ndim != 2:
            raise ValueError("displacement = 'path' needs one placement a tournament")
        cells, farthest = path_map(self.world(), robots)
        if cells.shape[1] != res.visited.shape[2]:
            raise ValueError(f"visited cells: {res.visited.shape[2]}, the world's grid "
                             f"{cells.shape[1]}")
        return cells, farthest

    def _win_quality(self, tour: Tournament, res: GameResults, outcome: np.ndarray
                     ) -> np.ndarray | None:
        """Mode 2's factor for quick and clean wins, or None when neither is weighed."""
        if not self.constants.weighs_wins:
            return None
        return focal_win_quality(tour, res, outcome, self.config.max_steps, self.constants)

    def _inactive(self, tours: Sequence[Tournament], results: Sequence[GameResults]
                  ) -> list[np.ndarray] | None:
        """Every individual's inactive neurons (``mutation.protect_inactive``), or None."""
        mut = self.config.mutation
        if not mut.protect_inactive:
            return None
        if any(r.activity_min is None for r in results):
            raise ValueError("mutation.protect_inactive: the results carry no neuron "
                             "activity records (the batches ask for them)")
        sizes = [self.ops.n_neurons(x)
                 for x in (*self.state.population.genomes, *self.state.hall)]
        sizes += [0] * len(self._trainers)  # named controllers have no neurons
        p = self.config.population_size
        return inactive_neurons(tours, results, sizes, mut.activity_threshold)[:p]

    def step(self, play_fn: PlayFn) -> GenerationRecord:
        """Play and score one generation and measure its fittest network's sensor
        dependence (with the engine's sensor probe, if any: :mod:`~.diagnostics`);
        ``seconds`` is its wall-clock time. The one-run case of
        :func:`~evbots.evolution.lockstep.step_together` (several runs in one call)."""
        return step_together([self], play_fn)[0]


@dataclasses.dataclass(frozen=True)
class _Next:
    """What breeding gives :meth:`Evolution.tell`: the next population and what the state
    and the record need of it."""

    population: Population
    elite: Population | None
    next_id: int
    mutations: dict[str, int]
    extra: dict[str, Any]
    es: ESState | None = None


def _parameter_ops(ops: GenomeOps) -> ParameterOps:
    """``ops`` as the evolution strategy's :class:`~evbots.evolution.es.ParameterOps`."""
    if not (hasattr(ops, "parameters") and hasattr(ops, "with_parameters")):
        raise RunError(f"optimizer es: {type(ops).__name__} cannot read or set a genome's "
                       "weights (parameters, with_parameters)")
    return cast(ParameterOps, ops)


def _es_generation(ops: GenomeOps, template: Any, theta: np.ndarray, config: EvolutionConfig,
                   generation: int, first_id: int, parent: int, lineage: int) -> Population:
    """Generation ``generation`` of an es run: θ and its antithetic pairs on
    ``template``'s topology (:mod:`evbots.evolution.es`)."""
    eps = perturbations(config.seed, generation, pairs_of(config.population_size),
                        theta.shape[0])
    rows = population_parameters(theta, eps, config.es.sigma)
    return es_population(_parameter_ops(ops), template, rows, generation, first_id, parent,
                         lineage)


def _start_goal(batch: GameBatch) -> np.ndarray:
    """Each team's start distance to the goal it must capture in ``batch``'s games, ``(2,)``
    for one shared placement or ``(G, 2)``: r_start of ``fitness.displacement =
    "approach"`` (read only under it; :func:`evbots.evolution.fitness.approach_displacement`)."""
    return goal_distance(batch.placement.robots, batch.placement.goals)


def _trainers(names: Sequence[str]) -> tuple[Any, ...]:
    """The named controllers ``names`` (``trainers.names``), in order."""
    if not names:
        return ()
    # local: the registry loads Numba (1 s), needed only when trainers are named
    from evbots.controllers.registry import get_controller

    return tuple(get_controller(n) for n in names)


def genome_ops_for(config: EvolutionConfig) -> GenomeOps:
    """The real networks' :class:`GenomeOps` with the config's rates (Table 5.2), with
    the inputs of the config's task (docs/tasks.md)."""
    task = get_task(config.task)
    return NetworkOps.from_config(config.network, config.mutation,
                                  n_inputs=task.n_inputs(), rest=task.nothing_sensed())
