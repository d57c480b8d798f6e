"""Who may talk to ``evbots serve``: only the user's own browser tab (docs/web.md#security).

A server on 127.0.0.1 is reachable from every web page the user visits: a page can send
it simple requests, and a page on a name that resolves to 127.0.0.1 (DNS rebinding) can
even read its answers. :class:`Guard`, an ASGI middleware in front of every route, lets a
request through only when

==========================  ==========================================================
rule                        refused with
==========================  ==========================================================
``Host`` is a loopback name 400 ``Host 'evil.example' is not served``: ``localhost``,
(or the ``--host`` given,   ``127.0.0.1``, ``::1``, the address bound, and each
or an ``--allow-host``)     ``--allow-host``; any port
``Origin``, if sent, is     403 ``cross-origin request refused``: ``http://`` + the
this server's own           request's own ``Host``
``Sec-Fetch-Site``, if      403: ``same-origin`` or ``none`` (typed in the address
sent, is not another site   bar); ``cross-site`` and ``same-site`` (another port of
                            localhost) are refused for every ``/api/`` request
a write carries the token   403 ``this request needs the token``: every request
                            other than GET and HEAD needs the header
                            ``X-Evbots-Token`` equal to the per-launch token that
                            ``serve`` prints in its URL (``/?token=...``, as Jupyter)
the body is at most         413 ``request body over 1 MB``
:data:`MAX_BODY` bytes
the URL is at most          414 ``URL over 4096 bytes``
:data:`MAX_URL` bytes
==========================  ==========================================================

A custom header cannot be sent across origins without a CORS preflight, which this
server never grants, so a foreign page can neither write nor learn the token.
"""

from __future__ import annotations

import hmac
import json
import secrets
from collections.abc import Awaitable, Callable, Iterable
from typing import Any

__all__ = ["Guard", "LOOPBACK_NAMES", "MAX_BODY", "MAX_URL", "TOKEN_HEADER", "new_token"]

LOOPBACK_NAMES = frozenset({"localhost", "127.0.0.1", "::1"})
#: Largest request body accepted (bytes).
MAX_BODY = 1 << 20
#: Longest path plus query string accepted (bytes).
MAX_URL = 4096
TOKEN_HEADER = "x-evbots-token"
SAFE_METHODS = frozenset({"GET", "HEAD"})
WILDCARD_HOSTS = frozenset({"0.0.0.0", "::", ""})

Scope = dict[str, Any]
Receive = Callable[[], Awaitable[dict[str, Any]]]
Send = Callable[[dict[str, Any]], Awaitable[None]]


def new_token() -> str:
    """An unguessable per-launch token (32 random bytes, URL-safe)."""
    return secrets.token_urlsafe(32)


def host_name(host: str) -> str:
    """The name part of a ``Host`` header (``[::1]:8765`` -> ``::1``), lower case."""
    host = host.strip().lower()
    if host.startswith("["):
        return host[1:].split("]", 1)[0]
    if host.count(":") == 1:
        return host.split(":", 1)[0]
    return host


class Refused(Exception):
    def __init__(self, status: int, message: str) -> None:
        super().__init__(message)
        self.status = status


class Guard:
    """The ASGI middleware of the module docstring."""

    def __init__(self, app: Any, token: str, hosts: Iterable[str] = ()) -> None:
        self.app = app
        self.token = token
        self.hosts = set(LOOPBACK_NAMES) | {
            host_name(h) for h in hosts if host_name(h) not in WILDCARD_HOSTS
        }

    def check(self, scope: Scope, headers: dict[str, str]) -> None:
        """Raise :class:`Refused` unless the request may go on (module docstring)."""
        url_len = len(scope.get("raw_path") or scope["path"].encode()) + len(
            scope.get("query_string", b"")
        )
        if url_len > MAX_URL:
            raise Refused(414, f"URL over {MAX_URL} bytes")
        host = headers.get("host")
        if not host:
            raise Refused(400, "no Host header")
        name = host_name(host)
        if name not in self.hosts:
            raise Refused(
                400,
                f"Host {host[:60]!r} is not served (allowed: "
                f"{', '.join(sorted(self.hosts))}); open the URL `evbots serve` "
                "printed",
            )
        origin = headers.get("origin")
        if origin is not None and origin != f"http://{host.strip().lower()}":
            raise Refused(403, f"cross-origin request refused (Origin {origin[:60]!r})")
        site = headers.get("sec-fetch-site")
        if (
            site is not None
            and site not in ("same-origin", "none")
            and scope["path"].startswith("/api/")
        ):
            raise Refused(403, f"request from another site refused (Sec-Fetch-Site {site[:20]})")
        if scope["method"] not in SAFE_METHODS:
            given = headers.get(TOKEN_HEADER, "")
            if not hmac.compare_digest(given.encode(), self.token.encode()):
                raise Refused(
                    403,
                    "this request needs the token of the URL `evbots serve` "
                    "printed (http://HOST:PORT/?token=...); open that URL",
                )
        length = headers.get("content-length")
        if length is not None:
            try:
                n = int(length)
            except ValueError:
                raise Refused(400, "Content-Length is not an integer") from None
            if n > MAX_BODY:
                raise Refused(413, f"request body over {MAX_BODY // (1 << 20)} MB")

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        headers = {
            k.decode("latin-1").lower(): v.decode("latin-1") for k, v in scope.get("headers", [])
        }
        try:
            self.check(scope, headers)
        except Refused as exc:
            await refuse(send, exc.status, str(exc))
            return
        body = await read_body(receive)
        if body is None:
            await refuse(send, 413, f"request body over {MAX_BODY // (1 << 20)} MB")
            return
        await self.app(scope, replay_body(body, receive), send)


async def read_body(receive: Receive) -> bytes | None:
    """The whole request body, or None once it grows past :data:`MAX_BODY` (a chunked
    body has no Content-Length to check first). Bodies are small JSON objects, so
    reading them before the app does costs nothing."""
    parts: list[bytes] = []
    seen = 0
    while True:
        message = await receive()
        if message["type"] != "http.request":
            return b"".join(parts)
        chunk = message.get("body", b"")
        seen += len(chunk)
        if seen > MAX_BODY:
            return None
        parts.append(chunk)
        if not message.get("more_body", False):
            return b"".join(parts)


def replay_body(body: bytes, receive: Receive) -> Receive:
    """A ``receive`` that gives ``body`` in one message, then passes on to ``receive``
    (whose next message is the client's disconnect)."""
    sent = False

    async def again() -> dict[str, Any]:
        nonlocal sent
        if sent:
            return await receive()
        sent = True
        return {"type": "http.request", "body": body, "more_body": False}

    return again


async def refuse(send: Send, status: int, message: str) -> None:
    body = json.dumps({"error": message}).encode()
    await send(
        {
            "type": "http.response.start",
            "status": status,
            "headers": [
                (b"content-type", b"application/json"),
                (b"content-length", str(len(body)).encode()),
            ],
        }
    )
    await send({"type": "http.response.body", "body": body})
