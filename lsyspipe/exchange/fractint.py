"""Fractint's L-system files (``.l``): each entry translated into a spec, faithfully or not
at all.

An entry is ``Name { ... }``; ``;`` starts a comment; Fractint reads a line lower-cased, so
symbols are case-insensitive, and takes ``axiom W``, ``angle N`` (turns of 360/N degrees,
N from 3 to 50) and rules ``X=W``, a symbol's second rule appended to its first. Its turtle
(Fractint 19.6, ``lsys.c``):

- ``F`` draws and ``G`` moves along a heading counted in whole turns, which ``+`` (left),
  ``-`` (right) and ``|`` (half a turn, or the nearest whole turn below it) change;
- ``D`` draws and ``M`` moves along a heading in degrees, which only ``\\nn`` (left) and
  ``/nn`` (right) change;
- ``!`` swaps left and right for ``+ - \\ /`` (not ``|``); ``@nn`` multiplies the step by
  nn, ``@Inn`` by 1/nn, ``@Qnn`` by the square root of nn (``@IQnn`` both);
- ``Cnn`` picks colour nn, ``<nn`` and ``>nn`` step up and down the colours, never onto
  colour 0, the background; drawing starts in colour 15;
- ``[`` and ``]`` save and restore all of it; other symbols do nothing when drawn.

The translation: symbols upper-case, one turtle heading (an entry that would need both of
Fractint's is refused), each numbered command (``@IQ3``, ``\\42``, ``C04``) a lower-case
letter of its own with its action, and colours as Fractint's default 256-colour palette
without colour 0, turned so that colour 15 comes first. What cannot be said so (an
unmatched bracket, which Fractint treats in its own way, a colour step other than 1, colour
0) makes that entry an error with the reason; the other entries are written all the same.
"""

from __future__ import annotations

import difflib
import json
import os
import re
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path

from ..drawing import drawer
from ..errors import Advice, LsysError
from ..files import excerpt, read_input, write_atomic
from ..measurement import predict
from ..rewriting import growth
from ..spec import loads
from ..spec.actions import DEFAULT_ACTIONS
from ..spec.model import Spec

__all__ = ["Imported", "System", "import_file", "parse", "spec_name", "translate"]

#: Symbols Fractint refuses a rule for.
RESERVED = "+-/\\@|!c<>]["
#: Commands followed by a number (``c`` in either case).
NUMBERED = "@/\\c<>"
#: Drawings larger than this at an iteration are not chosen as the default depth.
MOST_SEGMENTS = 60_000
#: ... and less for entries drawn by the pen (a Python loop): colours, ``!``, ``@``.
MOST_PEN_SEGMENTS = 15_000
MOST_ITERATIONS = 16
#: A Fractint file is text of some kilobytes (Fractint's own: 20 KB, 69 entries).
MAX_FILE_BYTES = 1 << 20
MAX_ENTRIES = 1_000
#: Digits of a number in a command or an angle; Fractint reads no more.
MAX_DIGITS = 12

_FRESH = "abcdefghijklmnopqrstuvwxyz"


@dataclass
class System:
    """One entry of a ``.l`` file as Fractint reads it (lower-cased), with what was wrong."""

    name: str
    line: int
    comments: list[str] = field(default_factory=list)
    angle: int | None = None
    axiom: str | None = None
    rules: dict[str, str] = field(default_factory=dict)
    problems: list[str] = field(default_factory=list)


@dataclass(frozen=True)
class Imported:
    """What became of one entry: the spec written, or why there is none."""

    entry: str
    line: int
    name: str
    path: Path | None = None
    error: str = ""


def parse(text: str) -> list[System]:
    """The entries of a ``.l`` file, in order."""
    entries: list[System] = []
    current: System | None = None
    # Lines end at "\n" only: splitlines() would also end one at a form feed or U+0085.
    for number, raw in enumerate(text.replace("\r\n", "\n").split("\n"), start=1):
        if current is None:
            code = raw.split(";", 1)[0]
            if "{" not in code:
                continue
            head, rest = code.split("{", 1)
            current = System(head.strip(), number)
            raw = rest + raw[len(code) :]  # what follows the {, comment included
            entries.append(current)
        code, _, comment = raw.partition(";")
        if comment.strip():
            current.comments.append(comment.strip())
        if not code.strip():
            continue
        if _read_line(current, code.lower(), number):
            current = None
    if current is not None:
        current.problems.append(f"the entry is never closed by a }} (from line {current.line})")
    return entries


def _read_line(entry: System, code: str, number: int) -> bool:
    """Read one line of an entry as Fractint does; True at its closing ``}``."""
    first, rest = _token(code, " =\t")
    if first == "}":
        return True
    if first in ("axiom", "angle"):
        value, extra = _token(rest, " \t")
        if first == "axiom":
            entry.axiom = value
        else:
            digits = re.match(r"[+-]?\d+", value)
            if digits and len(digits.group()) > MAX_DIGITS:
                entry.problems.append(f"line {number}: the angle has over {MAX_DIGITS} digits")
                return False
            entry.angle = int(digits.group()) if digits else 0
    elif len(first) == 1:
        if first in RESERVED:
            entry.problems.append(f"line {number}: {first!r} is a command, it cannot have a rule")
            return False
        successor, extra = _token(rest, " =\t")
        entry.rules[first] = entry.rules.get(first, "") + successor
    else:
        entry.problems.append(f"line {number}: {first!r} is not axiom, angle or a rule")
        return False
    if extra.strip():
        entry.problems.append(f"line {number}: text after the command: {extra.strip()!r}")
    return False


def _token(text: str, separators: str) -> tuple[str, str]:
    """The first token of ``text`` between ``separators`` (as C's strtok) and what follows."""
    start = 0
    while start < len(text) and text[start] in separators:
        start += 1
    end = start
    while end < len(text) and text[end] not in separators:
        end += 1
    return text[start:end], text[end + 1 :]


@dataclass(frozen=True)
class _Command:
    """One command of a Fractint word: its character and, if numbered, its number's text."""

    char: str
    number: str | None = None

    @property
    def text(self) -> str:
        return self.char + (self.number or "")


def _commands(word: str) -> list[_Command]:
    """A word as Fractint's turtle reads it: a number after ``@ / \\ c < >`` (``i`` and ``q``
    first, for ``@``) belongs to its command."""
    commands = []
    i = 0
    while i < len(word):
        char = word[i]
        i += 1
        if char in NUMBERED:
            match = re.match(r"[iq]{0,2}[0-9.]*", word[i:])
            number = match.group() if match else ""
            i += len(number)
            commands.append(_Command(char, number))
        else:
            commands.append(_Command(char))
    return commands


def spec_name(name: str) -> str:
    """A valid spec name for an entry's name: ``ColorTriangGasket`` -> ``color-triang-gasket``."""
    kebab = re.sub(r"(?<=[a-z0-9])(?=[A-Z])", "-", name).lower()
    kebab = re.sub(r"[^a-z0-9]+", "-", kebab).strip("-")
    return kebab[:63].rstrip("-") or "entry"


def translate(
    entry: System, source: str, name: str | None = None, schema: str | None = None
) -> str:
    """The YAML text of the spec for ``entry``; raise :class:`LsysError` saying why there is
    none. ``schema``: the path of the schema from where the spec is written, for editors
    (the first line of the file names it)."""
    if entry.problems:
        first = entry.problems[:3]
        if len(entry.problems) > len(first):  # an unclosed { can swallow the whole file
            first.append(f"and {len(entry.problems) - len(first)} more")
        raise LsysError("; ".join(first))
    if entry.axiom is None:
        raise LsysError("no axiom")
    if entry.angle is None or not 3 <= entry.angle <= 50:
        shown = "no angle" if entry.angle is None else f"angle {entry.angle}"
        raise LsysError(f"{shown}: Fractint needs an angle from 3 to 50")
    words = {"": entry.axiom, **entry.rules}
    parsed = {key: _commands(word) for key, word in words.items()}
    everything = [c for commands in parsed.values() for c in commands] + [
        _Command(k) for k in entry.rules
    ]
    for key, commands in parsed.items():
        _check_brackets(commands, key)
    fresh = _fresh_symbols(everything)
    actions = _actions(everything, fresh, entry.angle)

    def spelled(commands: Sequence[_Command]) -> str:
        return "".join(fresh.get(c.text, _symbol(c.char)) for c in commands)

    axiom = spelled(parsed[""])
    rules = {_symbol(k): spelled(parsed[k]) for k in entry.rules}
    colors = any(c.char in "c<>" for c in everything)
    name = name or spec_name(entry.name)
    text = _yaml(entry, source, name, axiom, rules, actions, colors, iterations=1)
    spec = loads(text, file=f"{name}.yaml", stem=name)
    text = _yaml(entry, source, name, axiom, rules, actions, colors, _iterations(spec))
    if schema is None:
        return text
    return f"# yaml-language-server: $schema={schema}\n{text}"


def _schema_from(out: Path) -> str:
    """The schema's path as seen from ``out``: the repository's ``schemas/`` where the
    import runs in one, else the copy installed with lsyspipe."""
    here = Path("schemas") / "lsystem.schema.json"
    schema = here if here.is_file() else Path(str(resources.files("lsyspipe"))) / here.name
    return Path(os.path.relpath(schema.resolve(), out.resolve())).as_posix()


def _symbol(char: str) -> str:
    return char.upper() if char.isalpha() else char


def _check_brackets(commands: Sequence[_Command], key: str) -> None:
    depth = 0
    where = "the axiom" if not key else f"the rule for {key.upper()}"
    for c in commands:
        depth += {"[": 1, "]": -1}.get(c.char, 0)
        if depth < 0:
            raise LsysError(f"{where} has a ] without its [ (Fractint would end the word there)")
    if depth:
        raise LsysError(f"{where} leaves {depth} [ open")


def _fresh_symbols(commands: Iterable[_Command]) -> dict[str, str]:
    """A lower-case letter for each distinct numbered command (Fractint's own letters are
    upper-case here, so every lower-case one is free)."""
    fresh: dict[str, str] = {}
    for c in commands:
        if c.number is not None and c.text not in fresh:
            if len(fresh) == len(_FRESH):
                raise LsysError(f"more than {len(_FRESH)} different numbered commands")
            fresh[c.text] = _FRESH[len(fresh)]
    return fresh


def _actions(commands: list[_Command], fresh: dict[str, str], angle: int) -> dict[str, object]:
    chars = {c.char for c in commands}
    whole, degrees = bool(chars & set("fg")), bool(chars & set("dm"))
    whole_turns, degree_turns = bool(chars & set("+-|")), bool(chars & set("/\\"))
    if whole and degrees and (whole_turns or degree_turns):
        raise LsysError(
            "F and G follow a heading that + - | turn, D and M one that \\ and / turn: an "
            "entry that draws with both and turns cannot be drawn with one heading"
        )
    if "|" in chars and angle % 2 and "!" in chars:
        raise LsysError(
            f"| with an odd angle ({angle}) turns {angle // 2} of {angle} steps whatever ! "
            "says, which a turn that ! swaps cannot express"
        )
    actions: dict[str, object] = {}
    for char in sorted(chars - {"[", "]"} - set(NUMBERED)):
        action = _plain_action(char, angle, whole_turns=not degrees)
        if action is not None:
            actions[_symbol(char)] = action
    for text, letter in fresh.items():
        actions[letter] = _numbered_action(_Command(text[0], text[1:]), degree_turns=degrees)
    return actions


def _plain_action(char: str, angle: int, whole_turns: bool) -> object:
    """The action of an unnumbered command; ``whole_turns``: whether + - | steer the drawing
    (they do not where only D and M draw). None where the default means nothing already."""
    match char:
        case "f" | "d":
            return "draw"
        case "g" | "m":
            return "move"
        case "+":
            return "left" if whole_turns else "none"
        case "-":
            return "right" if whole_turns else "none"
        case "|" if not whole_turns:
            return "none"
        case "|" if angle % 2 == 0:
            return "reverse"
        case "|":
            return {"turn": f"-{angle // 2}*360/{angle}"}
        case "!":
            return "swap_turns"
    # "none" where the symbol means something by default, else nothing needs saying
    return "none" if _symbol(char) in DEFAULT_ACTIONS else None


def _numbered_action(command: _Command, degree_turns: bool) -> object:
    flags = re.match(r"[iq]*", command.number or "")
    assert flags is not None
    digits = re.match(r"\d*(\.\d*)?", (command.number or "")[flags.end() :])
    text = digits.group() if digits else ""
    if len(text) > MAX_DIGITS:
        raise LsysError(f"{excerpt(command.text, 20)}: a number of over {MAX_DIGITS} digits")
    value = float(text) if text not in ("", ".") else 0.0
    number = _decimal(text) if value > 0 else "0"  # Fractint takes 0 for anything not above
    match command.char:
        case "@":
            if value > 0 and "q" in flags.group():
                number = f"sqrt({number})"
            if value > 0 and "i" in flags.group():
                number = f"1/{number}"
            return {"scale_step": number}
        case "\\":
            return {"turn": number} if degree_turns else "none"
        case "/":
            return {"turn": f"-{number}"} if degree_turns else "none"
        case "c":
            colour = int(value) % 256
            if colour == 0:
                raise LsysError(f"{command.text.upper()} picks colour 0, the background")
            return {"color": (colour - 15) % 255}
        case _:
            if int(value) != 1:
                raise LsysError(
                    f"{command.text} steps {int(value)} colours: Fractint's wrap-around "
                    "(never onto colour 0) is expressed for steps of 1 only"
                )
            return {"color_shift": 1 if command.char == "<" else -1}


def _decimal(text: str) -> str:
    """A decimal as the schema reads it: ``.6`` -> ``0.6``, ``1.2.3`` (atof) -> ``1.2``."""
    match = re.match(r"\d*(\.\d+)?", text)
    value = match.group() if match else ""
    value = value.rstrip(".") or "0"
    return "0" + value if value.startswith(".") else value


def _iterations(spec: Spec) -> int:
    """The deepest iteration up to :data:`MOST_ITERATIONS` whose drawing stays small."""
    most = MOST_SEGMENTS if drawer.vectorised(spec) else MOST_PEN_SEGMENTS
    best = 1
    for n in range(1, MOST_ITERATIONS + 1):
        if predict.drawn_segments(spec, n) > most or growth.word_length(spec, n) > 50 * most:
            break
        best = n
    return best


def _vga_palette() -> list[str]:
    """The VGA's default 256 colours, which Fractint draws with unless told otherwise: 16
    EGA colours, 16 greys, then 24 hues in 3 saturations at 3 intensities, then black."""
    colors = [
        "000000", "0000aa", "00aa00", "00aaaa", "aa0000", "aa00aa", "aa5500", "aaaaaa",
        "555555", "5555ff", "55ff55", "55ffff", "ff5555", "ff55ff", "ffff55", "ffffff",
    ]  # fmt: skip
    greys = [0, 5, 8, 11, 14, 17, 20, 24, 28, 32, 36, 40, 45, 50, 56, 63]
    colors += [_hex(g, g, g) for g in greys]
    for levels in _VGA_LEVELS:
        colors += [_hex(*rgb) for rgb in _wheel(levels)]
    colors += ["000000"] * (256 - len(colors))
    return ["#" + c for c in colors]


#: The VGA DAC levels (6 bits) of the hue wheels: high, medium and low intensity, each at
#: high, medium and low saturation.
_VGA_LEVELS = (
    [0, 16, 31, 47, 63], [31, 39, 47, 55, 63], [45, 49, 54, 58, 63],
    [0, 7, 14, 21, 28], [14, 17, 21, 24, 28], [20, 22, 24, 26, 28],
    [0, 4, 8, 12, 16], [8, 10, 12, 14, 16], [11, 12, 13, 15, 16],
)  # fmt: skip


def _wheel(levels: list[int]) -> list[tuple[int, int, int]]:
    """24 hues from blue round through magenta, red, yellow, green and cyan."""
    low, high = levels[0], levels[-1]
    up, down = levels[:-1], levels[:0:-1]
    wheel = [(v, low, high) for v in up]  # blue -> magenta
    wheel += [(high, low, v) for v in down]  # -> red
    wheel += [(high, v, low) for v in up]  # -> yellow
    wheel += [(v, high, low) for v in down]  # -> green
    wheel += [(low, high, v) for v in up]  # -> cyan
    wheel += [(low, v, high) for v in down]  # -> blue
    return wheel


def _hex(r: int, g: int, b: int) -> str:
    """A 6-bit VGA DAC triple as 8-bit hex."""
    return "".join(f"{round(c * 255 / 63):02x}" for c in (r, g, b))


def _yaml(
    entry: System,
    source: str,
    name: str,
    axiom: str,
    rules: dict[str, str],
    actions: dict[str, object],
    colors: bool,
    iterations: int,
) -> str:
    def q(value: object) -> str:
        # A JSON string is a YAML string; what YAML may not hold raw goes as an escape.
        return _printable(json.dumps(value, ensure_ascii=False))

    lines = [
        f"# Imported by `lsyspipe import fractint` from {_printable(source)}, entry "
        f"{_printable(entry.name)} (line {entry.line}).",
        f"name: {name}",
        f"title: {q(entry.name)}",
    ]
    description = " ".join(entry.comments) or f"Fractint's {entry.name}."
    lines.append(f"description: {q(description[:5000])}")
    lines.append(f"axiom: {q(axiom)}")
    lines.append("rules:" if rules else "rules: {}")
    lines += [f"  {q(k)}: {q(v)}" for k, v in rules.items()]
    lines.append(f"angle: 360/{entry.angle}")
    lines.append(f"iterations: {iterations}")
    if "(" in axiom or any("(" in w for w in (*rules, *rules.values())):
        lines.append("parametric: false  # ( and ) are symbols in Fractint")
    lines.append("actions:")
    lines += [f"  {q(k)}: {q(v)}" for k, v in sorted(actions.items())]
    lines += ["render:", '  stroke: "#ffffff"', '  background: "#000000"']
    if colors:
        vga = _vga_palette()
        turned = [vga[1 + (i + 14) % 255] for i in range(255)]  # colour 15 first, no 0
        lines.append("  # Fractint's colours 15..255, 1..14 (colour 0 is the background)")
        lines.append("  palette: [" + ", ".join(q(c) for c in turned) + "]")
    return "\n".join(lines) + "\n"


#: What a YAML file may not hold as it is (YAML 1.1's printable set, less tab and newlines).
_UNPRINTABLE = re.compile("[^\t\n\r\x20-\x7e\x85\xa0-\ud7ff\ue000-\ufffd\U00010000-\U0010ffff]")


def _printable(text: str) -> str:
    """``text`` with what YAML may not hold raw written as ``\\uXXXX`` (an escape inside
    a JSON string, plain text in a comment)."""
    return _UNPRINTABLE.sub(lambda match: f"\\u{ord(match.group()):04x}", text)


def _not_fractint(path: Path, text: str) -> str:
    """Why a file with no entry that names an axiom is not a Fractint L-system file."""
    said = (
        "not a Fractint L-system file: no entry of the form 'Name { Axiom F ... }' names an axiom"
    )
    if path.suffix in (".yaml", ".yml") and re.search(r"^axiom\s*:", text, re.MULTILINE):
        said += " (it looks like a lsyspipe spec: use it as it is, with validate or render)"
    return said


def import_file(path: str | Path, out_dir: str | Path, only: Sequence[str] = ()) -> list[Imported]:
    """Translate the entries of ``path`` (those named in ``only``, any case, if given) into
    ``out_dir/NAME.yaml``; an entry that cannot be translated is reported, not written."""
    path = Path(path)
    text = read_input(path, MAX_FILE_BYTES, "Fractint file").decode("utf-8", errors="replace")
    entries = parse(text)
    if not any(e.axiom is not None for e in entries):
        raise LsysError(f"{path}: {_not_fractint(path, text)}")
    if len(entries) > MAX_ENTRIES and not only:
        raise LsysError(
            f"{path}: {len(entries):,} entries, more than the {MAX_ENTRIES:,} one import takes",
            Advice(pick="only"),
        )
    if only:
        known = {e.name.lower() for e in entries}
        missing = [n for n in only if n.lower() not in known]
        if missing:
            names = {e.name.lower(): e.name for e in entries}
            close = difflib.get_close_matches(missing[0].lower(), names, n=1, cutoff=0.7)
            guess = f"; did you mean {names[close[0]]}?" if close else ""
            shown = ", ".join(list(names.values())[:12])
            if len(names) > 12:
                shown += f" and {len(names) - 12:,} more"
            raise LsysError(
                f"{path}: no entry named {', '.join(missing)}{guess} (entries: {shown})"
            )
        wanted = {n.lower() for n in only}
        entries = [e for e in entries if e.name.lower() in wanted]
    out = Path(out_dir)
    schema = _schema_from(out)
    results = []
    taken: set[str] = set()
    for entry in entries:
        name, count = spec_name(entry.name), 1
        while name in taken:  # two entries named alike: the later ones get a number
            count += 1
            name = f"{spec_name(entry.name)}-{count}"
        taken.add(name)
        try:
            yaml_text = translate(entry, path.name, name, schema)
        except LsysError as error:
            results.append(Imported(entry.name, entry.line, name, error=str(error)))
            continue
        results.append(
            Imported(entry.name, entry.line, name, write_atomic(out / f"{name}.yaml", yaml_text))
        )
    return results
