"""The gallery's page, from its Jinja2 templates: the whole page, and what it shows of one
spec (its row and its card), which ``gallery --check`` compares."""

from __future__ import annotations

import functools
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from .. import __version__
from .entry import Entry
from .layout import FAMILIES

if TYPE_CHECKING:
    import jinja2

__all__ = ["Family", "compiled_templates", "index_html", "page_differences", "spec_html"]


@dataclass(frozen=True)
class Family:
    """A sweep whose page the gallery holds (``sweeps/NAME/index.html``): what its link
    says, and the variants that fail an expectation."""

    name: str
    title: str
    variants: int
    failed: tuple[int, ...] = ()
    made_from: str = ""  # a digest of what its page was made from (the manifest keeps it)

    @property
    def href(self) -> str:
        """The sweep's page, relative to the gallery's."""
        return f"{FAMILIES}/{self.name}/index.html"

    @property
    def ok(self) -> bool:
        """Whether every variant meets the sweep's expectations."""
        return not self.failed


def index_html(entries: Sequence[Entry], families: Sequence[Family] = ()) -> str:
    """The gallery page, from ``templates/index.html``: a summary table, the sweeps' pages
    linked, one card per spec that rendered (those failing a check marked so), then the
    specs that did not."""
    return _page_template().render(
        specs=[e.metrics for e in entries if e.metrics],
        failed=[e for e in entries if not e.rendered],
        families=families,
        version=__version__,
    )


#: The fields of an entry's metrics that the regression check leaves out (what a full
#: build makes beside the pictures it compares, as ``layout.UNCOMPARED`` are of the files).
UNCOMPARED_FIELDS = ("plotting",)


def spec_html(metrics: dict[str, Any]) -> str:
    """What the page shows of one spec (its row of the table and its card), from its
    metrics: what ``gallery --check`` compares besides the pictures."""
    macros = _page_template().environment.get_template("spec.html").module
    return str(macros.row(metrics)) + str(macros.card(metrics))  # type: ignore[attr-defined]


def page_differences(before: dict[str, Any], after: dict[str, Any]) -> list[str]:
    """The fields of a spec's metrics whose change alters what the page shows of it (a
    field of ``summary`` by its own name): empty where the page shows the same. The
    plotting figures (:data:`UNCOMPARED_FIELDS`, made only where vpype is installed) are
    not compared: the check holds whether or not it is."""
    before, after = (
        {k: v for k, v in m.items() if k not in UNCOMPARED_FIELDS} for m in (before, after)
    )
    shown = spec_html(before)
    if spec_html(after) == shown:
        return []
    fields = []
    for key in sorted(set(before) | set(after)):
        if key == "summary" and isinstance(before.get(key), dict):
            parts = set(before[key]) | set(after.get(key) or {})
            for part in sorted(parts):
                summary = {**before[key], part: (after.get(key) or {}).get(part)}
                if spec_html({**before, key: summary}) != shown:
                    fields.append(part)
        elif spec_html({**before, key: after.get(key)}) != shown:
            fields.append(key)
    return fields or ["the page"]


def compiled_templates() -> None:
    """Compile the page's templates now (jinja2 keeps them) rather than when first used."""
    _page_template().environment.get_template("spec.html")


@functools.cache
def _page_template() -> jinja2.Template:
    """The page's template, escaping every value it is given (jinja2's autoescape)."""
    import jinja2

    environment = jinja2.Environment(
        loader=jinja2.PackageLoader("lsyspipe", "templates"),
        autoescape=True,
        trim_blocks=True,
        lstrip_blocks=True,
        keep_trailing_newline=True,
        undefined=jinja2.StrictUndefined,
    )
    environment.filters.update(num=_num, stated=_stated_text, thousands="{:,}".format)
    return environment.get_template("index.html")


def _num(value: float | None, digits: int = 4) -> str:
    """A measured number to ``digits`` significant digits, or ``-``."""
    return "-" if value is None else f"{value:.{digits}g}"


def _stated_text(stated: dict[str, Any] | None) -> str:
    """A stated number as the spec wrote it, or ``-``."""
    return "-" if stated is None else str(stated["text"])
