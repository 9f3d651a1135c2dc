"""Isolated workers: whatever kills a task is that task's failure, never the caller's.

Each test runs twice: with workers forked from a server (what this process, with numpy
loaded, gets) and forked from a clean caller (a fresh Python that has loaded none of
the native libraries runs the tasks)."""

import json
import os
import signal
import subprocess
import sys
import threading
import time

import pytest

from lsyspipe.gallery.workers import NATIVE, Failure, run_isolated
from lsyspipe.limits import Limits


def crash(kind):
    if kind == "segfault":
        os.kill(os.getpid(), signal.SIGSEGV)
    if kind == "memory":
        return len(bytearray(1 << 33))  # 8 GiB, over the cap
    if kind == "sleep":
        time.sleep(60)
    if kind == "bug":
        raise ZeroDivisionError("a bug")
    if kind == "parent":
        return os.getppid()
    if kind == "preloaded":  # PRELOADED is imported by no test but through the preload
        return os.getppid(), PRELOADED in sys.modules
    if kind == "sleep-briefly":
        time.sleep(0.2)
        return "slept"
    return kind


#: A module nothing here imports, preloaded where a test asks for it.
PRELOADED = "xml.dom.minidom"


def worker_limits(budgets):
    """The limits of workers given ``seconds`` and ``memory``."""
    return Limits(**{f"worker_{name}": value for name, value in budgets.items()})


def in_this_process(tasks, **budgets):
    """The results of the tasks, run from this process with numpy loaded: by a server."""
    import numpy  # noqa: F401

    limits = worker_limits(budgets)
    return dict(run_isolated(crash, [(t,) for t in tasks], jobs=2, limits=limits))


def in_a_clean_caller(tasks, **budgets):
    """The results of the tasks, run by a fresh Python that loads none of the native
    libraries: its workers are forked from it."""
    script = (
        "import json, sys\n"
        "from lsyspipe.gallery.workers import Failure, run_isolated\n"
        "from tests.unit.test_workers import crash, worker_limits\n"
        f"limits = worker_limits({budgets!r})\n"
        f"got = run_isolated(crash, {[(t,) for t in tasks]!r}, jobs=2, limits=limits)\n"
        "out = {i: [isinstance(r, Failure), getattr(r, 'reason', r)] for i, r in got}\n"
        "print(json.dumps(out))\n"
        f"assert not any(name in sys.modules for name in {NATIVE!r})\n"
    )
    done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    return {
        int(index): Failure(value) if failed else value
        for index, (failed, value) in json.loads(done.stdout).items()
    }


@pytest.fixture(params=["server", "fork"])
def results(request):
    return in_this_process if request.param == "server" else in_a_clean_caller


A_SECOND_THREAD = (
    "import threading\nthreading.Thread(target=time.sleep, args=(5,), daemon=True).start()\n"
)


@pytest.mark.parametrize(
    ("before", "forked"),
    [("", True), ("import numpy\n", False), (A_SECOND_THREAD, False)],
    ids=["clean", "numpy-loaded", "a-second-thread"],
)
def test_a_clean_caller_forks_its_workers_and_another_has_them_forked_by_a_server(before, forked):
    script = (
        "import os, time\n" + before + "from lsyspipe.gallery.workers import run_isolated\n"
        "from tests.unit.test_workers import crash\n"
        "print(dict(run_isolated(crash, [('parent',)], jobs=1))[0] == os.getpid())\n"
    )
    done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True)
    assert done.stdout.strip() == str(forked), done.stderr


@pytest.mark.parametrize(("jobs", "forked"), [(1, True), (2, False)], ids=["one", "two"])
def test_one_worker_with_a_preload_is_forked_from_a_clean_caller_and_imports_it(jobs, forked):
    """One worker imports the preload itself, while its caller makes the task; several are
    forked from a server that imported it once for them."""
    script = (
        "import os, sys\nfrom lsyspipe.gallery.workers import run_isolated\n"
        "from tests.unit.test_workers import PRELOADED, crash\n"
        "got = dict(run_isolated(crash, [('preloaded',)] * 2, jobs=JOBS, preload=[PRELOADED]))\n"
        "print(all(p == os.getpid() for p, _ in got.values()), all(i for _, i in got.values()))\n"
        "assert PRELOADED not in sys.modules  # only the workers imported it\n"
    ).replace("JOBS", str(jobs))
    done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True)
    assert done.stdout.split() == [str(forked), "True"], done.stderr


def test_a_task_killed_by_a_signal_is_its_own_failure_and_the_others_finish(results):
    got = results(["segfault", "fine", "also fine"])
    assert (got[1], got[2]) == ("fine", "also fine")
    assert isinstance(got[0], Failure) and "SIGSEGV" in got[0].reason


def test_a_task_over_the_memory_cap_fails_alone(results):
    got = results(["memory", "fine"], memory=2 << 30)
    assert isinstance(got[0], Failure) and "memory cap" in got[0].reason
    assert got[1] == "fine"


def test_a_task_over_its_time_budget_is_stopped(results):
    started = time.monotonic()
    got = results(["sleep", "fine"], seconds=1.0)
    assert isinstance(got[0], Failure) and "time budget" in got[0].reason
    assert got[1] == "fine" and time.monotonic() - started < 30


def test_an_exception_that_escapes_the_task_is_reported_as_a_bug(results):
    got = results(["bug"])
    assert isinstance(got[0], Failure) and "ZeroDivisionError: a bug" in got[0].reason


@pytest.mark.slow
@pytest.mark.parametrize("server", [True, False], ids=["server", "fork"])
def test_workers_die_with_a_caller_killed_outright(server):
    """SIGKILL of the caller leaves no worker (nor the server they are forked from)."""
    script = (
        ("import numpy\n" if server else "") + "from lsyspipe.gallery.workers import run_isolated\n"
        "from tests.unit.test_workers import crash\n"
        "list(run_isolated(crash, [('sleep',), ('sleep',)], jobs=2))\n"
    )
    caller = subprocess.Popen([sys.executable, "-c", script], start_new_session=True)
    group = caller.pid  # the caller leads its own process group; its workers are in it

    def members():
        found = subprocess.run(["pgrep", "-g", str(group)], capture_output=True, text=True)
        return [int(p) for p in found.stdout.split()]

    expected = 4 if server else 3  # the caller, the server, two workers
    deadline = time.monotonic() + 30
    while len(members()) < expected and time.monotonic() < deadline:
        time.sleep(0.1)
    assert len(members()) >= expected
    os.kill(caller.pid, signal.SIGKILL)
    caller.wait()
    while members() and time.monotonic() < deadline:
        time.sleep(0.1)
    assert members() == []


def test_the_first_task_is_made_while_the_server_starts_and_the_others_one_ahead():
    """So the caller's work of making a task overlaps the workers' start and work: the
    first before any worker (this process has numpy loaded: its workers come from a server,
    which imports while the task is made), each other while a worker runs the one before."""
    import multiprocessing

    events = []

    def tasks():
        for kind in ("fine", "sleep-briefly", "third"):
            events.append(f"made {kind} with {len(multiprocessing.active_children())} worker")
            yield (kind,)

    for index, result in run_isolated(crash, tasks(), jobs=1):
        events.append(f"got {index}: {result}")
    assert events == [
        "made fine with 0 worker",
        "made sleep-briefly with 1 worker",  # while the worker runs the first
        "got 0: fine",
        "made third with 1 worker",
        "got 1: slept",
        "got 2: third",
    ]


def _then_interrupt(monkeypatch, owner, name):
    """``owner.name`` does its work, then the first time sends this process SIGINT: Ctrl-C
    coming just then (its handler runs at the next bytecode, or when unblocked)."""
    original = getattr(owner, name)
    calls = []

    def interrupted(*args, **kwargs):
        result = original(*args, **kwargs)
        calls.append(name)
        if len(calls) == 1:
            os.kill(os.getpid(), signal.SIGINT)
        return result

    monkeypatch.setattr(owner, name, interrupted)


@pytest.mark.parametrize(
    "where", ["a worker started", "a task sent", "a result received", "a task made"]
)
def test_an_interrupt_anywhere_in_the_caller_leaves_no_worker_running(monkeypatch, request, where):
    """Whatever the caller was doing when Ctrl-C came, every worker it started is dead when
    the interrupt leaves run_isolated: one left drawing would write into a gallery's
    staging folder after the caller removed it."""
    import multiprocessing.connection
    import multiprocessing.process

    import numpy  # noqa: F401  (workers from a server: this process's own start is patched)

    made = []

    def tasks():
        for kind in ("sleep-briefly", "sleep-briefly", "sleep-briefly"):
            made.append(kind)
            if where == "a task made" and len(made) == 1:  # its worker just started
                os.kill(os.getpid(), signal.SIGINT)
            yield (kind,)

    previous = signal.signal(signal.SIGINT, signal.default_int_handler)  # as the CLI's
    request.addfinalizer(lambda: signal.signal(signal.SIGINT, previous))
    # A second thread, as tqdm's monitor on a terminal: a signal this thread has blocked is
    # delivered there, and its handler still runs here at the next bytecode.
    done = threading.Event()
    threading.Thread(target=done.wait, daemon=True).start()
    request.addfinalizer(done.set)
    if where == "a worker started":
        _then_interrupt(monkeypatch, multiprocessing.process.BaseProcess, "start")
    if where == "a task sent":
        _then_interrupt(monkeypatch, multiprocessing.connection.Connection, "send")
    if where == "a result received":
        _then_interrupt(monkeypatch, multiprocessing.connection.Connection, "recv")
    before = multiprocessing.active_children()  # none, unless a test before this one leaked
    with pytest.raises(KeyboardInterrupt):
        list(run_isolated(crash, tasks(), jobs=2))
    assert [p for p in multiprocessing.active_children() if p not in before] == []
