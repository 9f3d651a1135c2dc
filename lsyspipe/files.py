"""Files in and out: inputs read safely, outputs written atomically.

Every file lsyspipe reads (a spec, a Fractint file, a gallery manifest, a baseline picture)
comes through :func:`read_input`: only a regular file is opened, so a FIFO, a device or a
folder is refused by its type before anything is read, and a read stops one byte past the
limit, so ``/dev/zero`` behind a link cannot fill the memory. Every file it writes goes
through :func:`write_atomic`: a reader sees the old file or the new one, never half of
either, and a write that fails (no such folder, read-only, no space) is an
:class:`~lsyspipe.errors.OutputError` that names the path, not a traceback.
"""

from __future__ import annotations

import errno
import os
import stat
import tempfile
from pathlib import Path

from .errors import InputError, OutputError

__all__ = ["excerpt", "not_found", "os_reason", "read_input", "write_atomic"]

#: How much of a foreign file a message may quote.
EXCERPT = 60


def read_input(path: str | Path, limit: int, what: str = "file") -> bytes:
    """The bytes of the regular file ``path``, refused past ``limit`` bytes.

    The file is opened without blocking (a FIFO with no writer would wait for ever) and its
    type checked on the open descriptor, so a link swapped in between cannot fool the check.
    """
    path = Path(path)
    try:
        descriptor = os.open(path, os.O_RDONLY | os.O_NONBLOCK)
    except OSError as error:
        raise InputError(path, os_reason(error)) from None
    mode = os.fstat(descriptor).st_mode
    if not stat.S_ISREG(mode):
        os.close(descriptor)
        raise InputError(path, f"not a regular {what} ({_kind(mode)})")
    with os.fdopen(descriptor, "rb") as handle:
        try:
            data = handle.read(limit + 1)
        except OSError as error:
            raise InputError(path, os_reason(error)) from None
    if len(data) > limit:
        raise InputError(path, f"over the limit of {limit:,} bytes for a {what}")
    return data


def excerpt(text: str, limit: int = EXCERPT) -> str:
    """``text`` shown safely in a one-line message: control characters escaped, at most
    ``limit`` characters, with how much was left out."""
    shown = text[:limit].encode("unicode_escape").decode("ascii")
    left = len(text) - limit
    return shown + (f"... ({left:,} more characters)" if left > 0 else "")


def write_atomic(path: str | Path, data: bytes | str) -> Path:
    """Write ``data`` to a temporary file beside ``path``, then rename it over ``path``."""
    path = Path(path)
    payload = data.encode("utf-8") if isinstance(data, str) else data
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        descriptor, temporary = tempfile.mkstemp(prefix=f".{path.name}.", dir=path.parent)
    except OSError as error:
        raise OutputError(_blocking(path, error), os_reason(error)) from None
    try:
        with os.fdopen(descriptor, "wb") as handle:
            handle.write(payload)
        os.chmod(temporary, 0o644)  # mkstemp makes 0600; outputs are for everyone to read
        os.replace(temporary, path)
    except OSError as error:
        Path(temporary).unlink(missing_ok=True)
        raise OutputError(path, os_reason(error)) from None
    except BaseException:
        Path(temporary).unlink(missing_ok=True)
        raise
    return path


def _blocking(path: Path, error: OSError) -> Path:
    """The path an error is about: the file in the way of a folder, if there is one, or the
    folder that could not be made; never the name of the temporary file."""
    for parent in (path.parent, *path.parent.parents):
        if parent.exists() and not parent.is_dir():
            return parent
    if isinstance(error.filename, str) and not Path(error.filename).name.startswith("."):
        return Path(error.filename)
    return path


def not_found(path: str | Path) -> str:
    """Why ``path`` could not be found, saying where a relative path was looked for."""
    if Path(path).is_absolute():
        return "no such file or folder"
    return f"no such file or folder in the current folder, {Path.cwd()}"


_REASONS = {
    errno.ENOENT: "no such file or folder",
    errno.ENOTDIR: "a file stands where a folder is needed",
    errno.EISDIR: "is a folder",
    errno.EEXIST: "already exists",
    errno.EACCES: "permission denied",
    errno.EPERM: "permission denied",
    errno.EROFS: "the file system is read-only",
    errno.ENOSPC: "no space left on the device",
    errno.ELOOP: "too many levels of symbolic links",
    errno.ENAMETOOLONG: "the name is too long",
}


def os_reason(error: OSError) -> str:
    """What an ``OSError`` means, in a few plain words."""
    return _REASONS.get(error.errno or 0, error.strerror or type(error).__name__)


def _kind(mode: int) -> str:
    if stat.S_ISDIR(mode):
        return "a folder"
    if stat.S_ISFIFO(mode):
        return "a FIFO"
    if stat.S_ISCHR(mode) or stat.S_ISBLK(mode):
        return "a device"
    if stat.S_ISSOCK(mode):
        return "a socket"
    return "not a file"
