"""The survey web app (Starlette): consent, one clip and three ratings per question, admin counts.

Routes: ``GET /`` consent, ``POST /api/consent``, ``GET /survey``, ``GET /api/state`` (the current question; its
first serving time is stored), ``POST /api/answer``, ``GET /media/<token>.mp4`` (only clip names listed in
the manifest, matched exactly: nothing else of the study folder is reachable), ``GET /admin`` and
``GET /api/admin`` (token in ``Authorization: Bearer`` or ``?token=``). A participant is a random id in an
HttpOnly cookie; no route returns ratings, methods, songs or another participant's anything.
"""

import hmac
import json
import math
import random
import secrets

from starlette.applications import Starlette
from starlette.concurrency import run_in_threadpool
from starlette.requests import Request
from starlette.responses import FileResponse, HTMLResponse, JSONResponse, RedirectResponse, Response
from starlette.routing import Route

from singingbot.study.manifest import Manifest
from singingbot.study.pages import CRITERIA_TEXT, admin_page, consent_page, survey_page
from singingbot.study.store import Rejected, StudyStore

COOKIE = "sb_participant"
MAX_BODY = 4096
NO_STORE = {"Cache-Control": "no-store"}
CRITERIA = tuple(k for k, _, _ in CRITERIA_TEXT)


def _error(status: int, message: str) -> JSONResponse:
    return JSONResponse({"error": message}, status_code=status, headers=NO_STORE)


async def _json_body(request: Request) -> dict:
    body = await request.body()
    if len(body) > MAX_BODY:
        raise Rejected(413, f"request body is {len(body)} bytes, more than {MAX_BODY}")
    try:
        data = json.loads(body)
    except ValueError:
        raise Rejected(400, "request body is not JSON") from None
    if not isinstance(data, dict):
        raise Rejected(400, "request body must be a JSON object")
    return data


def parse_answer(data: dict) -> tuple[int, dict[str, int], float]:
    """``(position, ratings, watched_s)`` from an answer body; Rejected(422) naming the first bad field."""
    ratings = {}
    for key in CRITERIA:
        value = data.get(key)
        if value is None:
            raise Rejected(422, f"{key}: missing rating; rate all three items (integers 1-5)")
        if isinstance(value, bool) or not isinstance(value, int):
            raise Rejected(422, f"{key}: expected an integer rating from 1 to 5, got {json.dumps(value)}")
        if not 1 <= value <= 5:
            raise Rejected(422, f"{key}: rating {value} is outside 1-5")
        ratings[key] = value
    position = data.get("position")
    if isinstance(position, bool) or not isinstance(position, int):
        raise Rejected(422, f"position: expected the question's integer position, got {json.dumps(position)}")
    watched = data.get("watched_s")
    if isinstance(watched, bool) or not isinstance(watched, int | float) or not math.isfinite(watched) or watched < 0:
        raise Rejected(422, f"watched_s: expected the seconds of the clip watched, got {json.dumps(watched)}")
    unknown = sorted(set(data) - {*CRITERIA, "position", "watched_s"})
    if unknown:
        raise Rejected(422, f"unknown field(s): {', '.join(unknown)}")
    return position, ratings, float(watched)


def create_app(manifest: Manifest, store: StudyStore, *, admin_token: str) -> Starlette:
    """The ASGI app serving ``manifest``'s study and storing answers in ``store``.

    Parameters
    ----------
    manifest : the study (its clips are the only files served)
    store : the responses database
    admin_token : secret for ``/admin`` and ``/api/admin``
    """
    survey = _Survey(manifest, store, admin_token)
    routes = [
        Route("/", survey.home, methods=["GET"]),
        Route("/survey", survey.survey, methods=["GET"]),
        Route("/api/consent", survey.consent, methods=["POST"]),
        Route("/api/state", survey.state, methods=["GET"]),
        Route("/api/answer", survey.answer, methods=["POST"]),
        Route("/media/{name}", survey.media, methods=["GET"]),
        Route("/admin", survey.admin, methods=["GET"]),
        Route("/api/admin", survey.admin_json, methods=["GET"]),
    ]
    return Starlette(routes=routes)


class _Survey:
    """The route handlers of one study: participants by cookie, questions in each one's order, admin counts."""

    def __init__(self, manifest: Manifest, store: StudyStore, admin_token: str):
        self.manifest, self.store, self.admin_token = manifest, store, admin_token
        self.clips = {q.clip: manifest.media / q.clip for q in manifest.questions}
        self.clip_of = {q.number: q.clip for q in manifest.questions}
        self.numbers = [q.number for q in manifest.questions]

    async def current(self, request: Request):  # noqa: ANN201
        return await run_in_threadpool(self.store.participant, request.cookies.get(COOKIE))

    async def consent(self, request: Request) -> Response:
        participant = await self.current(request)
        if participant is None:
            try:
                data = await _json_body(request)
            except Rejected as exc:
                return _error(exc.status, exc.message)
            if data.get("consent") is not True:
                return _error(422, 'consent: the study needs your consent ("consent": true) to start')
            seed = secrets.randbits(32)
            order = random.Random(seed).sample(self.numbers, len(self.numbers))
            pid = await run_in_threadpool(self.store.create_participant, order, seed)
            status = 201
        else:
            pid, status = participant.id, 200
        response = JSONResponse({"next": "/survey"}, status_code=status, headers=NO_STORE)
        response.set_cookie(COOKIE, pid, max_age=30 * 24 * 3600, httponly=True, samesite="strict")
        return response

    async def home(self, request: Request) -> Response:
        if await self.current(request) is not None:
            return RedirectResponse("/survey", status_code=303)
        return HTMLResponse(consent_page(len(self.numbers), self.manifest.clip_s), headers=NO_STORE)

    async def survey(self, request: Request) -> Response:
        if await self.current(request) is None:
            return RedirectResponse("/", status_code=303)
        return HTMLResponse(survey_page(self.manifest.reference), headers=NO_STORE)

    async def state(self, request: Request) -> Response:
        participant = await self.current(request)
        if participant is None:
            return _error(401, "unknown participant: open the consent page to start the study")
        total = len(participant.order)
        if participant.completed or participant.answered >= total:
            return JSONResponse({"position": total, "total": total, "done": True}, headers=NO_STORE)
        position = participant.answered
        await run_in_threadpool(self.store.serve, participant.id, position)
        clip = self.clip_of[participant.order[position]]
        return JSONResponse(
            {"position": position, "total": total, "done": False, "clip": f"/media/{clip}"}, headers=NO_STORE
        )

    async def answer(self, request: Request) -> Response:
        try:
            pid = request.cookies.get(COOKIE)
            if not pid:
                raise Rejected(401, "unknown participant: open the consent page to start the study")
            position, ratings, watched = parse_answer(await _json_body(request))
            result = await run_in_threadpool(self.store.submit, pid, position, ratings, watched)
        except Rejected as exc:
            return _error(exc.status, exc.message)
        return JSONResponse(
            {"stored": True, "answered": result.answered, "done": result.completed}, status_code=201, headers=NO_STORE
        )

    async def media(self, request: Request) -> Response:
        path = self.clips.get(request.path_params["name"])
        if path is None:
            return Response("Not Found", status_code=404, media_type="text/plain")
        return FileResponse(path, media_type="video/mp4")

    def denied(self, request: Request) -> Response | None:
        """None if the request carries the admin token, else the 401/403 answer."""
        given = request.query_params.get("token") or ""
        header = request.headers.get("authorization", "")
        if header.lower().startswith("bearer "):
            given = header[7:].strip()
        if not given:
            return _error(401, "admin token required (Authorization: Bearer TOKEN or ?token=TOKEN)")
        if not hmac.compare_digest(given.encode(), self.admin_token.encode()):
            return _error(403, "wrong admin token")
        return None

    async def admin(self, request: Request) -> Response:
        denied = self.denied(request)
        if denied is not None:
            return denied
        counts = await run_in_threadpool(self.store.counts)
        return HTMLResponse(admin_page(counts, len(self.numbers)), headers=NO_STORE)

    async def admin_json(self, request: Request) -> Response:
        denied = self.denied(request)
        if denied is not None:
            return denied
        counts = await run_in_threadpool(self.store.counts)
        return JSONResponse({**counts, "questions": len(self.numbers)}, headers=NO_STORE)
