"""The ``singingbot tune`` web app (Starlette): one page, a JSON API over one :class:`TuneSession`.

Routes: ``GET /`` the page; ``GET /api/state``; ``POST /api/drive`` ``{"values": {blendshape: weight}}`` or
``{"reset": true}``; ``POST /api/anchor`` ``{"function", "anchor", "motor", "value"}`` and/or ``"intensity"``;
``POST /api/undo``; ``POST /api/calibrate`` ``{"function", "budget"?}``; ``GET /api/diff``; ``POST /api/save``.
Every POST answers the new state (or ``{"error": one line}`` with 4xx). All session calls run on one worker
thread, in order: the sim's renderer and MediaPipe's graphs belong to it, and a slow call (a calibration)
simply queues the ones behind it.
"""

import asyncio
import json
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor
from typing import Any

from starlette.applications import Starlette
from starlette.requests import Request
from starlette.responses import HTMLResponse, JSONResponse
from starlette.routing import Route

from singingbot.errors import SingingBotError
from singingbot.tune.page import tune_page
from singingbot.tune.session import TuneInputError, TuneSession

MAX_BODY = 16384
NO_STORE = {"Cache-Control": "no-store"}


class FaceWorker:
    """One thread that owns the session (and the face's OpenGL context): every call runs there, in order."""

    def __init__(self) -> None:
        self.executor = ThreadPoolExecutor(max_workers=1, thread_name_prefix="singingbot-tune-face")

    def run(self, fn: Callable[..., Any], *args: Any) -> Any:
        """Run ``fn(*args)`` on the worker and wait (from ordinary code)."""
        return self.executor.submit(fn, *args).result()

    async def call(self, fn: Callable[..., Any], *args: Any) -> Any:
        """Run ``fn(*args)`` on the worker and await it (from a request handler)."""
        return await asyncio.wrap_future(self.executor.submit(fn, *args))

    def shutdown(self) -> None:
        self.executor.shutdown(wait=True)


def _error(status: int, message: str) -> JSONResponse:
    return JSONResponse({"error": message}, status_code=status, headers=NO_STORE)


async def _body(request: Request) -> dict:
    body = await request.body()
    if len(body) > MAX_BODY:
        raise TuneInputError(f"request body is {len(body)} bytes, more than {MAX_BODY}", status=413)
    try:
        data = json.loads(body or b"{}")
    except ValueError:
        raise TuneInputError("request body is not JSON", status=400) from None
    if not isinstance(data, dict):
        raise TuneInputError("request body must be a JSON object", status=400)
    return data


def create_app(session: TuneSession, worker: FaceWorker) -> Starlette:
    """The app over ``session``; ``worker`` runs every session call (see the module docstring)."""
    tune = _Tune(session, worker)
    routes = [
        Route("/", tune.page),
        Route("/api/state", _guarded(tune.state)),
        Route("/api/drive", _guarded(tune.drive), methods=["POST"]),
        Route("/api/anchor", _guarded(tune.anchor), methods=["POST"]),
        Route("/api/undo", _guarded(tune.undo), methods=["POST"]),
        Route("/api/calibrate", _guarded(tune.calibrate), methods=["POST"]),
        Route("/api/diff", _guarded(tune.diff)),
        Route("/api/save", _guarded(tune.save), methods=["POST"]),
    ]
    return Starlette(routes=routes)


def _guarded(handler: Callable) -> Callable:
    """``handler`` with a bad request answered as one JSON error (its status, or 422 for any SingingBotError)."""

    async def endpoint(request: Request) -> JSONResponse:
        try:
            return await handler(request)
        except TuneInputError as exc:
            return _error(exc.status, str(exc))
        except SingingBotError as exc:
            return _error(422, str(exc))

    return endpoint


class _Tune:
    """The route handlers over one session; each session call runs on ``worker``, then the new state is answered."""

    def __init__(self, session: TuneSession, worker: FaceWorker):
        self.session, self.worker = session, worker

    async def state_response(self, fn: Callable[[], Any] | None = None) -> JSONResponse:
        def work() -> dict:
            if fn is not None:
                fn()
            return self.session.state()

        return JSONResponse(await self.worker.call(work), headers=NO_STORE)

    async def page(self, request: Request) -> HTMLResponse:
        return HTMLResponse(tune_page(), headers=NO_STORE)

    async def state(self, request: Request) -> JSONResponse:
        return await self.state_response()

    async def drive(self, request: Request) -> JSONResponse:
        data = await _body(request)
        if data.get("reset") is True:
            return await self.state_response(self.session.reset_drive)
        return await self.state_response(lambda: self.session.set_drive(data.get("values")))

    async def anchor(self, request: Request) -> JSONResponse:
        data = await _body(request)
        unknown = set(data) - {"function", "anchor", "motor", "value", "intensity"}
        if unknown:
            raise TuneInputError(
                f"{sorted(unknown)[0]}: unknown field; expected function, anchor, motor, value, intensity"
            )
        return await self.state_response(
            lambda: self.session.set_anchor(
                data.get("function"),
                data.get("anchor"),
                motor=data.get("motor"),
                value=data.get("value"),
                intensity=data.get("intensity"),
            )
        )

    async def undo(self, request: Request) -> JSONResponse:
        return await self.state_response(self.session.undo)

    async def calibrate(self, request: Request) -> JSONResponse:
        data = await _body(request)
        name = data.get("function")
        if not isinstance(name, str) or not name:
            raise TuneInputError("function: expected a mapping function or Left/Right stem, e.g. jawOpen or mouthSmile")
        return await self.state_response(lambda: self.session.calibrate(name, budget=data.get("budget")))

    async def diff(self, request: Request) -> JSONResponse:
        text = await self.worker.call(self.session.diff)
        return JSONResponse({"diff": text, "output": str(self.session.output)}, headers=NO_STORE)

    async def save(self, request: Request) -> JSONResponse:
        def work() -> dict:
            saved = self.session.save()
            return dict(self.session.state(), saved_diff=saved)

        return JSONResponse(await self.worker.call(work), headers=NO_STORE)
