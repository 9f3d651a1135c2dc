"""Load a spec: YAML text -> checked data -> :class:`~lsyspipe.spec.model.Spec`.

Three passes, each reporting *every* mistake it finds, located at a line and column:

1. YAML, read by a composer that refuses aliases and anchors (a 562-byte alias bomb expands to
   9^9 strings when walked), tags other than the plain YAML types, duplicate keys and keys that
   are not strings, and files over :data:`MAX_FILE_BYTES`;
2. the JSON Schema in ``schemas/lsystem.schema.json`` (the one source of truth of the format);
3. what a schema cannot say: one-character ASCII symbols, numeric expressions, rule keys
   with contexts and parameters (:mod:`lsyspipe.spec.modules`), the file stem equal to ``name``.

Typed objects are built only once all three passes found nothing. One module a pass:
:mod:`~lsyspipe.spec.document` (the YAML, with the position of every key and value),
:mod:`~lsyspipe.spec.validation` (the schema, its messages in the spec's own terms) and
:mod:`~lsyspipe.spec.builder` (the meaning, and the typed objects).
"""

from __future__ import annotations

from collections.abc import Iterable
from pathlib import Path

from ..errors import InputError, Problem, SpecSyntaxError, SpecValidationError
from ..files import not_found, read_input
from . import validation
from .builder import Builder
from .document import MAX_NESTING, Document
from .model import Spec
from .validation import schema

__all__ = [
    "MAX_FILE_BYTES",
    "MAX_NESTING",
    "find_spec_files",
    "load_spec",
    "load_spec_text",
    "loads",
    "schema",
]

MAX_FILE_BYTES = 1 << 20


def load_spec(path: str | Path) -> Spec:
    """Read, check and build the spec in ``path``; its stem must equal its ``name``."""
    return load_spec_text(path)[0]


def load_spec_text(path: str | Path) -> tuple[Spec, str]:
    """:func:`load_spec`, and the text the spec was built from."""
    path = Path(path)
    shown = str(path)
    try:
        raw = read_input(path, MAX_FILE_BYTES, "spec file")
    except InputError as error:
        raise SpecSyntaxError([Problem(shown, 0, 0, (), f"cannot read: {error.reason}")]) from None
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as error:
        raise SpecSyntaxError(
            [Problem(shown, 1, 1, (), f"not UTF-8 text (byte {error.start})")]
        ) from None
    return loads(text, file=shown, stem=path.stem), text


def loads(
    text: str, file: str = "<string>", stem: str | None = None, schema_checked: bool = False
) -> Spec:
    """Check and build a spec from YAML ``text``; ``stem``, if given, must equal ``name``.
    ``schema_checked`` says that this very text was loaded before, so that the schema need
    not be asked again (a gallery's worker, whose caller loaded the spec, never imports
    jsonschema)."""
    size = len(text.encode("utf-8", "surrogatepass"))
    if size > MAX_FILE_BYTES:
        raise SpecSyntaxError([Problem(file, 1, 1, (), _too_large(size))])
    document = Document.parse(text, file)
    problems = list(document.problems)
    data = document.data
    # A value already refused by the YAML pass (a tag) is not reported again by the schema.
    schema_problems = (
        [p for p in validation.schema_problems(document) if p.field not in document.refused]
        if (data is not None or not document.problems) and not schema_checked
        else []
    )
    problems += schema_problems
    if isinstance(data, dict):
        builder = Builder(document, stem, typed=not schema_problems and not document.refused)
        spec = builder.build()
        problems += builder.problems
    else:
        spec = None
    if problems or spec is None:
        problems.sort(key=lambda p: (p.line, p.column))
        raise SpecValidationError(_unique(problems))
    return spec


def find_spec_files(paths: Iterable[str | Path]) -> list[Path]:
    """The ``*.yaml``/``*.yml`` files named or found (not recursively) in the folders named."""
    found: list[Path] = []
    for entry in map(Path, paths):
        if not entry.exists() and not entry.is_symlink():
            raise InputError(entry, not_found(entry))
        if entry.is_dir():
            found += sorted(p for p in entry.iterdir() if p.suffix in (".yaml", ".yml"))
        else:
            found.append(entry)
    return found


def _too_large(size: int) -> str:
    return f"file is {size:,} bytes, over the limit of {MAX_FILE_BYTES:,} bytes (1 MiB)"


def _unique(problems: list[Problem]) -> list[Problem]:
    return list(dict.fromkeys(problems))
