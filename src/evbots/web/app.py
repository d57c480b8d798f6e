"""The FastAPI application of ``evbots serve``: thin routes over :mod:`evbots.web`.

=========================================  ===============================================
route                                      answer
=========================================  ===============================================
``GET /``                                  the page (``static/index.html``)
``GET /api/sources``                       runs and studies, worlds, controllers offered
``GET /api/runs/curves?run=ID&since=G``    training curves after generation G (live polls)
``GET /api/replay?red=&green=&world=&...`` one recorded game (cached, :mod:`.replay`)
``POST /api/human/new``                    start a human game (:mod:`.human`)
``POST /api/human/{game}/step``            one step with the human's command
``GET /api/human/results``                 human against each controller, Wilson 95 %
=========================================  ===============================================

Errors are one-line JSON objects ``{"error": "..."}``: 404 for ids, runs, generations and
controllers the server does not have, 400 (or 422 for a wrongly typed parameter) for
malformed values, never a traceback.
"""

from __future__ import annotations

from importlib import resources
from pathlib import Path
from typing import Any

from fastapi import FastAPI, Request
from fastapi.exceptions import RequestValidationError
from fastapi.responses import JSONResponse, Response
from fastapi.staticfiles import StaticFiles
from pydantic import BaseModel
from starlette.exceptions import HTTPException as StarletteHTTPException

from evbots.web.human import HumanGames
from evbots.web.players import BadRequest, Players
from evbots.web.replay import MAX_STEPS_LIMIT, ReplayCache, check_world, play_replay
from evbots.web.runs import Catalogue, NotFound, curves

__all__ = ["create_app"]


class NewGame(BaseModel):
    world: str = "test3"
    teammate: str = "kb"
    opponent: str = "kb"
    seed: int = 0
    max_steps: int = 400
    team: str = "red"


class Command(BaseModel):
    left: float
    right: float


def _error(status: int, message: str) -> JSONResponse:
    return JSONResponse({"error": " ".join(str(message).split())}, status_code=status)


def _check_steps(max_steps: int) -> int:
    if not 1 <= max_steps <= MAX_STEPS_LIMIT:
        raise BadRequest(f"max_steps: must be 1..{MAX_STEPS_LIMIT}, got {max_steps}")
    return max_steps


def create_app(folders: list[Path], demos: Path, specs: list[str] | None = None,
               cache_size: int = 32) -> FastAPI:
    """The app serving ``folders`` (runs or studies), writing human games into ``demos``.

    ``specs`` are extra controller specs (``--controller``) offered to the page.
    """
    from evbots.worlds import BUILTIN_WORLDS

    catalogue = Catalogue([Path(f) for f in folders])
    players = Players(catalogue, list(specs or []))
    cache = ReplayCache(cache_size)
    human = HumanGames(players, Path(demos))
    app = FastAPI(title="evbots", docs_url=None, redoc_url=None, openapi_url=None)
    app.state.cache = cache
    app.state.human = human

    @app.exception_handler(NotFound)
    async def _not_found(request: Request, exc: NotFound) -> JSONResponse:
        return _error(404, str(exc))

    @app.exception_handler(BadRequest)
    async def _bad(request: Request, exc: BadRequest) -> JSONResponse:
        return _error(400, str(exc))

    @app.exception_handler(RequestValidationError)
    async def _invalid(request: Request, exc: RequestValidationError) -> JSONResponse:
        errs = exc.errors()
        first = errs[0] if errs else {}
        where = ".".join(str(x) for x in first.get("loc", ()) if x not in ("query", "body"))
        return _error(422, f"{where or 'request'}: {first.get('msg', 'invalid')}")

    @app.exception_handler(StarletteHTTPException)
    async def _http(request: Request, exc: StarletteHTTPException) -> JSONResponse:
        return _error(exc.status_code, exc.detail if exc.status_code != 404 else
                      f"not found: {request.url.path}")

    @app.exception_handler(Exception)
    async def _other(request: Request, exc: Exception) -> JSONResponse:
        from evbots.cli.errors import is_user_error

        if is_user_error(exc):
            return _error(400, str(exc))
        return _error(500, f"internal error: {type(exc).__name__}")

    static = resources.files("evbots.web").joinpath("static")

    @app.get("/")
    def index() -> Response:
        return Response(static.joinpath("index.html").read_bytes(), media_type="text/html")

    app.mount("/static", StaticFiles(directory=str(static)), name="static")

    @app.get("/api/sources")
    def sources() -> dict[str, Any]:
        return {"runs": [r.summary() for r in catalogue.runs()],
                "studies": catalogue.studies(), "worlds": list(BUILTIN_WORLDS),
                "controllers": players.options(), "demos": str(human.folder)}

    @app.get("/api/runs/curves")
    def run_curves(run: str, since: int = -1) -> dict[str, Any]:
        return curves(catalogue.run(run), since)

    @app.get("/api/replay")
    def replay(red: str, green: str = "kb", world: str = "test3", seed: int = 0,
               max_steps: int = 400) -> Response:
        _check_steps(max_steps)
        if seed < 0:
            raise BadRequest(f"seed: must be >= 0, got {seed}")
        check_world(world)
        red_p, green_p = players.pin(red), players.pin(green)
        key = (red_p, green_p, world, seed, max_steps)

        def compute() -> dict[str, Any]:
            rec = play_replay(world, players.resolve(red_p), players.resolve(green_p), seed,
                              max_steps)
            rec.update(red=red_p, green=green_p)
            return rec

        return Response(cache.get(key, compute), media_type="application/json")

    @app.post("/api/human/new")
    def human_new(req: NewGame) -> dict[str, Any]:
        _check_steps(req.max_steps)
        return human.new(req.world, req.teammate, req.opponent, req.seed, req.max_steps,
                         req.team)

    @app.post("/api/human/{game}/step")
    def human_step(game: str, cmd: Command) -> dict[str, Any]:
        return human.step(game, cmd.left, cmd.right)

    @app.get("/api/human/results")
    def human_results() -> dict[str, Any]:
        return human.results()

    return app
