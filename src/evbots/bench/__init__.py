"""``evbots bench``: reference against compiled engine, in the same process (docs/speed.md).

Sections (each a function returning a dict, composed by :func:`run_bench`):

``sim``
    Sensing plus motion on the same work: 80 games x 4 robots in ``train7`` from seeded
    placements, random wheel commands. The compiled engine's sensing and motion are timed
    separately (``sensing_share``, ``motion_share``); the reference runs the first steps of
    the same sequence (it is ~10^4 times slower). ``compile_s`` is the first-call time of
    the compiled kernels (JIT or disk-cache load), apart from the steady-state figures.
``network``
    The reference and the compiled batched update on 320 robots with initial-size networks
    (:func:`evbots.bench.network.bench_network`).
``generation``
    Seconds per generation at the dissertation's settings: population 40, ``train7``, 220
    steps, an unevolved population (most games run to the limit), one tournament of 80
    games, fitness and the GA; and the speed-up over the dissertation's 4,700 s. Also the
    one-thread CPU seconds per generation and their breakdown by part (sense, network,
    controllers, motion, packing, glue, GA, writes): :mod:`evbots.bench.parts`.
``options``
    What noise 0.15 and ``mutation.protect_inactive`` cost a generation beside the
    default's, measured alternately in the same rounds (:mod:`evbots.bench.options`; the
    target is at most 1.2 times the default).
``evaluation``
    Seconds per 240-game evaluation tournament of an unevolved network against ``kb`` in
    ``test3`` (400-step limit).
``study``
    Runs per hour of a study's run units (:func:`evbots.studies.units.run_chunk`) on the
    local executor with one worker and with every core: short runs at the dissertation's
    sizes (``population1-sees``, 40 individuals, 220 steps, 3 generations), two per worker,
    after each worker has loaded the compiled kernels; ``scaling`` is their ratio.
    ``runs_per_hour_1_worker_grouped``: the one worker's runs again in one unit, each
    generation of all of them in one engine call (``study run --runs-per-call``,
    :func:`evbots.studies.units.run_chunks`), and ``grouped_over_alone`` its ratio to
    ``runs_per_hour_1_worker`` (docs/speed.md, "Several runs per call").
``league``
    Games per minute of ``evbots league play``: 8 entrants (``kb``, ``random``,
    ``wanderer``, ``idle``, four unevolved networks), 1,024 games in rounds of 128
    reciprocal pairs over the three test worlds (400-step limit), scheduling, recording
    and rating included, after a short warm-up league.
``envs``
    One step of the Gymnasium vector environment over 80 games against ``kb`` in
    ``test3`` (:class:`evbots.envs.CaptureTheFlagVectorEnv`, autoreset included) against
    the engine's own step on the same work (:meth:`evbots.game.stepper.Stepper.step`, and
    the opponent's controllers apart); the target is at most twice the engine's step.
    ``beside_torch``: the same vector-env step in fresh processes on 1 and 2 Numba threads,
    plain and with torch imported (and its thread pool started) first, measured
    alternately; ``speed_share`` is plain / with-torch time (target at least 0.9,
    docs/rl.md). Left out where torch is not installed.

Speeds are benchmarks, never unit tests; the machine's other load shows in the numbers:
the report carries the load average and a warning (``warnings``) when it is above the
core count.
"""

from __future__ import annotations

import importlib.util
import os
import resource
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from typing import Any

import numba
import numpy as np

from evbots.bench.options import option_figures
from evbots.bench.parts import generation_figures, load_warning, one_thread
from evbots.bench.precision import precision_figures
from evbots.controllers.registry import CONTROLLERS
from evbots.evaluation.tournament import evaluate
from evbots.evolution.config import config_from_dict
from evbots.game.types import GameOptions, Precision
from evbots.networks.files import save_networks
from evbots.networks.initial import initial_network
from evbots.simulation.collisions import move_games_kernel
from evbots.simulation.move_reference import move_games_reference
from evbots.simulation.params import SimParams
from evbots.simulation.sensors.video_compiled import sense_inputs
from evbots.simulation.sensors.video_reference import sense_inputs_reference
from evbots.simulation.sensors.wall_index import build_wall_index
from evbots.worlds import load_world, random_placement

DISSERTATION_SECONDS_PER_GENERATION = 4700.0


def _start_states(world, n_games: int, seed: int) -> tuple[np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed)
    pls = [random_placement(world, rng) for _ in range(n_games)]
    return (np.stack([p.robots for p in pls]).copy(), np.stack([p.goals for p in pls]).copy())


class _Sim:
    """Mutable sim state of a batch of games for the benchmark."""

    def __init__(self, poses: np.ndarray, goals: np.ndarray) -> None:
        g = poses.shape[0]
        self.poses = poses.copy()
        self.goals = goals
        self.active = np.ones(g, dtype=np.bool_)
        self.blocked = np.zeros((g, 4), dtype=np.bool_)
        self.blocked_run = np.zeros((g, 4), dtype=np.int32)
        self.immobilised = np.zeros((g, 4), dtype=np.bool_)
        self.winner = np.full(g, -1, dtype=np.int32)

    def keep_playing(self) -> None:
        """Games that were won keep running, so that the work stays the same."""
        self.active[:] = True
        self.winner[:] = -1


def bench_sim(n_games: int = 80, steps: int = 100, reference_steps: int = 1,
              seed: int = 0) -> dict[str, Any]:
    """Robot-steps per second of sensing + motion, reference and compiled (docs/speed.md)."""
    world = load_world("train7")
    params = SimParams()
    index = build_wall_index(world)
    poses0, goals = _start_states(world, n_games, seed)
    commands = np.random.default_rng(seed + 1).uniform(-1.0, 1.0, (steps, n_games, 4, 2))
    inputs = np.ones((n_games, 4, 150))
    cell = float(world.cell_size)

    def move(sim: _Sim, cmd: np.ndarray) -> None:
        move_games_kernel(world.walls, cell, sim.poses, sim.goals, cmd, sim.active,
                          sim.blocked, sim.blocked_run, sim.immobilised, sim.winner, 0,
                          params.robot_radius, params.goal_radius, params.wheel_base,
                          params.v_max, params.dt, params.immobilised_steps)

    # First calls: compile or load from the disk cache.
    t0 = time.perf_counter()
    warm = _Sim(poses0, goals)
    sense_inputs(index, warm.poses, warm.goals, warm.active, params, out=inputs)
    move(warm, np.ascontiguousarray(commands[0]))
    compile_s = time.perf_counter() - t0

    sim = _Sim(poses0, goals)
    t_sense = t_move = 0.0
    for t in range(steps):
        a = time.perf_counter()
        sense_inputs(index, sim.poses, sim.goals, sim.active, params, out=inputs)
        b = time.perf_counter()
        move(sim, np.ascontiguousarray(commands[t]))
        c = time.perf_counter()
        t_sense += b - a
        t_move += c - b
        sim.keep_playing()
    fast_n = steps * n_games * 4
    fast_rate = fast_n / (t_sense + t_move)

    ref = _Sim(poses0, goals)
    ref_inputs = np.ones_like(inputs)
    t0 = time.perf_counter()
    for t in range(reference_steps):
        sense_inputs_reference(world, ref.poses, ref.goals, ref.active, params, out=ref_inputs)
        move_games_reference(world.walls, cell, ref.poses, ref.goals,
                             np.ascontiguousarray(commands[t]), ref.active, ref.blocked,
                             ref.blocked_run, ref.immobilised, ref.winner, 0, params)
        ref.keep_playing()
    ref_s = time.perf_counter() - t0
    ref_rate = reference_steps * n_games * 4 / ref_s
    # The same work: the reference's states equal the compiled engine's first steps.
    check = _Sim(poses0, goals)
    for t in range(reference_steps):
        sense_inputs(index, check.poses, check.goals, check.active, params, out=inputs)
        move(check, np.ascontiguousarray(commands[t]))
        check.keep_playing()
    agree = bool(np.allclose(check.poses, ref.poses, rtol=0, atol=1e-9)
                 and np.allclose(inputs, ref_inputs, rtol=0, atol=1e-9))
    return {
        "world": "train7", "games": n_games, "robots": n_games * 4, "steps": steps,
        "reference": {"robot_steps_per_s": ref_rate, "steps": reference_steps},
        "fast": {"robot_steps_per_s": fast_rate,
                 "sensing_robot_steps_per_s": fast_n / t_sense,
                 "motion_robot_steps_per_s": fast_n / t_move,
                 "sensing_share": t_sense / (t_sense + t_move),
                 "motion_share": t_move / (t_sense + t_move)},
        "speedup": fast_rate / ref_rate,
        "agree": agree,
        "compile_s": compile_s,
    }


def bench_network() -> dict[str, Any]:
    """The network section (reference and compiled batched update, 320 robots)."""
    # local: it loads the compiled network (0.06 s), needed only here
    from evbots.bench.network import bench_network as run

    return run()


def bench_generation(repeats: int = 5, precision: str = "exact") -> dict[str, Any]:
    """Seconds per generation at the dissertation's settings: ``population1-sees`` (population
    40, ``train7``, 220 steps, constant opponent), starting from the unevolved initial
    population; medians of ``repeats`` generations after one warm-up generation, with the
    current thread count (``seconds``) and with one thread (``cpu_seconds_1_thread``), and
    the one-thread breakdown by part (:func:`evbots.bench.parts.generation_figures`);
    ``precision``: the engine's (docs/speed.md, "Fast precision")."""
    cfg = None
    if precision != "exact":
        cfg = config_from_dict({"preset": "population1-sees",
                                "simulation": {"precision": precision}}, "bench")
    out = generation_figures(repeats, cfg)
    out["precision"] = precision
    out["speedup_vs_dissertation"] = DISSERTATION_SECONDS_PER_GENERATION / out["seconds"]
    out["generations_450_minutes"] = 450 * out["seconds"] / 60.0
    return out


def bench_precision() -> dict[str, Any]:
    """The precision section (:func:`evbots.bench.precision.precision_figures`)."""
    return precision_figures()


def bench_options() -> dict[str, Any]:
    """The options section (:func:`evbots.bench.options.option_figures`)."""
    return option_figures()


def bench_evaluation(seed: int = 0, precision: Precision = "exact") -> dict[str, Any]:
    """Seconds per 240-game tournament: an unevolved network against kb in test3."""
    opts = GameOptions(precision=precision)
    net = initial_network(np.random.default_rng(seed))
    evaluate(net, against="kb", worlds=("test3",), pairs=4, seed=1, max_steps=20,
             options=opts)  # warm up
    t0 = time.perf_counter()
    report = evaluate(net, against="kb", worlds=("test3",), pairs=120, seed=1, max_steps=400,
                      options=opts)
    seconds = time.perf_counter() - t0

    with one_thread():
        c0 = time.process_time()
        again = evaluate(net, against="kb", worlds=("test3",), pairs=120, seed=1,
                         max_steps=400, options=opts)
        cpu = time.process_time() - c0
    return {"seconds_per_240_games": seconds, "cpu_seconds_1_thread": cpu,
            "threads": numba.get_num_threads(), "world": "test3", "precision": precision,
            "result": report["worlds"]["test3"],
            "same_with_one_thread": again["worlds"]["test3"] == report["worlds"]["test3"]}


def _warm_worker(seconds: float) -> int:
    """Load the compiled engine in a worker (and hold it, so every worker gets one)."""
    evaluate(initial_network(np.random.default_rng(0)), against="idle", worlds=("test1",),
             pairs=1, max_steps=5)
    time.sleep(seconds)
    return os.getpid()


def bench_study(generations: int = 3, runs_per_worker: int = 2,
                workers: int | None = None, precision: Precision = "exact") -> dict[str, Any]:
    """Runs per hour with one local worker and with all (``workers``, default: cores), in
    the engine's ``precision``: runs of ``generations`` (the measured ones) and, from their
    pace, study runs of the dissertation's 450 generations (population 1's settings)."""
    # local: it loads the study executors and units (the fused engine), needed only here
    from evbots.studies.executors import LocalExecutor, default_workers
    from evbots.studies.units import run_chunk, run_chunks

    all_workers = workers or default_workers()
    cfg = config_from_dict({"preset": "population1-sees",
                            "simulation": {"precision": precision}}, "bench")
    out: dict[str, Any] = {"generations": generations, "population": 40,
                           "runs_per_worker": runs_per_worker, "workers": all_workers,
                           "precision": precision}
    def config(k: int) -> dict[str, Any]:
        return cfg.model_copy(update={"seed": k + 1, "generations": generations}).to_json()

    for label, w in (("1_worker", 1), ("all_workers", all_workers)):
        with LocalExecutor(w) as ex:
            for h in [ex.submit(_warm_worker, 2.0) for _ in range(w)]:
                ex.result(h)
            t0 = time.perf_counter()
            handles = [ex.submit(run_chunk, config(k), generations, {}, [])
                       for k in range(runs_per_worker * w)]
            for h in handles:
                ex.result(h)
            seconds = time.perf_counter() - t0
            if w == 1:  # the same runs in one unit, each generation in one engine call
                t0 = time.perf_counter()
                ex.result(ex.submit(run_chunks, [{"config": config(k), "target": generations,
                                                  "files": {}}
                                                 for k in range(runs_per_worker)], []))
                grouped = time.perf_counter() - t0
        out[f"runs_per_hour_{label}"] = runs_per_worker * w * 3600.0 / seconds
        out[f"runs_450_per_hour_{label}"] = out[f"runs_per_hour_{label}"] * generations / 450
    out["scaling"] = out["runs_per_hour_all_workers"] / out["runs_per_hour_1_worker"]
    out["runs_per_hour_1_worker_grouped"] = runs_per_worker * 3600.0 / grouped
    out["runs_450_per_hour_1_worker_grouped"] = (out["runs_per_hour_1_worker_grouped"]
                                                 * generations / 450)
    out["grouped_over_alone"] = (out["runs_per_hour_1_worker_grouped"]
                                 / out["runs_per_hour_1_worker"])
    return out


def bench_league(games: int = 1024, max_steps: int = 400, seed: int = 0) -> dict[str, Any]:
    """Games per minute of a league (scheduling, engine, SQLite and ratings)."""
    # local: it loads SciPy (1.5 s), needed only here
    from evbots.league import add_entrant, league_table, play_league

    with tempfile.TemporaryDirectory() as tmp:
        nets = f"{tmp}/nets.evb"
        save_networks(nets, [initial_network(np.random.default_rng(seed + k))
                             for k in range(4)])
        specs = ["kb", "random", "wanderer", "idle"] + [f"{nets}#{k}" for k in range(4)]
        warm = f"{tmp}/warm"
        for d in (warm, f"{tmp}/league"):
            for k, spec in enumerate(specs):
                add_entrant(d, f"e{k}", spec)
        play_league(warm, games=16, max_steps=20, seed=seed)
        t0 = time.perf_counter()
        summary = play_league(f"{tmp}/league", games=games, seed=seed, max_steps=max_steps)
        seconds = time.perf_counter() - t0
        table = league_table(f"{tmp}/league")
    return {"games": games, "entrants": len(specs), "seconds": seconds,
            "games_per_minute": 60.0 * games / seconds, "rounds": summary["rounds"],
            "worlds": ["test1", "test2", "test3"], "max_steps": max_steps,
            "kendall_tau": table["bradley_terry"]["kendall_tau"]}


def bench_envs(n_games: int = 80, steps: int = 150, seed: int = 0,
               torch_repeats: int = 2) -> dict[str, Any]:
    """The vector environment's step against the engine's own step (docs/rl.md): 80 games
    in ``test3`` against ``kb`` (400-step limit, finished games restarted), random learner
    actions; per-step medians in milliseconds. ``torch_repeats`` fresh-process pairs per
    thread count measure the step beside torch (0: not measured)."""
    # local: it loads evolution.config's models (0.8 s), needed only here
    from evbots.envs import CaptureTheFlagVectorEnv
    from evbots.envs.core import Match

    rng = np.random.default_rng(seed)
    actions = rng.uniform(-1.0, 1.0, (steps, n_games, 2, 2))
    # The engine: the step API's step, and the opponent's controllers before it, on a
    # batch kept full by restarting finished games (restarts not timed).
    match = Match(load_world("test3"), n_games, 400, learner_team=np.zeros(n_games),
                  opponent=_kb())
    match.reset(rng.integers(2**62, size=n_games).tolist())
    st, think = match.stepper, match._thinkers
    assert think is not None  # a learner team: the opponent's controllers think
    engine, opponent = [], []
    for t in range(steps):
        a = time.perf_counter()
        commands = think.act(st.inputs, st.active, st.steps)
        commands[:, 0::2] = actions[t]
        b = time.perf_counter()
        st.step(commands)
        c = time.perf_counter()
        engine.append(c - b)
        opponent.append(b - a)
        ended = np.flatnonzero(~st.active)
        if ended.size:
            match.reset(rng.integers(2**62, size=ended.size).tolist(), games=ended)
    env = CaptureTheFlagVectorEnv(num_envs=n_games, world="test3", opponent="kb")
    env.reset(seed=seed)
    vector = []
    for t in range(steps):
        a = time.perf_counter()
        env.step(actions[t])
        vector.append(time.perf_counter() - a)
    e_ms, o_ms = 1e3 * float(np.median(engine)), 1e3 * float(np.median(opponent))
    v_ms = 1e3 * float(np.median(vector))
    return {"games": n_games, "world": "test3", "opponent": "kb", "steps": steps,
            "engine_step_ms": e_ms, "opponent_think_ms": o_ms, "vector_step_ms": v_ms,
            "vector_over_engine": v_ms / e_ms,
            "vector_over_engine_with_opponent": v_ms / (e_ms + o_ms),
            "beside_torch": bench_envs_beside_torch(torch_repeats) if torch_repeats else None}


_TORCH_FIRST = """
import sys, time
if sys.argv[1] == "torch":
    import torch
    torch.set_num_threads(int(sys.argv[2]))
    x = torch.randn(256, 256)
    (x @ x).sum()
import numpy as np
from evbots.envs import CaptureTheFlagVectorEnv
env = CaptureTheFlagVectorEnv(num_envs=80, world="test3", opponent="kb")
env.reset(seed=0)
rng = np.random.default_rng(0)
times = []
for t in range(int(sys.argv[3])):
    a = rng.uniform(-1.0, 1.0, (80, 2, 2))
    s = time.perf_counter()
    env.step(a)
    times.append(time.perf_counter() - s)
print(1e3 * float(np.median(times[30:])))
"""


def bench_envs_beside_torch(repeats: int = 2, steps: int = 130) -> dict[str, Any] | None:
    """The vector env's median step (ms, after 30 warm-up steps) in fresh processes, plain
    and torch first, on 1 and 2 Numba threads, alternately; None where torch is not
    installed."""
    if importlib.util.find_spec("torch") is None:
        return None
    out: dict[str, Any] = {}
    for threads in (1, 2):
        env = {**os.environ, "NUMBA_NUM_THREADS": str(threads)}
        ms: dict[str, list[float]] = {"plain": [], "torch": []}
        for _ in range(repeats):
            for mode in ("plain", "torch"):
                run = subprocess.run([sys.executable, "-c", _TORCH_FIRST, mode, str(threads),
                                      str(steps)],
                                     env=env, capture_output=True, text=True, check=True)
                ms[mode].append(float(run.stdout.split()[-1]))
        plain, torch = float(np.median(ms["plain"])), float(np.median(ms["torch"]))
        out[f"{threads}_threads"] = {"plain_step_ms": plain, "torch_first_step_ms": torch,
                                     "speed_share": plain / torch}
    return out


def _kb() -> Any:
    return CONTROLLERS["kb"]


SECTIONS: dict[str, Callable[..., dict[str, Any]]] = {
            "sim": bench_sim, "network": bench_network, "generation": bench_generation,
            "options": bench_options, "precision": bench_precision,
            "evaluation": bench_evaluation, "study": bench_study,
            "league": bench_league, "envs": bench_envs}


#: Sections that play in the precision ``run_bench`` is given (the others: exact, or both).
PRECISION_SECTIONS = ("generation", "evaluation", "study")


def run_bench(sections: tuple[str, ...] = tuple(SECTIONS),
              progress: Any = None, precision: str = "exact") -> dict[str, Any]:
    """Run the chosen sections; report threads, load, peak memory and warnings too;
    ``precision``: the engine's in :data:`PRECISION_SECTIONS` (the ``precision`` section
    measures both).

    ``progress(sections_done, sections, name)`` is called before each section (``name``
    is the one starting) and once at the end (``name`` empty).
    """
    out: dict[str, Any] = {}
    load = os.getloadavg()
    compile_total = 0.0
    for k, name in enumerate(sections):
        if progress is not None:
            progress(k, len(sections), name)
        res = (SECTIONS[name](precision=precision) if name in PRECISION_SECTIONS
               else SECTIONS[name]())
        compile_total += float(res.get("compile_s", 0.0))
        out[name] = res
    if progress is not None:
        progress(len(sections), len(sections), "")
    out["compile_s"] = compile_total
    out["threads"] = numba.get_num_threads()
    out["peak_rss_mib"] = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
    out["load_average"] = [float(x) for x in load]
    warnings = [w for w in (load_warning(load), load_warning()) if w]
    warnings += [r["warning"] for r in out.values() if isinstance(r, dict) and "warning" in r]
    out["warnings"] = list(dict.fromkeys(warnings))
    return out
