"""The live page's server: a Starlette app, run by Uvicorn (the optional extra ``serve``).

- ``/`` lists the specs under the paths; ``/spec/NAME`` shows one, ``/spec/NAME/view`` is
  its view as an HTML fragment (with the controls' ``n``, ``angle``, ``seed``), and
  ``/thumb/NAME.svg`` its small picture;
- ``/events`` is a stream of server-sent events: the name of each spec whose file changed
  (``*`` when the list itself did), from ``watchfiles`` watching the paths; the page fetches
  the view again on each, and a newer fetch replaces an older one, so the last save wins;
- a request whose ``Host`` is not the address served is refused (400), against DNS
  rebinding; anything else than those routes is 404, and a name is looked up among the
  specs found, never taken as a path;
- each view is made in a worker thread, off the event loop, under the limits of ``render``
  and a time limit, so that a heavy spec blocks neither the others nor the events.
"""

from __future__ import annotations

import asyncio
import contextlib
from collections.abc import AsyncIterator
from pathlib import Path
from typing import Any

import anyio
from starlette.applications import Starlette
from starlette.middleware import Middleware
from starlette.middleware.trustedhost import TrustedHostMiddleware
from starlette.requests import Request
from starlette.responses import HTMLResponse, Response
from starlette.routing import Route

from ..limits import DEFAULT, Limits
from .views import Controls, Library, View, view

__all__ = ["REDRAW_SECONDS", "make_app", "run"]

#: The longest a view may take to make before the page says so instead.
REDRAW_SECONDS = 20.0
#: Views made at once (each in a thread of its own).
AT_ONCE = 2


class _Events:
    """The clients listening for changes: a queue each."""

    def __init__(self) -> None:
        self.queues: set[asyncio.Queue[str]] = set()

    def send(self, name: str) -> None:
        for queue in self.queues:
            queue.put_nowait(name)


def run(
    paths: list[Path], host: str, port: int, *, ready: Any = None, limits: Limits = DEFAULT
) -> None:
    """Serve the specs under ``paths`` at ``host:port`` until interrupted (Ctrl-C stops it
    within a second); ``ready(url)`` once it listens."""
    import uvicorn

    from ..errors import LsysError

    missing = [str(p) for p in paths if not p.exists()]
    if missing:
        raise LsysError(f"{', '.join(missing)}: no such file or folder")
    config = uvicorn.Config(
        make_app(paths, host, limits=limits),
        host=host,
        port=port,
        log_level="warning",
        timeout_graceful_shutdown=1,
    )
    server = uvicorn.Server(config)

    async def serving() -> None:  # ready once it listens, not once it has started
        task = asyncio.create_task(server.serve())
        while not server.started and not task.done():
            await asyncio.sleep(0.01)
        if server.started and ready is not None:
            ready(f"http://{host}:{port}/")
        await task

    asyncio.run(serving())


def make_app(paths: list[Path], host: str, *, limits: Limits = DEFAULT) -> Starlette:
    """The app serving the specs under ``paths`` to clients that ask for ``host``."""
    site = _Site(Library(paths), limits)
    allowed = sorted({host, "localhost", "127.0.0.1", "[::1]", "::1"})
    return Starlette(
        routes=[
            Route("/", site.index),
            Route("/spec/{name}", site.spec_page),
            Route("/spec/{name}/view", site.fragment),
            Route("/thumb/{name}.svg", site.thumb),
            Route("/events", site.stream),
        ],
        middleware=[Middleware(TrustedHostMiddleware, allowed_hosts=allowed)],
        lifespan=site.watching,
    )


class _Site:
    """The app's handlers: over the specs of ``library``, each view made under ``limits``
    in a worker thread (:data:`AT_ONCE` at once)."""

    def __init__(self, library: Library, limits: Limits) -> None:
        from jinja2 import Environment, PackageLoader, select_autoescape

        self.library, self.limits, self.events = library, limits, _Events()
        self.pages = Environment(loader=PackageLoader("lsyspipe"), autoescape=select_autoescape())
        self.limiter = anyio.CapacityLimiter(AT_ONCE)

    async def made(self, name: str, controls: Controls) -> View:
        """The view of ``name``, or why it took too long."""
        try:
            with anyio.fail_after(REDRAW_SECONDS):
                return await anyio.to_thread.run_sync(
                    lambda: view(self.library, name, controls, limits=self.limits),
                    limiter=self.limiter,
                    abandon_on_cancel=True,
                )
        except TimeoutError:
            said = f"{name}: drawing took longer than {REDRAW_SECONDS:g} s; lower the depth"
            return View(name, problems=[said])

    async def shown(self, request: Request, controls: Controls | None = None) -> View | None:
        """The view of the spec the request names, if it is one under the paths."""
        name = request.path_params["name"]
        if await anyio.to_thread.run_sync(self.library.path_of, name) is None:
            return None
        return await self.made(name, controls or Controls())

    def page(self, **values: Any) -> Response:
        return HTMLResponse(self.pages.get_template("live.html").render(**values))

    async def index(self, request: Request) -> Response:
        return self.page(
            page="index", names=sorted(await anyio.to_thread.run_sync(self.library.files))
        )

    async def spec_page(self, request: Request) -> Response:
        shown = await self.shown(request)
        return _not_found() if shown is None else self.page(page="spec", view=shown)

    async def fragment(self, request: Request) -> Response:
        shown = await self.shown(request, _controls(request))
        return _not_found() if shown is None else self.page(page="view", view=shown)

    async def thumb(self, request: Request) -> Response:
        shown = await self.shown(request)
        if shown is None:
            return _not_found()
        return Response(shown.drawing, media_type="image/svg+xml")

    async def stream(self, request: Request) -> Response:
        """The events: a change's name as each file changes, for as long as it listens."""
        from sse_starlette.sse import EventSourceResponse

        queue: asyncio.Queue[str] = asyncio.Queue()
        self.events.queues.add(queue)

        async def changes() -> AsyncIterator[dict[str, str]]:
            try:
                yield {"event": "hello", "data": ""}
                while True:
                    yield {"event": "changed", "data": await queue.get()}
            finally:
                self.events.queues.discard(queue)

        return EventSourceResponse(changes(), ping=10)

    @contextlib.asynccontextmanager
    async def watching(self, app: Starlette) -> AsyncIterator[None]:
        """The file watcher, for as long as the app runs."""
        task = asyncio.create_task(_watch(self.library, self.events))
        try:
            yield
        finally:
            task.cancel()
            with contextlib.suppress(asyncio.CancelledError, Exception):
                await task


def _not_found() -> Response:
    """What a path that names no spec under the paths gets."""
    return Response("not found", status_code=404)


def _controls(request: Request) -> Controls:
    """The controls a view is asked for with (what cannot be read is the file's value)."""
    given = request.query_params

    def number(key: str, kind: Any) -> Any:
        try:
            return kind(given[key]) if given.get(key) not in (None, "") else None
        except ValueError:
            return None

    named = tuple(
        (key[2:], value)
        for key in sorted(given)
        if key.startswith("c.") and (value := number(key, float)) is not None
    )
    return Controls(number("n", int), number("angle", float), number("seed", int), named)


async def _watch(library: Library, events: _Events) -> None:
    """Tell the clients the name of each spec whose file changed (``*`` for any file
    added or removed), for as long as the app runs; a folder that goes is watched again
    when it comes back."""
    from watchfiles import Change, awatch

    while True:
        roots = [p for p in library.paths if p.exists()]
        if not roots:
            await asyncio.sleep(0.5)
            continue
        try:
            async for changes in awatch(*roots, debounce=50, step=20, recursive=False):
                for change, where in changes:
                    path = Path(where)
                    if path.suffix == ".yaml":
                        events.send(path.stem)
                    if change != Change.modified:
                        events.send("*")
        except (OSError, RuntimeError):  # a folder renamed away: watch what is there
            await asyncio.sleep(0.5)
