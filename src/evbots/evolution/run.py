"""Evolution runs: the ask/tell loop, ``evolve`` and ``resume`` (docs/evolution.md, docs/limits.md).

:class:`Evolution` owns all the bookkeeping of a generation in one place (evosax-style
ask/tell): :meth:`Evolution.ask` returns the generation's tournaments and their game
batches (placements, opponents and game seeds all derived from the run seed,
:mod:`evbots.evolution.seeds`) as an explicit :class:`~evbots.evolution.asked.Asked`;
:meth:`Evolution.tell` takes it back with the engine's results, scores
them with the bimodal fitness, updates the world schedule, breeds the next generation (the
GA of :mod:`~evbots.evolution.ga`, or with ``optimizer = "es"`` the evolution strategy of
:mod:`~evbots.evolution.es`) and returns a :class:`GenerationRecord`. Higher fitness is
better.

:func:`evolve` and :func:`resume` drive it with an injected game engine (``play_fn``, see
:mod:`evbots.game.types`) and write the run directory::

    DIR/config.json              the resolved EvolutionConfig
    DIR/run.sqlite               one row per generation (+ individuals, best genomes)
    DIR/checkpoint.bin           the state after the last finished generation
    DIR/populations/gen_0000.bin population snapshots, every snapshot_interval (<= 50)

Generation g's rows are committed before the checkpoint that moves past g is written; on
resume every row from the checkpoint's generation on is deleted and recomputed, so a run
killed at any moment resumes to exactly the database an uninterrupted run writes. Both
are written by one background thread while generation g + 1 plays
(:class:`~evbots.evolution.reporters.BackgroundWriter`: g's rows, then the checkpoint,
and g + 1's writes start only after them), so a killed run's database ends at the
checkpoint's generation or the one before it.
"""

from __future__ import annotations

import contextlib
import dataclasses
from collections.abc import Callable, Iterator, Sequence
from pathlib import Path
from typing import Any, cast

import numpy as np

from evbots.evolution.asked import Asked, check_asked
from evbots.evolution.checkpoint import (
    CheckpointError,
    EvolutionState,
    config_identity,
    read_checkpoint,
    snapshot_path,
)
from evbots.evolution.config import (
    ConfigError,
    EvolutionConfig,
    config_from_dict,
)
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
from evbots.evolution.fitness import (
    FitnessConstants,
    bimodal_fitness,
    mean_fitness,
    mean_mode1,
)
from evbots.evolution.ga import (
    GASizes,
    Population,
    initial_population,
    next_generation,
    rank,
)
from evbots.evolution.genomes import GenomeFormatError, GenomeOps, NetworkOps
from evbots.evolution.incremental import Schedule, WorldState, advance
from evbots.evolution.lock import write_lock
from evbots.evolution.lockstep import step_together
from evbots.evolution.protection import inactive_neurons, protection_measures, split_counts
from evbots.evolution.record import GenerationRecord
from evbots.evolution.reporters import (
    ProgressReporter,
    Reporter,
    ReporterSet,
    RunContext,
    run_writers,
)
from evbots.evolution.run_dir import (
    CONFIG_NAME,
    RunError,
    check_space,
    has_files,
    load_run_config,
    make_dir,
    write_config,
)
from evbots.evolution.rundb import DB_NAME, RunDB
from evbots.evolution.seeds import Purpose, game_seeds, generator
from evbots.evolution.tournament import (
    Tournament,
    build_hall_tournament,
    build_tournament,
    focal_outcomes,
    focal_win_quality,
)
from evbots.fileio import remove_temporaries
from evbots.game.types import GameBatch, GameOptions, GameResults, PlayFn, goal_distance
from evbots.tasks import get_task

__all__ = ["Evolution", "evolve", "resume", "advance_runs", "RunTarget", "genome_ops_for",
           "best_genome", "load_snapshot", "CONFIG_NAME"]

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
                                            start_goal=_start_goal(batch)))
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
    return NetworkOps.from_config(config.network, config.mutation,
                                  n_inputs=get_task(config.task).n_inputs())


@dataclasses.dataclass
class _Job:
    """A run being driven: its Evolution, directory and target generation count."""

    evo: Evolution
    run_dir: Path
    target: int
    discard_later: bool = False


@contextlib.contextmanager
def _reporting(job: _Job, reporters: Sequence[Reporter], quiet: bool
               ) -> Iterator[ReporterSet]:
    """The run's reporters (its database and checkpoint writers first), started on its
    ``run.sqlite`` after the checks against its checkpoint, ended however the drive ends."""
    evo, run_dir = job.evo, job.run_dir
    with RunDB(run_dir / DB_NAME, create=True) as db:
        done = db.last_generation()
        done = -1 if done is None else done
        g = evo.state.generation
        if done < g - 1:
            raise RunError(f"{run_dir}: run.sqlite ends at generation {done} but the "
                           f"checkpoint is at generation {g}")
        if done > g + 1 and not job.discard_later:
            # a run killed between a generation's rows and its checkpoint has at most the
            # rows of generation g (both are written on a background thread, the rows of g
            # then the checkpoint past g, while g + 1 plays, reporters.BackgroundWriter;
            # runs of evbots before it wrote the rows in the run's thread and could also
            # leave those of g + 1); more means the checkpoint is older than the records
            raise RunError(f"{run_dir}: run.sqlite holds generations up to {done} but the "
                           f"checkpoint continues from generation {g}; refusing to delete "
                           f"generations {g}-{done} (resume --discard-later replays them)")
        db.truncate(g)
        writers, _ = run_writers(db)  # the rows of g, then the checkpoint past g, in order
        rs = ReporterSet(writers + ([] if quiet else [ProgressReporter()]) + list(reporters))
        rs.start(RunContext(run_dir=run_dir, config=evo.config, ops=evo.ops,
                            first_generation=evo.state.generation, target=job.target))
        try:
            yield rs
        finally:
            rs.end(evo.state)


def _drive(jobs: Sequence[_Job], play_fn: PlayFn, reporters: Sequence[Reporter],
           quiet: bool) -> list[EvolutionState]:
    """Step every run below its target, one generation of all of them at a time
    (:func:`~evbots.evolution.lockstep.step_together`), each record to its own reporters;
    a run at its target drops out. The runs' final states, in order."""
    with contextlib.ExitStack() as stack:
        sets = [stack.enter_context(_reporting(job, reporters, quiet)) for job in jobs]
        while True:
            live = [k for k, job in enumerate(jobs) if job.evo.state.generation < job.target]
            if not live:
                break
            records = step_together([jobs[k].evo for k in live], play_fn)
            for k, record in zip(live, records, strict=True):
                sets[k].generation(record, jobs[k].evo.state)
    return [job.evo.state for job in jobs]


def _check_worlds(config: EvolutionConfig, loader: WorldLoader) -> None:
    for name in config.worlds:
        try:
            loader(name)
        except Exception as exc:  # a world error of any kind is a config error here
            raise RunError(f"world {name!r}: {exc}") from None


def evolve(config: EvolutionConfig, out_dir: str | Path, play_fn: PlayFn,
           generations: int | None = None, reporters: Sequence[Reporter] = (), *,
           quiet: bool = False, genome_ops: GenomeOps | None = None,
           world_loader: WorldLoader | None = None) -> EvolutionState:
    """Start a run in the new (or empty) directory ``out_dir`` and evolve it.

    Args:
        config: the resolved configuration (saved as ``config.json``).
        play_fn: the game engine (:data:`evbots.game.types.PlayFn`).
        generations: stop when this many generations have been played in total
            (default ``config.generations``); written into the saved config as its
            ``generations``, so a later :func:`resume` continues to the same length.
        reporters: extra reporters, after the database, checkpoint and progress ones.
        quiet: no progress bar.
        genome_ops: genome operations (default: the real networks with the config's rates).
        world_loader: maps world names to worlds (default :func:`evbots.worlds.load_world`).

    Raises:
        RunError: ``out_dir`` exists and is not empty, or a world cannot be loaded.
        LockError: another process is writing ``out_dir`` (:mod:`evbots.evolution.lock`).
        evbots.fileio.NotEnoughSpace: the folder has no room for the first checkpoint
            (checked before anything is written), or, later, for a checkpoint.
    """
    with _started(config, out_dir, generations, genome_ops, world_loader) as job:
        return _drive([job], play_fn, reporters, quiet)[0]


@contextlib.contextmanager
def _started(config: EvolutionConfig, out_dir: str | Path, generations: int | None,
             genome_ops: GenomeOps | None, world_loader: WorldLoader | None
             ) -> Iterator[_Job]:
    """A new run in ``out_dir`` (:func:`evolve`'s checks, its config written), under the
    run's write lock until the block ends."""
    run_dir = Path(out_dir)
    config = _with_generations(config, generations)
    if run_dir.exists() and not run_dir.is_dir():
        raise RunError(f"{run_dir}: a file is in the way (the run needs a new directory)")
    if run_dir.is_dir() and has_files(run_dir):
        raise RunError(f"{run_dir}: already exists and is not empty; refusing to overwrite "
                       "it (use resume to continue a run)")
    loader = world_loader or _default_world_loader
    _check_worlds(config, loader)
    ops = genome_ops or genome_ops_for(config)
    state = Evolution.initial_state(config, ops)
    check_space(run_dir, config, ops, state)
    make_dir(run_dir)
    with write_lock(run_dir, "run"):
        # checked again under the lock: two starts into one new directory both passed
        # the check above, only the one holding the lock may go on
        remove_temporaries(run_dir)  # a start killed while writing config.json
        if has_files(run_dir):
            raise RunError(f"{run_dir}: already exists and is not empty; refusing to "
                           "overwrite it (use resume to continue a run)")
        write_config(run_dir, config)
        yield _Job(Evolution(config, ops, state, loader), run_dir, config.generations)


def _with_generations(config: EvolutionConfig, generations: int | None) -> EvolutionConfig:
    """``config`` with ``generations`` (validated like every config), or as it is."""
    if generations is None or generations == config.generations:
        return config
    try:
        return config_from_dict({**config.to_json(), "generations": generations},
                                source="generations")
    except ConfigError as exc:
        raise RunError(str(exc)) from None


def resume(out_dir: str | Path, play_fn: PlayFn, generations: int | None = None,
           reporters: Sequence[Reporter] = (), *, quiet: bool = False,
           genome_ops: GenomeOps | None = None,
           world_loader: WorldLoader | None = None,
           discard_later: bool = False) -> EvolutionState:
    """Continue the run in ``out_dir`` from its last checkpoint to ``generations`` in total
    (default: the saved config's ``generations``).

    The checkpoint must carry this run's identity (:func:`~evbots.evolution.checkpoint.
    config_identity`). The rows of the checkpoint's own generation (a run killed after
    committing them, before the checkpoint) are recomputed; rows of later generations
    mean the checkpoint is older than the database and are deleted and replayed only with
    ``discard_later``.

    Raises:
        RunError: not a run directory, a corrupt checkpoint, or an inconsistent database.
        LockError: another process is writing the run (:mod:`evbots.evolution.lock`).
        evbots.fileio.NotEnoughSpace: the folder has no room for the next checkpoint
            (checked before anything is written), or, later, for a checkpoint.
    """
    with _resumed(out_dir, generations, genome_ops, world_loader, discard_later) as job:
        return _drive([job], play_fn, reporters, quiet)[0]


@contextlib.contextmanager
def _resumed(out_dir: str | Path, generations: int | None, genome_ops: GenomeOps | None,
             world_loader: WorldLoader | None, discard_later: bool) -> Iterator[_Job]:
    """The run in ``out_dir`` at its checkpoint (:func:`resume`'s checks, its new length
    written), under the run's write lock until the block ends."""
    run_dir = Path(out_dir)
    load_run_config(run_dir)
    with write_lock(run_dir, "run"):
        config = load_run_config(run_dir)
        loader = world_loader or _default_world_loader
        ops = genome_ops or genome_ops_for(config)
        remove_temporaries(run_dir)
        if (run_dir / "populations").is_dir():
            remove_temporaries(run_dir / "populations")
        try:
            state = read_checkpoint(run_dir, ops, config_identity(config))
        except CheckpointError as exc:
            raise RunError(str(exc)) from None
        if state is None:  # killed before the first checkpoint: start again, identically
            state = Evolution.initial_state(config, ops)
        check_space(run_dir, config, ops, state)
        longer = _with_generations(config, generations)
        if longer is not config:  # the new length is the run's: a later resume keeps it
            write_config(run_dir, longer)
            config = longer
        yield _Job(Evolution(config, ops, state, loader), run_dir, config.generations,
                   discard_later)


@dataclasses.dataclass(frozen=True)
class RunTarget:
    """One run of :func:`advance_runs`: ``run_dir`` advanced to ``generations`` in total,
    started from ``config`` (a new or empty directory, as :func:`evolve`) or, without one,
    continued from its checkpoint (as :func:`resume`)."""

    run_dir: Path
    generations: int
    config: EvolutionConfig | None = None


def _shared(loader: WorldLoader) -> WorldLoader:
    """``loader`` remembering what it loaded: runs given it share their world objects, so
    their batches can share an engine call (:func:`~evbots.game.types.play_batches`
    merges batches of one world object only)."""
    loaded: dict[str, Any] = {}

    def load(name: str) -> Any:
        if name not in loaded:
            loaded[name] = loader(name)
        return loaded[name]

    return load


def advance_runs(targets: Sequence[RunTarget], play_fn: PlayFn, *,
                 world_loader: WorldLoader | None = None) -> list[EvolutionState]:
    """Advance several runs together, quietly: each generation of the runs below their
    targets in one :func:`~evbots.evolution.lockstep.step_together` (one engine call where
    their batches are compatible), every run's files the bytes that :func:`evolve` or
    :func:`resume` of it alone writes (docs/speed.md, "Several runs per call"). Every
    run is checked and locked before any plays; the runs' final states, in order.

    Raises: what :func:`evolve` and :func:`resume` raise, for the first run that fails.
    """
    loader = _shared(world_loader or _default_world_loader)
    with contextlib.ExitStack() as stack:
        jobs = [stack.enter_context(
            _started(t.config, t.run_dir, t.generations, None, loader) if t.config is not None
            else _resumed(t.run_dir, t.generations, None, loader, False)) for t in targets]
        return _drive(jobs, play_fn, (), quiet=True)


def best_genome(run_dir: str | Path, generation: int | None = None,
                genome_ops: GenomeOps | None = None) -> tuple[int, Any]:
    """(generation, genome) of the fittest individual of ``generation`` (default: the last
    finished generation) of a run."""
    run_dir = Path(run_dir)
    config = load_run_config(run_dir)
    ops = genome_ops or genome_ops_for(config)
    if not (run_dir / DB_NAME).is_file():
        raise RunError(f"{run_dir}: no {DB_NAME}")
    with RunDB.open_read_only(run_dir / DB_NAME) as db:  # a read never holds a writer
        found = db.best_genome(generation)
    if found is None:
        which = "any generation" if generation is None else f"generation {generation}"
        raise RunError(f"{run_dir}: no best genome for {which}")
    try:
        return found[0], ops.loads(found[1])[0]
    except GenomeFormatError as exc:
        raise RunError(f"{run_dir}: {exc}") from None


def load_snapshot(run_dir: str | Path, generation: int,
                  genome_ops: GenomeOps | None = None) -> list[Any]:
    """The population snapshot of ``generation`` (a multiple of ``snapshot_interval``)."""
    run_dir = Path(run_dir)
    config = load_run_config(run_dir)
    ops = genome_ops or genome_ops_for(config)
    path = snapshot_path(run_dir, generation)
    if not path.is_file():
        raise RunError(f"{path}: no population snapshot for generation {generation}")
    try:
        return ops.loads(path.read_bytes())
    except GenomeFormatError as exc:
        raise RunError(f"{path}: {exc}") from None

