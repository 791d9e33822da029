"""xacro expansion, only on request, in a child process with a time and memory limit.

xacro evaluates the ``${...}`` expressions of a file as Python, and its
sandbox can be escaped: **expanding a .xacro file runs the file's code**. So
kinedyn expands one only when asked (``kd.load(path, allow_xacro=True)``,
``--allow-xacro`` on the command line), never a file named inside a robot,
mechanism or scenario file. With the opt-in, the expansion runs in a child
Python process (``python -I``, empty environment, a fresh temporary working
folder) that

* is limited to :data:`MEMORY_BYTES` of address space and :data:`TIMEOUT`
  seconds (CPU and wall clock), so ``${9**9**9}`` or a recursive macro ends
  with a :class:`~kinedyn.errors.ModelError`;
* refuses ``$(env ...)``, ``$(optenv ...)`` and ``$(find ...)``;
* lets xacro open only regular files below the folder of the file expanded
  (``xacro:include`` and ``xacro.load_yaml`` alike), each within the size
  limit of :mod:`kinedyn.model.reader`;
* hands back a URDF within that size limit, which is then read like any URDF.

These restrictions hold for what xacro itself does. Code that escapes xacro's
sandbox runs in that child with the user's rights (within its memory and
time limits, without the parent's environment variables): the opt-in is for
files you trust.
"""

from __future__ import annotations

import os
import subprocess
import sys
import tempfile
from pathlib import Path

from ..errors import ModelError
from . import reader

__all__ = ["expand", "TIMEOUT", "MEMORY_BYTES"]

#: Wall-clock and CPU limit of one expansion, s.
TIMEOUT = 10
#: Address-space limit of the child process, bytes.
MEMORY_BYTES = 1 << 30

CHILD = Path(__file__).with_name("_xacro_child.py")


def refusal(path) -> ModelError:
    """The error for a .xacro file loaded without the opt-in."""
    return ModelError(f"{path}: .xacro files run code when expanded (xacro evaluates ${{...}} as Python), so kinedyn"
                      " expands one only on request: kd.load(path, allow_xacro=True) or --allow-xacro, for files you"
                      f" trust; or expand it yourself (`xacro {Path(str(path)).name} > robot.urdf`) and load the URDF")


def refusal_inside(path, where: str) -> ModelError:
    """The error for a .xacro file named inside a robot, mechanism or scenario file (never expanded)."""
    return ModelError(f"{where}: {path}: a .xacro file named inside a YAML file is never expanded (expanding runs"
                      f" its code); expand it yourself (`xacro {Path(str(path)).name} > robot.urdf`) and name the URDF")


def expand(path) -> bytes:
    """The URDF that ``path`` (a .xacro file) expands to, expanded with the limits of the module docstring."""
    path = reader.check_path(path, "xacro file")
    reader.read_bytes(path, "xacro file")   # a regular file within the size cap, before any child is started
    import importlib.util

    if importlib.util.find_spec("xacro") is None:  # the install hint here rather than an error in the child
        raise ModelError(f"{path}: reading .xacro files needs the xacro package: install it with"
                         f" `pip install xacro` (or expand the file yourself: `xacro {path.name} > robot.urdf`)"
                         ) from None
    source = os.path.realpath(path)
    root = os.path.dirname(source)
    with tempfile.TemporaryDirectory(prefix="kinedyn-xacro-") as work:
        out = os.path.join(work, "expanded.urdf")
        cmd = [sys.executable, "-I", str(CHILD), source, root, out, str(reader.LIMITS.max_bytes),
               str(MEMORY_BYTES), str(TIMEOUT)]
        env = {"PATH": os.defpath, "LANG": "C.UTF-8", "PYTHONHASHSEED": "0"}
        try:
            proc = subprocess.run(cmd, cwd=work, env=env, stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL,
                                  stderr=subprocess.PIPE, timeout=TIMEOUT + 5)
        except subprocess.TimeoutExpired:
            raise ModelError(f"{path}: xacro did not finish within {TIMEOUT} s (the expansion was stopped)") from None
        except OSError as err:
            raise ModelError(f"{path}: cannot start the xacro expansion: {err.strerror or err}") from None
        if proc.returncode != 0:
            why = " ".join(proc.stderr.decode("utf-8", "replace").split())[-400:]
            if proc.returncode < 0 or not why:
                why = (f"stopped by signal {-proc.returncode} (its time limit of {TIMEOUT} s or memory limit of"
                       f" {MEMORY_BYTES >> 20} MiB)" if proc.returncode < 0 else f"exit code {proc.returncode}")
            raise ModelError(f"{path}: xacro could not expand the file: {why}")
        return reader.read_bytes(out, "expanded URDF")
