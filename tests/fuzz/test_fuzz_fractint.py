"""The importer's fuzz: Fractint files mutated at the byte and the line level. Each import
ends in specs written (every one of which loads) and entries refused with their line, or one
LsysError for the file; never another exception."""

from __future__ import annotations

import tempfile
from pathlib import Path

from hypothesis import given
from hypothesis import strategies as st

from lsyspipe.errors import LsysError
from lsyspipe.exchange import fractint
from lsyspipe.spec import load_spec

from ..conftest import BUNDLED_FRACTINT

SOURCE = BUNDLED_FRACTINT.read_bytes()
# A few entries at a time keep an example to milliseconds.
ENTRIES = SOURCE.decode("latin-1").split("}\n")
NASTY = [b"\x0b", b"\x00", b"\x7f", b"\xc2\x85", b"9" * 400, b"{", b"}", b";", b"\xff\xfe"]


@st.composite
def fractint_files(draw: st.DrawFn) -> bytes:
    start = draw(st.integers(0, len(ENTRIES) - 1))
    lines = "}\n".join(ENTRIES[start : start + draw(st.integers(1, 4))]).encode("latin-1")
    data = bytearray(lines)
    for _ in range(draw(st.integers(1, 6))):
        at = draw(st.integers(0, max(0, len(data) - 1)))
        kind = draw(st.sampled_from(["flip", "delete", "nasty", "line"]))
        if kind == "flip" and data:
            data[at] ^= 1 << draw(st.integers(0, 7))
        elif kind == "delete":
            del data[at : at + draw(st.integers(1, 30))]
        elif kind == "nasty":
            data[at:at] = draw(st.sampled_from(NASTY))
        else:
            end = data.find(b"\n", at)
            del data[at : end if end > 0 else len(data)]
    return bytes(data)


def import_bytes(data: bytes) -> None:
    with tempfile.TemporaryDirectory() as folder:
        source = Path(folder) / "mutated.l"
        source.write_bytes(data)
        try:
            results = fractint.import_file(source, Path(folder) / "specs")
        except LsysError:
            return
        for result in results:
            if result.path is not None:
                load_spec(result.path)  # what the importer writes, lsyspipe reads


@given(fractint_files())
def test_a_mutated_fractint_file_imports_what_it_can_and_refuses_the_rest_cleanly(data):
    import_bytes(data)
