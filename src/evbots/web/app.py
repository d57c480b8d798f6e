"""The FastAPI application of ``evbots serve``: thin routes over :mod:`evbots.web`.

=================================================  =======================================
route                                              answer
=================================================  =======================================
``GET /``                                          the page (``static/index.html``)
``GET /api/sources?task=ctf``                      runs (a damaged one with its error;
                                                   re-read only when changed), studies,
                                                   worlds, tasks, the controllers offered
                                                   for the task
``GET /api/runs/curves?run=ID&since=G``            training curves after generation G
``GET /api/study?study=ID``                        a study's page (:mod:`.studies`)
``GET /api/replay?red=&green=&world=&task=&...``   one recorded game (pooled, cached)
``POST /api/human/new``                            start a human game (:mod:`.human`)
``POST /api/human/{game}/step``                    one step with the human's command
``POST /api/human/{game}/pause``                   the game paused or resumed (recorded)
``GET /api/human/results``                         human against each controller
=================================================  =======================================

Every request passes :class:`~evbots.web.guard.Guard` first (Host allow-list, Origin and
Sec-Fetch-Site checks, the per-launch token for writes, body and URL caps). Games and
replays run in bounded pools (:mod:`.pool`, 503 beyond their queues; replays and study
pages in a worker process, so the listing never waits behind them). Errors are one-line
JSON objects ``{"error": "..."}`` of at most :data:`MAX_ERROR` characters: 400 for
malformed and out-of-range values, 403/400/413/414 from the guard, 404 for ids, runs,
generations and controllers the server does not have, 409 for a damaged run and for a
step sent to a paused game, 422 for a missing parameter, 503 when busy, 507 when the
demonstrations quota is reached; never a traceback.

**Task** (docs/tasks.md, docs/web.md): the game endpoints take a task (``task``, default
``ctf``; an unknown one is 400) and play it; the controllers offered and accepted depend
on it (:mod:`.players`).
"""

from __future__ import annotations

from collections.abc import AsyncIterator
from contextlib import asynccontextmanager
from functools import partial
from importlib import resources
from pathlib import Path
from typing import Any

from fastapi import FastAPI, Request
from fastapi.exceptions import RequestValidationError
from fastapi.responses import JSONResponse, Response
from fastapi.staticfiles import StaticFiles
from pydantic import BaseModel
from starlette.concurrency import run_in_threadpool
from starlette.exceptions import HTTPException as StarletteHTTPException

from evbots.tasks import DEFAULT_TASK
from evbots.user_errors import is_user_error
from evbots.web.guard import Guard, new_token
from evbots.web.human import GamePaused, HumanGames, Quota, QuotaFull
from evbots.web.players import BadRequest, Players, check_task, parse_int, web_tasks
from evbots.web.pool import Busy, WorkPool
from evbots.web.replay import MAX_STEPS_LIMIT, ReplayCache, check_world, replay_json, warm_worker
from evbots.web.runs import Catalogue, Damaged, Listing, NotFound, curves
from evbots.web.studies import study_view
from evbots.worlds import BUILTIN_WORLDS

__all__ = ["MAX_ERROR", "MAX_SEED", "create_app"]

#: Longest error message sent (characters); inputs are quoted as short excerpts.
MAX_ERROR = 300
#: Largest seed (the engine's seeds are unsigned 64-bit integers).
MAX_SEED = 2**64 - 1
#: Largest ``since`` generation of a curves poll.
MAX_GENERATION = 2**31 - 1


class NewGame(BaseModel):
    task: str = DEFAULT_TASK
    world: str = "test3"
    teammate: str = "kb"
    opponent: str = "kb"
    seed: int = 0
    max_steps: int = 400
    team: str = "red"


class Command(BaseModel):
    left: float
    right: float


class Pause(BaseModel):
    paused: bool = True
    reason: str = "button"


def _error(status: int, message: str, headers: dict[str, str] | None = None) -> JSONResponse:
    text = " ".join(str(message).split())
    if len(text) > MAX_ERROR:
        text = text[: MAX_ERROR - 3] + "..."
    return JSONResponse({"error": text}, status_code=status, headers=headers)


def _check_range(name: str, value: int, lo: int, hi: int) -> int:
    if not lo <= value <= hi:
        raise BadRequest(f"{name}: must be {lo}..{hi}, got {str(value)[:30]}")
    return value


def create_app(folders: list[Path], demos: Path, specs: list[str] | None = None,
               cache_size: int = 32, token: str | None = None,
               hosts: tuple[str, ...] = (), quota: Quota | None = None,
               replay_pool: tuple[int, int] = (1, 4),
               game_pool: tuple[int, int] = (1, 16), warm: bool = False) -> FastAPI:
    """The app serving ``folders`` (runs or studies), writing human games into ``demos``.

    ``specs`` are extra controller specs (``--controller``) offered to the page; ``token``
    the per-launch write token (a new random one by default, ``app.state.token``);
    ``hosts`` the names besides loopback that the ``Host`` header may carry; ``quota``
    the demonstrations quota; the pools are (workers, queue) for replays and human games;
    ``warm`` starts the replay worker process when the server starts (``evbots serve``)
    rather than at the first replay (its future is ``app.state.warmed``).
    """
    catalogue = Catalogue([Path(f) for f in folders])
    listing = Listing(catalogue)
    players = Players(catalogue, list(specs or []))
    cache = ReplayCache(cache_size)
    human = HumanGames(players, Path(demos), quota or Quota())
    replays = WorkPool("replay", *replay_pool, processes=True)
    games = WorkPool("game", *game_pool)

    @asynccontextmanager
    async def lifespan(_app: FastAPI) -> AsyncIterator[None]:
        if warm:
            app.state.warmed = replays.warm(warm_worker)
        yield
        replays.shutdown()  # the replay worker process goes with the server
        games.shutdown()

    app = FastAPI(title="evbots", docs_url=None, redoc_url=None, openapi_url=None,
                  lifespan=lifespan)
    token = token or new_token()
    app.state.token = token
    app.state.cache = cache
    app.state.human = human
    app.state.pools = {"replay": replays, "game": games}
    app.state.warm, app.state.warmed = warm, None
    app.state.listing = listing

    @app.exception_handler(NotFound)
    async def _not_found(request: Request, exc: NotFound) -> JSONResponse:
        return _error(404, str(exc))

    @app.exception_handler(Damaged)
    async def _damaged(request: Request, exc: Damaged) -> JSONResponse:
        return _error(409, str(exc))

    @app.exception_handler(GamePaused)
    async def _paused(request: Request, exc: GamePaused) -> JSONResponse:
        return _error(409, str(exc))

    @app.exception_handler(BadRequest)
    async def _bad(request: Request, exc: BadRequest) -> JSONResponse:
        return _error(400, str(exc))

    @app.exception_handler(OverflowError)
    async def _overflow(request: Request, exc: OverflowError) -> JSONResponse:
        return _error(400, "a value is out of range")

    @app.exception_handler(Busy)
    async def _busy(request: Request, exc: Busy) -> JSONResponse:
        return _error(503, str(exc), {"Retry-After": str(exc.retry_after)})

    @app.exception_handler(QuotaFull)
    async def _full(request: Request, exc: QuotaFull) -> JSONResponse:
        return _error(507, str(exc))

    @app.exception_handler(RequestValidationError)
    async def _invalid(request: Request, exc: RequestValidationError) -> JSONResponse:
        errs = exc.errors()
        first = errs[0] if errs else {}
        where = ".".join(str(x) for x in first.get("loc", ()) if x not in ("query", "body"))
        kind = str(first.get("type", ""))
        status = 422 if kind == "missing" else 400
        return _error(status, f"{where or 'request'}: {first.get('msg', 'invalid')}")

    @app.exception_handler(StarletteHTTPException)
    async def _http(request: Request, exc: StarletteHTTPException) -> JSONResponse:
        return _error(exc.status_code, exc.detail if exc.status_code != 404 else
                      f"not found: {request.url.path[:60]}")

    @app.exception_handler(Exception)
    async def _other(request: Request, exc: Exception) -> JSONResponse:
        if is_user_error(exc):
            return _error(400, str(exc))
        return _error(500, f"internal error: {type(exc).__name__}")

    static = resources.files("evbots.web").joinpath("static")

    @app.get("/")
    def index() -> Response:
        return Response(static.joinpath("index.html").read_bytes(), media_type="text/html",
                        headers={"Referrer-Policy": "no-referrer",
                                 "Cache-Control": "no-store"})

    app.mount("/static", StaticFiles(directory=str(static)), name="static")

    @app.get("/api/sources")
    def sources(task: str = DEFAULT_TASK) -> dict[str, Any]:
        check_task(task)
        runs = listing.summaries()
        damaged = {r["id"] for r in runs if r.get("error")}
        return {"runs": runs, "studies": catalogue.studies(), "worlds": list(BUILTIN_WORLDS),
                "tasks": web_tasks(), "task": task,
                "controllers": players.options(exclude=damaged, task=task),
                "demos": str(human.folder)}

    @app.get("/api/runs/curves")
    def run_curves(run: str, since: str = "-1") -> dict[str, Any]:
        return curves(catalogue.run(run), parse_int("since", since, -1, MAX_GENERATION))

    @app.get("/api/study")
    async def study_page(study: str) -> dict[str, Any]:
        # reads every run of the study: pooled with the replays, one study at a time
        return await replays.run(partial(study_view, catalogue, study), key=("study", study))

    async def _pin(name: str) -> str:
        # only a run's current best reads a database (in a thread); the rest is a lookup
        if name.startswith("run:") and "@" not in name:
            return await run_in_threadpool(players.pin, name)
        return players.pin(name)

    @app.get("/api/replay")
    async def replay(red: str, green: str = "kb", world: str = "test3", seed: str = "0",
                     max_steps: str = "400", task: str = DEFAULT_TASK) -> Response:
        steps = parse_int("max_steps", max_steps, 1, MAX_STEPS_LIMIT)
        seed_v = parse_int("seed", seed, 0, MAX_SEED)
        check_world(world)
        check_task(task)
        red_p, green_p = await _pin(red), await _pin(green)
        key = (red_p, green_p, world, seed_v, steps) + (() if task == DEFAULT_TASK
                                                        else (task,))
        body = cache.peek(key)
        if body is None:
            job = partial(replay_json, players, world, red_p, green_p, seed_v, steps, task)
            body = await replays.run(job, key=key)
            if cache.peek(key) is None:  # requests that shared the job put it once
                cache.put(key, body)
        return Response(body, media_type="application/json")

    @app.post("/api/human/new")
    async def human_new(req: NewGame) -> dict[str, Any]:
        _check_range("max_steps", req.max_steps, 1, MAX_STEPS_LIMIT)
        _check_range("seed", req.seed, 0, MAX_SEED)
        check_task(req.task)
        return await games.run(lambda: human.new(req.world, req.teammate, req.opponent,
                                                 req.seed, req.max_steps, req.team,
                                                 req.task))

    @app.post("/api/human/{game}/step")
    async def human_step(game: str, cmd: Command) -> dict[str, Any]:
        return await games.run(lambda: human.step(game, cmd.left, cmd.right))

    @app.post("/api/human/{game}/pause")
    async def human_pause(game: str, req: Pause) -> dict[str, Any]:
        return await games.run(lambda: human.pause(game, req.paused, req.reason))

    @app.get("/api/human/results")
    def human_results() -> dict[str, Any]:
        return human.results()

    app.add_middleware(Guard, token=token, hosts=hosts)
    return app
