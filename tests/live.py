"""A real ``lsyspipe serve``, started for a test on 127.0.0.1 and reached there only."""

import contextlib
import os
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

HOST = "127.0.0.1"


def free_port() -> int:
    with socket.socket() as s:
        s.bind((HOST, 0))
        return s.getsockname()[1]


@contextlib.contextmanager
def serving(*paths: Path, extra: tuple[str, ...] = ()):
    """The server's process and its address, serving ``paths``; stopped as Ctrl-C does."""
    port = free_port()
    command = [sys.executable, "-m", "lsyspipe", "serve", *map(str, paths), "--host", HOST]
    process = subprocess.Popen(
        [*command, "--port", str(port), *extra],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env={**os.environ, "PYTHONUNBUFFERED": "1"},
    )
    try:
        line = process.stdout.readline()
        if not line.startswith("serving"):
            raise AssertionError(f"the server did not start: {line}{process.stderr.read()}")
        yield process, f"http://{HOST}:{port}"
    finally:
        if process.poll() is None:
            process.send_signal(signal.SIGINT)
            try:
                process.wait(timeout=5)
            except subprocess.TimeoutExpired:
                process.kill()
                process.wait()


def wait_for(condition, seconds: float = 5.0, step: float = 0.02):
    """``condition()``'s first true value within ``seconds``, else its last."""
    end = time.monotonic() + seconds
    while True:
        value = condition()
        if value or time.monotonic() > end:
            return value
        time.sleep(step)
