"""Built-in mechanisms and ``load_mechanism``: a built-in name or a mechanism file."""

from __future__ import annotations

import difflib
import functools
from pathlib import Path

from ..errors import ModelError, ModelNotFoundError
from . import mechanism_file
from .mechanism import Mechanism

DATA = Path(__file__).with_name("data")


def mechanisms() -> list[str]:
    """Names of the built-in parallel mechanisms.

    >>> mechanisms()
    ['3rrr', 'fivebar', 'fourbar', 'stewart']
    """
    return sorted(p.stem for p in DATA.glob("*.yaml"))


@functools.lru_cache(maxsize=None)
def _builtin(name: str) -> Mechanism:
    return mechanism_file.read(DATA / f"{name}.yaml")


def is_mechanism(name) -> bool:
    """Whether ``name`` is a built-in mechanism or a YAML file that says ``kind: parallel``.

    >>> is_mechanism("fivebar"), is_mechanism("puma560")
    (True, False)
    """
    if isinstance(name, Mechanism):
        return True
    if not isinstance(name, (str, Path)) or "\x00" in str(name):
        return False
    return str(name) in mechanisms() or mechanism_file.is_mechanism_file(name)


def load_mechanism(name) -> Mechanism:
    """A parallel mechanism from a built-in name (see :func:`mechanisms`) or a mechanism file.

    Built-in mechanisms are read once and shared: mechanisms are immutable.

    Raises
    ------
    ModelNotFoundError
        For an unknown name; the message lists the built-in mechanisms and the closest match.

    >>> m = load_mechanism("stewart")
    >>> len(m.legs), m.n, m.dof
    (6, 18, 6)
    """
    if isinstance(name, Mechanism):
        return name
    if not isinstance(name, (str, Path)):
        raise ModelNotFoundError(f"mechanism: expected a built-in name or a file path, got {type(name).__name__}")
    from ..model import reader

    path = reader.check_path(name, "mechanism")
    text = str(name)
    if path.suffix.lower() not in (".yaml", ".yml"):
        if text in mechanisms():
            return _builtin(text)
        if path.exists():
            raise ModelError(f"{path}: unknown mechanism file type {path.suffix!r}; expected .yaml or .yml")
        close = difflib.get_close_matches(text, mechanisms(), n=1)
        hint = f"; did you mean {close[0]!r}?" if close else ""
        raise ModelNotFoundError(f"mechanism: no built-in mechanism or file {text!r}{hint}"
                                 f" (built-in: {', '.join(mechanisms())})")
    if not path.exists():
        raise ModelNotFoundError(f"mechanism: file {text!r} does not exist")
    return mechanism_file.read(path)
