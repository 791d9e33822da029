"""Files are written whole or not at all: to a temporary file beside the target, then renamed over it.

Every writer of kinedyn (robot files, URDF, mechanism and scenario files,
CSV and NPZ results, figures and animations) goes through :func:`atomic_path`.
The file ends up with the permissions a plain ``open(path, "w")`` gives
(``mkstemp`` alone would leave it readable by its owner only).

>>> import tempfile, pathlib
>>> target = pathlib.Path(tempfile.mkdtemp()) / "note.txt"
>>> _ = write_text_atomic(target, "hello")
>>> target.read_text()
'hello'
"""

from __future__ import annotations

import os
import tempfile
from contextlib import contextmanager
from pathlib import Path

__all__ = ["atomic_path", "write_text_atomic", "new_file_mode", "remove_pending"]

#: Temporary files being written right now (removed by :func:`remove_pending` if a signal ends the program).
_PENDING: set = set()


def remove_pending() -> None:
    """Remove every temporary file of a write still under way (the CLI calls this on SIGINT / SIGTERM)."""
    for tmp in list(_PENDING):
        try:
            os.unlink(tmp)
        except OSError:
            pass
        _PENDING.discard(tmp)


def new_file_mode(path: Path) -> int:
    """The permissions ``path`` would get from ``open(path, "w")``: its own if it exists, else 0o666 minus the umask."""
    try:
        return Path(path).stat().st_mode & 0o7777
    except OSError:
        mask = os.umask(0o077)  # read the umask (for that instant restrictive, not permissive, for other threads)
        os.umask(mask)
        return 0o666 & ~mask


@contextmanager
def atomic_path(path):
    """Yield a temporary file name beside ``path`` (same suffix); on success it replaces ``path``.

    If the body raises, the temporary file is removed and ``path`` is left as it was.
    ``OSError`` (e.g. a missing or read-only folder) propagates for the caller to name.
    """
    path = Path(path)
    directory = path.parent if str(path.parent) else Path(".")
    fd, tmp = tempfile.mkstemp(prefix=f".{path.stem}.", suffix=path.suffix, dir=directory)
    _PENDING.add(tmp)
    try:
        os.close(fd)
        yield tmp
        os.chmod(tmp, new_file_mode(path))
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise
    finally:
        _PENDING.discard(tmp)


def write_text_atomic(path, text: str) -> Path:
    """Write ``text`` (UTF-8) to ``path`` whole or not at all."""
    with atomic_path(path) as tmp:
        with open(tmp, "w", encoding="utf-8") as fh:
            fh.write(text)
    return Path(path)
