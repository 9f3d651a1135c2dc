"""Tasks run in worker processes, each isolated from the others and from its caller.

A gallery renders its specs in worker processes, and what kills one spec (a signal from a
native library, memory exhausted, a time budget spent) is that spec's failure, never the
whole build's: its worker is replaced and the others go on. A worker's state never depends
on what the caller did before (fonts loaded, caches filled): it is forked from the caller
itself only while the caller is as clean as a fresh process would be (one thread, none of
:data:`NATIVE` loaded, as the command line is), and otherwise from a clean ``forkserver``,
which costs a Python start and the imports again. Each has a memory cap (``RLIMIT_AS``),
each task a time budget, and a worker dies with its caller (it watches a pipe that only the
caller's death closes), so a killed build leaves no worker behind.
"""

from __future__ import annotations

import contextlib
import importlib
import multiprocessing
import multiprocessing.connection
import multiprocessing.forkserver
import os
import resource
import signal
import sys
import threading
import time
from collections.abc import Callable, Iterable, Iterator, Sequence
from dataclasses import dataclass
from typing import Any

from ..limits import DEFAULT, Limits

__all__ = ["NATIVE", "Failure", "run_isolated"]
#: The libraries that hold native state a task could depend on (fonts, caches, a drawing
#: surface): a caller that has loaded one is not forked, its workers come from a server.
NATIVE = ("cairocffi", "cairosvg", "PIL", "matplotlib", "numpy")


@dataclass(frozen=True)
class Failure:
    """Why a task gave no result: its worker died or ran out of time."""

    reason: str


def run_isolated(
    function: Callable[..., Any],
    tasks: Iterable[tuple[Any, ...]],
    jobs: int,
    *,
    limits: Limits = DEFAULT,
    preload: Sequence[str] = (),
) -> Iterator[tuple[int, Any]]:
    """``function(*task)`` for each task in ``jobs`` worker processes, each held to the
    limits' ``worker_memory`` (its address space); yields ``(index, result)`` as they finish
    (``index`` counts the tasks from 0 in the order taken), a :class:`Failure` as the result
    of a task whose worker died or overran ``worker_seconds`` (that worker is replaced by a
    fresh one). Tasks are taken from ``tasks`` one ahead of the workers: the first while
    its worker starts (once it is forked, or while the server it is forked from imports),
    each other once the one before was sent, so that making them (in this process)
    overlaps the workers' start and work.
    Exceptions are the function's to catch: one that escapes is a failure too.

    ``preload``: modules every task imports, imported once by the server workers fork from
    (by the worker itself where it is the only one, forked from the caller)."""
    waiting = enumerate(tasks)
    seconds, memory = limits.worker_seconds, limits.worker_memory
    upcoming: tuple[int, tuple[Any, ...]] | None = None
    exhausted = False
    alive: list[_Worker] = []  # each worker from its start to its stop, whatever it is doing
    idle: list[_Worker] = []
    busy: dict[Any, tuple[_Worker, int, float]] = {}  # a worker's pipe: it, its task, start
    if _context(function, preload, jobs).get_start_method() == "forkserver":
        # A worker's start waits for the server's imports: let them run while the first
        # task is made here.
        multiprocessing.forkserver.ensure_running()
        upcoming = next(waiting, None)
        exhausted = upcoming is None
    try:
        while True:
            while not exhausted and len(busy) < jobs:
                worker = (
                    idle.pop() if idle else _Worker.start(function, memory, alive, preload, jobs)
                )
                if upcoming is None:
                    upcoming = next(waiting, None)
                if upcoming is None:  # there were no tasks at all
                    exhausted = True
                    idle.append(worker)
                    break
                index, task = upcoming
                busy[worker.pipe] = (worker, index, time.monotonic())
                worker.pipe.send(task)
                upcoming = next(waiting, None)
                exhausted = upcoming is None
            if not busy:
                break
            yield from _finished(busy, idle, alive, seconds)
    finally:
        while alive:  # one left running could write into what the caller removes next
            alive[-1].stop(alive)


def _finished(
    busy: dict[Any, tuple[_Worker, int, float]],
    idle: list[_Worker],
    alive: list[_Worker],
    seconds: float,
) -> Iterator[tuple[int, Any]]:
    """Wait for a busy worker to answer, or the first time budget to run out; yield what
    each that answered gave (it is idle again, or stopped where it died), and a failure for
    each over its budget (stopped)."""
    now = time.monotonic()
    deadline = min(started + seconds for _, _, started in busy.values())
    for pipe in multiprocessing.connection.wait(list(busy), max(0.0, deadline - now)):
        worker, index, _ = busy.pop(pipe)
        outcome = worker.receive()
        if isinstance(outcome, Failure):
            worker.stop(alive)
        else:
            idle.append(worker)
        yield index, outcome
    for pipe, (worker, index, started) in list(busy.items()):
        if time.monotonic() - started > seconds:
            del busy[pipe]
            worker.stop(alive)
            yield index, Failure(f"took longer than {seconds:g} s (the time budget)")


def _context(function: Callable[..., Any], preload: Sequence[str], jobs: int) -> Any:
    """Fork from the caller where it is clean now (a progress bar may have started a thread
    since the last worker) and nothing is to be preloaded or there is one worker (which
    then imports the preload itself, while the caller makes its task): a fork costs a
    millisecond, a server's start a Python start and the function's module imported (a
    tenth of a second), which pays where several workers would import the same libraries
    (a quarter of a second each for numpy and cairocffi, which parses cairo's declarations
    as it is imported)."""
    clean = threading.active_count() == 1 and not any(name in sys.modules for name in NATIVE)
    if clean and (not preload or jobs == 1):
        return multiprocessing.get_context("fork")
    context = multiprocessing.get_context("forkserver")
    # The server imports these once; each worker is forked from it ready.
    context.set_forkserver_preload([function.__module__, *preload])
    return context


@dataclass
class _Worker:
    process: Any
    pipe: Any
    life: Any  # never written: the worker sees it close when the caller dies

    @classmethod
    def start(
        cls,
        function: Callable[..., Any],
        memory: int,
        alive: list[_Worker],
        preload: Sequence[str] = (),
        jobs: int = 1,
    ) -> _Worker:
        """A worker running ``function``, in ``alive`` before its process starts: a stop
        signal may be handled at any bytecode (in whichever thread it was delivered to), and
        the caller's cleanup must find every worker. A forked one closes its copies of the
        caller's ends of its own pipes and of the other workers': a worker holding a life
        pipe's writing end would outlive the caller."""
        context = _context(function, preload, jobs)
        mine, theirs = context.Pipe()
        life_theirs, life = context.Pipe(duplex=False)
        forked = context.get_start_method() == "fork"
        ours = [(mine, life), *((w.pipe, w.life) for w in alive)]
        inherited = [c for pair in ours for c in pair] if forked else []
        for stream in (sys.stdout, sys.stderr) if forked else ():
            with contextlib.suppress(AttributeError, OSError, ValueError):
                stream.flush()  # or a forked worker would write again what is buffered
        process = context.Process(
            target=_serve,
            args=(function, theirs, life_theirs, memory, inherited, preload if forked else ()),
            daemon=True,
        )
        worker = cls(process, mine, life)
        alive.append(worker)
        # A signal that came before the worker set its handlers would run the caller's there.
        blocked = signal.pthread_sigmask(signal.SIG_BLOCK, _STOPPING)
        try:
            process.start()
        finally:
            signal.pthread_sigmask(signal.SIG_SETMASK, blocked)
        theirs.close()
        life_theirs.close()
        return worker

    def receive(self) -> Any:
        """The result of the task sent, or why there is none (the worker then is dead)."""
        try:
            message = self.pipe.recv()
        except EOFError:  # it died before it could answer
            self.process.join()
            return Failure(_death(self.process.exitcode))
        if isinstance(message, _Escaped):
            return Failure(f"internal error: {message.text}")
        return message.value

    def stop(self, alive: list[_Worker]) -> None:
        """Kill the worker, wait for it to be gone, and take it out of ``alive``. A start
        interrupted after the fork leaves a process whose pid the caller never got: it was
        sent no task, and it exits by itself once its life pipe is closed here."""
        if self.process.pid is not None:
            self.process.kill()
            self.process.join()
        self.pipe.close()
        self.life.close()
        alive.remove(self)


def _death(code: int | None) -> str:
    if code is not None and code < 0:
        reason = f"its worker was killed by {signal.Signals(-code).name}"
        if -code in (signal.SIGSEGV, signal.SIGBUS, signal.SIGABRT):
            reason += " (a native library crashed; this is a bug, please report it)"
        return reason
    return f"its worker exited with status {code} without a result"


#: The signals that stop a build (see :func:`lsyspipe.cli.main`).
_STOPPING = {signal.SIGINT, signal.SIGTERM}


@dataclass(frozen=True)
class _Result:
    value: Any


@dataclass(frozen=True)
class _Escaped:
    text: str


def _serve(
    function: Callable[..., Any],
    pipe: Any,
    life: Any,
    memory: int,
    inherited: Sequence[Any],
    preload: Sequence[str] = (),
) -> None:
    """In the worker: die with the caller, cap memory, import ``preload`` (what a server
    would have, skipping what is missing, as it does), then run the tasks sent, one by
    one."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # the parent decides when to stop
    signal.signal(signal.SIGTERM, signal.SIG_DFL)  # not a forked caller's handler
    signal.pthread_sigmask(signal.SIG_UNBLOCK, _STOPPING)
    for connection in inherited:
        connection.close()
    threading.Thread(target=_exit_when_closed, args=(life,), daemon=True).start()
    resource.setrlimit(resource.RLIMIT_AS, (memory, memory))
    for name in preload:
        with contextlib.suppress(ImportError):
            importlib.import_module(name)
    while True:
        try:
            task = pipe.recv()
        except EOFError:
            return
        try:
            message: Any = _Result(function(*task))
        except MemoryError:
            message = _Escaped(f"MemoryError: over the worker's memory cap of {memory >> 20:,} MiB")
        except Exception as error:
            message = _Escaped(f"{type(error).__name__}: {error}")
        pipe.send(message)


def _exit_when_closed(life: Any) -> None:
    """Wait for the caller's end of ``life`` to close (it never writes), then exit at once:
    the caller is gone, killed outright perhaps, and nobody wants the result any more."""
    with contextlib.suppress(EOFError, OSError):
        life.recv()
    os._exit(1)
