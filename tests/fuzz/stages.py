"""Every stage of lsyspipe run on one spec text with small budgets: the harness of the fuzz
suite. Each stage must end in a result or an LsysError within its time budget; anything
else (another exception, a stage that runs on past its budget) is a finding."""

from __future__ import annotations

import tempfile
import time
from dataclasses import replace
from pathlib import Path

from lsyspipe import pipeline
from lsyspipe.errors import LsysError
from lsyspipe.limits import Limits
from lsyspipe.measurement import measure, verify
from lsyspipe.spec import loads
from lsyspipe.spec.model import Spec

#: Small budgets: a fuzz example must take milliseconds, not seconds.
MAX_SYMBOLS = 20_000
LIMITS = Limits(max_symbols=MAX_SYMBOLS, max_memory=1 << 30)
MAX_N = 12
DEEP = 10**9
SIZE = 64
#: The longest a stage may take at these budgets: milliseconds are usual, and a stage
#: whose work the cost model failed to bound takes tens of seconds (a hang, for a user).
STAGE_SECONDS = 10.0


def load(text: str) -> Spec | None:
    """The spec of ``text``, or None where it is (rightly) refused."""
    try:
        return loads(text, file="fuzz.yaml")
    except LsysError as error:
        problems = getattr(error, "problems", ())
        assert all(p.line >= 1 and p.column >= 1 for p in problems), error
        return None


def run_stages(spec: Spec, out: Path) -> list[str]:
    """Run every stage; return the names of those that refused (cleanly)."""
    small = replace(spec, style=replace(spec.style, size=min(spec.style.size, SIZE)))
    n = min(spec.iterations, MAX_N)
    refused = []
    stages = {
        "expand": lambda: pipeline.expand(small, n, limits=LIMITS),
        "counts": lambda: pipeline.counts(small, spec.iterations, limits=LIMITS),
        "render": lambda: pipeline.render(small, n, out, limits=LIMITS),
        "measure": lambda: measure.measure(small, n, True, limits=LIMITS),
        "verify": lambda: verify.verify(small, limits=LIMITS),
        # Far past the iteration limit: refused at once, or a fixed point drawn at once.
        "deep": lambda: (pipeline.counts(small, DEEP), pipeline.draw(small, DEEP, limits=LIMITS)),
    }
    for name, stage in stages.items():
        started = time.perf_counter()
        try:
            stage()
        except LsysError:
            refused.append(name)
        took = time.perf_counter() - started
        assert took < STAGE_SECONDS, f"{name} took {took:.1f} s, over its {STAGE_SECONDS:g} s"
    return refused


def run_text(text: str) -> list[str]:
    spec = load(text)
    if spec is None:
        return ["load"]
    with tempfile.TemporaryDirectory() as folder:
        return run_stages(spec, Path(folder))
