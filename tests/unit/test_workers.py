"""Isolated workers: whatever kills a task is that task's failure, never the caller's."""

import os
import signal
import time

import pytest

from lsyspipe.workers import Failure, run_isolated


def crash(kind):
    if kind == "segfault":
        os.kill(os.getpid(), signal.SIGSEGV)
    if kind == "memory":
        return len(bytearray(1 << 33))  # 8 GiB, over the cap
    if kind == "sleep":
        time.sleep(60)
    if kind == "bug":
        raise ZeroDivisionError("a bug")
    return kind


def results(tasks, **budgets):
    return dict(run_isolated(crash, [(t,) for t in tasks], jobs=2, **budgets))


def test_a_task_killed_by_a_signal_is_its_own_failure_and_the_others_finish():
    got = results(["segfault", "fine", "also fine"])
    assert (got[1], got[2]) == ("fine", "also fine")
    assert isinstance(got[0], Failure) and "SIGSEGV" in got[0].reason


def test_a_task_over_the_memory_cap_fails_alone():
    got = results(["memory", "fine"], memory=2 << 30)
    assert isinstance(got[0], Failure) and "memory cap" in got[0].reason
    assert got[1] == "fine"


def test_a_task_over_its_time_budget_is_stopped():
    started = time.monotonic()
    got = results(["sleep", "fine"], seconds=1.0)
    assert isinstance(got[0], Failure) and "time budget" in got[0].reason
    assert got[1] == "fine" and time.monotonic() - started < 30


def test_an_exception_that_escapes_the_task_is_reported_as_a_bug():
    got = results(["bug"])
    assert isinstance(got[0], Failure) and "ZeroDivisionError: a bug" in got[0].reason


@pytest.mark.slow
def test_workers_die_with_a_caller_killed_outright(tmp_path):
    """SIGKILL of the caller leaves no worker (nor the server they are forked from)."""
    import subprocess
    import sys

    script = (
        "from lsyspipe.workers import run_isolated\n"
        "from tests.unit.test_workers import crash\n"
        "list(run_isolated(crash, [('sleep',), ('sleep',)], jobs=2))\n"
    )
    caller = subprocess.Popen([sys.executable, "-c", script], start_new_session=True)
    group = caller.pid  # the caller leads its own process group; its workers are in it

    def members():
        found = subprocess.run(["pgrep", "-g", str(group)], capture_output=True, text=True)
        return [int(p) for p in found.stdout.split()]

    deadline = time.monotonic() + 30
    while len(members()) < 4 and time.monotonic() < deadline:  # caller, server, 2 workers
        time.sleep(0.1)
    assert len(members()) >= 4
    os.kill(caller.pid, signal.SIGKILL)
    caller.wait()
    while members() and time.monotonic() < deadline:
        time.sleep(0.1)
    assert members() == []
