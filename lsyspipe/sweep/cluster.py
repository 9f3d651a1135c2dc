"""A sweep's variants on a Dask cluster (the optional extra ``dask``): ``tcp://HOST:PORT``,
a running ``dask.distributed`` scheduler, or ``local``, a ``LocalCluster`` of worker
processes on this machine, listening on 127.0.0.1.

The variants go in batches (Dask's advice: a task should hold tens of milliseconds of work
at least, and a variant may take a few), the results come back as they finish
(``as_completed``), and a batch whose worker dies is run again elsewhere (its retries): the
rows are the same, whatever the cluster did.
"""

from __future__ import annotations

import contextlib
from collections.abc import Callable, Iterator
from typing import Any

from ..errors import LsysError

__all__ = ["INSTALL", "batches", "run"]

#: What to do where Dask is not installed.
INSTALL = (
    "a sweep on a Dask cluster needs dask.distributed, an optional extra: "
    "pip install 'lsyspipe[dask]'"
)
#: How many times a batch is run again when its worker dies.
RETRIES = 3


#: What a local cluster's workers import before their first batch: a variant's stages.
READY = ("distributed", "lsyspipe.sweep.ready")


def _start_server() -> None:
    """The server a local cluster's workers are forked from, started now with what they
    import (Dask, a variant's stages), so that it imports them while this process imports
    Dask itself. Where this process runs one already (another stage started it), that one
    serves, with what it was started with."""
    import multiprocessing
    from multiprocessing import forkserver

    multiprocessing.get_context("forkserver").set_forkserver_preload(list(READY))
    forkserver.ensure_running()


@contextlib.contextmanager
def _forked_ready() -> Iterator[None]:
    """Within this block, a local cluster's workers are forked from the server of
    :func:`_start_server` (Dask's ``forkserver`` method), not each started afresh and
    importing Dask and the stages itself (its default, ``spawn``): on two cores that takes
    about a second off a sweep."""
    import dask

    with dask.config.set({"distributed.worker.multiprocessing-method": "forkserver"}):
        yield


def batches(count: int, workers: int) -> list[range]:
    """The variants ``0..count`` in batches: a few per worker (so that a slow one does not
    hold back the end), never empty."""
    size = max(1, -(-count // max(1, 4 * workers)))
    return [range(low, min(count, low + size)) for low in range(0, count, size)]


def run(
    address: str,
    jobs: int | None,
    tasks: list[Any],
    work: Callable[[list[Any]], list[Any]],
) -> Iterator[tuple[int, Any]]:
    """``work`` of the tasks on the cluster at ``address``, in batches; ``(index, result)``
    as each batch finishes."""
    import importlib.util

    if address == "local" and importlib.util.find_spec("distributed") is not None:
        _start_server()
    try:
        from distributed import Client, LocalCluster, as_completed
    except ImportError:
        raise LsysError(INSTALL) from None
    cluster = None
    if address == "local":
        with _forked_ready():
            cluster = LocalCluster(
                n_workers=jobs or 2,
                threads_per_worker=1,
                processes=True,
                host="127.0.0.1",
                dashboard_address=None,
                silence_logs=50,
            )
        address = cluster.scheduler_address
    try:
        client = Client(address, timeout=30)
    except (OSError, TimeoutError) as error:
        raise LsysError(f"{address}: no Dask scheduler answers there ({error})") from None
    try:
        workers = max(1, len(client.scheduler_info()["workers"]))
        groups = batches(len(tasks), workers)
        futures = {
            client.submit(work, [tasks[i] for i in group], retries=RETRIES, pure=False): group
            for group in groups
        }
        for future in as_completed(futures):
            yield from zip(futures[future], future.result(), strict=True)
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
