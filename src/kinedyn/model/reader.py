"""The one hardened reader: every YAML and URDF file kinedyn reads comes through here.

Every file read is hostile. :func:`read_text` opens a path and gives back its
text only if

* the path is a ``str`` or ``os.PathLike`` without a NUL byte;
* it is a **regular file** once opened (a FIFO, a device such as
  ``/dev/zero``, a directory, or a symlink to one of them is refused; the file
  is opened non-blocking, so a FIFO never blocks);
* it holds at most :attr:`Limits.max_bytes` bytes (8 MiB), a YAML file at
  most :attr:`Limits.max_yaml_bytes` (1 MiB) (read with a bound, so a file
  that grows while it is read is refused as well);
* it is valid **UTF-8** (a byte-order mark is dropped).

:func:`load_yaml` parses YAML with PyYAML's safe loader (no Python tags, no
code), and further refuses

* **duplicate keys** in a mapping (PyYAML keeps the last one silently);
* mapping keys that are not strings (``1: x``, ``null: x``);
* nesting deeper than :attr:`Limits.max_depth` (no ``RecursionError``);
* documents whose **expanded** size, aliases counted as the copies they
  stand for, exceeds :attr:`Limits.max_nodes` nodes — the "billion laughs"
  alias bomb fails at once, while an anchor reused a few times still works.

Errors are :class:`~kinedyn.errors.ModelError` (or the ``error`` class the
caller names) and name the file, and the line where YAML says where.
:func:`shown` is the bounded ``repr`` used to echo a value in an error
(never a full ``str()`` of something a file made large).

The limits are a module-level :class:`Limits`, changed for a block of code
with :func:`limits` (or for a process with the environment variables
``KINEDYN_MAX_FILE_BYTES``, ``KINEDYN_MAX_YAML_BYTES``, ``KINEDYN_MAX_YAML_NODES``)::

    with kd.model.reader.limits(max_bytes=64 * 2**20):
        big = kd.load("big.urdf")

>>> import tempfile, pathlib
>>> path = pathlib.Path(tempfile.mkdtemp()) / "a.yaml"
>>> _ = path.write_text("a: 1\\na: 2\\n")
>>> try:
...     load_yaml(path, "robot file")
... except ModelError as err:
...     print(str(err).split(": ", 1)[1])
not valid YAML at line 2, column 1: duplicate key 'a' (first at line 1)
"""

from __future__ import annotations

import contextlib
import dataclasses
import os
import reprlib
import stat
from pathlib import Path

from ..errors import ArgumentError, ModelError

__all__ = ["Limits", "LIMITS", "limits", "read_text", "read_bytes", "load_yaml", "check_path", "shown",
           "text_field", "int_field", "key_names"]


def _env_int(name: str, default: int) -> int:
    try:
        value = int(os.environ.get(name, default))
    except ValueError:
        return default
    return value if value > 0 else default


@dataclasses.dataclass
class Limits:
    """What one file may ask of kinedyn (see the module docstring; README "Safety")."""

    #: Largest file read, bytes (8 MiB: the largest manufacturer URDF we know is about 1 MiB).
    max_bytes: int = dataclasses.field(default_factory=lambda: _env_int("KINEDYN_MAX_FILE_BYTES", 8 * 2**20))
    #: Largest YAML file, bytes (1 MiB: robot files are a few kB; PyYAML's safe loader parses about 1 MB/s).
    max_yaml_bytes: int = dataclasses.field(default_factory=lambda: _env_int("KINEDYN_MAX_YAML_BYTES", 2**20))
    #: Deepest nesting of YAML lists and mappings (robot files need 5).
    max_depth: int = 64
    #: Largest YAML document, counted with every alias expanded.
    max_nodes: int = dataclasses.field(default_factory=lambda: _env_int("KINEDYN_MAX_YAML_NODES", 1_000_000))
    #: Most joints (or links) a robot file or URDF may describe.
    max_joints: int = 4096


LIMITS = Limits()


@contextlib.contextmanager
def limits(**changes):
    """Change :data:`LIMITS` for the ``with`` block (e.g. ``limits(max_bytes=2**26)``)."""
    unknown = set(changes) - {f.name for f in dataclasses.fields(Limits)}
    if unknown:
        raise ArgumentError(f"limits: unknown limits {sorted(unknown)}; expected some of"
                            f" {[f.name for f in dataclasses.fields(Limits)]}")
    for key, value in changes.items():
        if isinstance(value, bool) or not isinstance(value, int) or value <= 0:
            raise ArgumentError(f"limits: {key}: expected a positive integer, got {shown(value)}")
    saved = dataclasses.replace(LIMITS)
    for key, value in changes.items():
        setattr(LIMITS, key, value)
    try:
        yield LIMITS
    finally:
        for f in dataclasses.fields(Limits):
            setattr(LIMITS, f.name, getattr(saved, f.name))


_REPR = reprlib.Repr()
_REPR.maxlevel, _REPR.maxlist, _REPR.maxtuple, _REPR.maxdict = 3, 6, 6, 6
_REPR.maxstring, _REPR.maxother, _REPR.maxlong = 60, 60, 40


def shown(value, limit: int = 100) -> str:
    """A short ``repr`` of ``value`` for an error message: bounded work, at most ``limit`` characters.

    >>> shown(list(range(1000)))
    '[0, 1, 2, 3, 4, 5, ...]'
    >>> len(shown("x" * 10**6)) <= 100
    True
    """
    try:
        text = _REPR.repr(value)
    except Exception:  # a hostile __repr__: say what it is instead
        text = f"<{type(value).__name__}>"
    return text if len(text) <= limit else text[:limit - 3] + "..."


def check_path(path, what: str, error=ModelError) -> Path:
    """``path`` as a :class:`Path`, refusing ``None``, non-paths and NUL bytes with a named error."""
    if isinstance(path, bytes):
        try:
            path = os.fsdecode(path)
        except UnicodeDecodeError:
            raise error(f"{what}: the path is not valid text: {shown(path)}") from None
    if not isinstance(path, (str, os.PathLike)):
        raise error(f"{what}: expected a file path, got {type(path).__name__}")
    text = os.fspath(path)
    if not isinstance(text, str):
        text = os.fsdecode(text)
    if "\x00" in text:
        raise error(f"{what}: the path {shown(text)} holds a NUL byte")
    if not text.strip():
        raise error(f"{what}: expected a file path, got an empty string")
    return Path(text)


def read_bytes(path, what: str = "file", error=ModelError, max_bytes: int | None = None) -> bytes:
    """The bytes of a regular file of at most ``max_bytes`` (default :attr:`LIMITS.max_bytes`)."""
    path = check_path(path, what, error)
    cap = LIMITS.max_bytes if max_bytes is None else int(max_bytes)
    try:
        fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_CLOEXEC", 0))
    except OSError as err:
        raise error(f"{path}: cannot read {what}: {err.strerror or err}") from None
    try:
        info = os.fstat(fd)
        if not stat.S_ISREG(info.st_mode):
            kind = ("a directory" if stat.S_ISDIR(info.st_mode) else "a FIFO" if stat.S_ISFIFO(info.st_mode)
                    else "a device" if stat.S_ISCHR(info.st_mode) or stat.S_ISBLK(info.st_mode)
                    else "a socket" if stat.S_ISSOCK(info.st_mode) else "not a regular file")
            raise error(f"{path}: cannot read {what}: it is {kind}, not a regular file")
        if info.st_size > cap:
            raise error(f"{path}: {what} is {info.st_size} bytes, over the limit of {cap} bytes (raise it with"
                        " kinedyn.model.reader.limits(max_bytes=..., max_yaml_bytes=...) or KINEDYN_MAX_FILE_BYTES,"
                        " KINEDYN_MAX_YAML_BYTES)")
        chunks, total = [], 0
        while True:
            try:
                chunk = os.read(fd, min(1 << 20, cap + 1 - total))
            except BlockingIOError:  # cannot happen for a regular file; never wait
                break
            except OSError as err:
                raise error(f"{path}: cannot read {what}: {err.strerror or err}") from None
            if not chunk:
                break
            chunks.append(chunk)
            total += len(chunk)
            if total > cap:
                raise error(f"{path}: {what} grew over the limit of {cap} bytes while it was read")
    finally:
        os.close(fd)
    return b"".join(chunks)


def decode(data: bytes, where: str, what: str, error=ModelError) -> str:
    """UTF-8 text of ``data`` (a byte-order mark dropped), or a named error giving the byte offset."""
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as err:
        raise error(f"{where}: {what} is not valid UTF-8 (byte {err.start}: {shown(data[err.start:err.start + 4])})"
                    ) from None
    return text[1:] if text.startswith("\ufeff") else text


def read_text(path, what: str = "file", error=ModelError, max_bytes: int | None = None) -> str:
    """The UTF-8 text of a regular file within the limits (see the module docstring)."""
    path = check_path(path, what, error)
    return decode(read_bytes(path, what, error, max_bytes), str(path), what, error)


# -- YAML --------------------------------------------------------------------------------------
def _loader_class():
    import yaml
    from yaml.constructor import ConstructorError
    from yaml.nodes import MappingNode, SequenceNode

    class Loader(yaml.SafeLoader):
        """PyYAML's safe loader, with depth, expanded-size, key-type and duplicate-key checks."""

        def __init__(self, stream):
            super().__init__(stream)
            self._depth = 0

        def compose_node(self, parent, index):
            self._depth += 1
            try:
                if self._depth > LIMITS.max_depth:
                    raise ConstructorError(None, None, f"nesting deeper than {LIMITS.max_depth} levels",
                                           self.peek_event().start_mark)
                return super().compose_node(parent, index)
            finally:
                self._depth -= 1

        def construct_document(self, node):
            _expanded_size(node, LIMITS.max_nodes)
            return super().construct_document(node)

        def construct_mapping(self, node, deep=False):
            if isinstance(node, MappingNode):
                seen = {}
                for key_node, _ in node.value:
                    if key_node.tag == "tag:yaml.org,2002:merge":
                        continue
                    if key_node.tag != "tag:yaml.org,2002:str":
                        raise ConstructorError(None, None, f"mapping keys must be text, got {shown(key_node.value)}"
                                               f" ({key_node.tag.rsplit(':', 1)[-1]})", key_node.start_mark)
                    key = key_node.value
                    if key in seen:
                        raise ConstructorError(None, None, f"duplicate key {shown(key)} (first at line {seen[key]})",
                                               key_node.start_mark)
                    seen[key] = key_node.start_mark.line + 1
            return super().construct_mapping(node, deep)

    def _expanded_size(root, cap: int) -> None:
        sizes = {}
        stack = [(root, False)]
        while stack:  # iterative post-order with memo: linear in the distinct nodes
            node, done = stack.pop()
            key = id(node)
            if key in sizes:
                continue
            if isinstance(node, SequenceNode):
                children = node.value
            elif isinstance(node, MappingNode):
                children = [x for pair in node.value for x in pair]
            else:
                sizes[key] = 1
                continue
            if done:
                total = 1 + sum(sizes[id(c)] for c in children)
                if total > cap:
                    raise ConstructorError(None, None, f"the document expands (aliases counted) to more than {cap}"
                                           " nodes: an alias bomb?", node.start_mark)
                sizes[key] = total
            else:
                stack.append((node, True))
                stack.extend((c, False) for c in children if id(c) not in sizes)

    return Loader


_LOADER = None


def parse_yaml(text: str, where: str, error=ModelError):
    """Parse YAML ``text`` with the checks of :func:`load_yaml`; errors name ``where`` and the line."""
    import yaml

    global _LOADER
    if _LOADER is None:
        _LOADER = _loader_class()
    loader = _LOADER(text)
    try:
        return loader.get_single_data()
    except yaml.YAMLError as err:
        mark = getattr(err, "problem_mark", None)
        at = f" at line {mark.line + 1}, column {mark.column + 1}" if mark else ""
        problem = getattr(err, "problem", None) or str(err)
        raise error(f"{where}: not valid YAML{at}: {' '.join(str(problem).split())}") from None
    except RecursionError:  # the depth check comes first; this is a last line of defence
        raise error(f"{where}: not valid YAML: nested too deeply") from None
    finally:
        loader.dispose()


def load_yaml(path, what: str = "file", error=ModelError):
    """Read and parse a YAML file within the limits; errors (``error``) name the file."""
    path = check_path(path, what, error)
    cap = min(LIMITS.max_bytes, LIMITS.max_yaml_bytes)
    return parse_yaml(read_text(path, what, error, cap), str(path), error)


# -- typed fields -------------------------------------------------------------------------------
def text_field(value, where: str, error=ModelError, numbers: bool = False) -> str:
    """A text field (``name``, ``description``...): a string (or, with ``numbers``, an int), else a named error.

    >>> text_field("ur5", "name")
    'ur5'
    >>> try:
    ...     text_field([1, 2], "robot.yaml: name")
    ... except ModelError as err:
    ...     print(err)
    robot.yaml: name: expected text, got [1, 2]
    """
    if isinstance(value, str):
        return value
    if numbers and isinstance(value, int) and not isinstance(value, bool) and abs(value) < 10**18:
        return str(value)
    raise error(f"{where}: expected text, got {shown(value)}")


def key_names(keys) -> list:
    """Mapping keys for an error message, sorted (keys of any type; each shortened).

    >>> key_names({"b", "a", 3})
    ['3', 'a', 'b']
    """
    return sorted((k if isinstance(k, str) else shown(k))[:60] for k in keys)


def int_field(value, where: str, low: int, high: int, error=ModelError) -> int:
    """An integer in ``[low, high]`` (``true`` is not 1), else a named error."""
    if isinstance(value, bool) or not isinstance(value, int) or not low <= value <= high:
        raise error(f"{where}: expected an integer {low}..{high}, got {shown(value)}")
    return int(value)
