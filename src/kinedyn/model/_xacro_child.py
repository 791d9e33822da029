"""Expand one .xacro file in a child process with limits (run by :mod:`kinedyn.model.xacro_sandbox`).

This file is run as a script (``python -I _xacro_child.py``), never imported
by kinedyn: it imports only the standard library and ``xacro``. Before
xacro is imported it limits its own address space, CPU time and the size of
files it writes; then it disables ``$(env)``, ``$(optenv)`` and ``$(find)``,
and lets xacro open only regular files below ``root`` (includes and
``xacro.load_yaml`` alike). The expanded URDF goes to ``out``.

Usage: ``_xacro_child.py INPUT ROOT OUT MAX_BYTES MEMORY_BYTES CPU_SECONDS``.
Exit code 0 on success; 3 with a one-line reason on stderr otherwise.
"""

import errno
import os
import resource
import stat
import sys


def _limit(kind, value):
    try:
        soft, hard = resource.getrlimit(kind)
        value = value if hard == resource.RLIM_INFINITY else min(value, hard)
        resource.setrlimit(kind, (value, hard))
    except (ValueError, OSError):  # a limit the platform does not have: the parent's timeout still holds
        pass


def main(argv):
    source, root, out, max_bytes, memory, cpu = argv[1], argv[2], argv[3], int(argv[4]), int(argv[5]), int(argv[6])
    _limit(resource.RLIMIT_AS, memory)
    _limit(resource.RLIMIT_CPU, cpu)
    _limit(resource.RLIMIT_FSIZE, 4 * max_bytes)
    root = os.path.realpath(root)

    import builtins

    import xacro
    from xacro import substitution_args as subst

    def refused(what):
        def fail(*args, **kwargs):
            raise subst.SubstitutionException(f"{what} is disabled in kinedyn's xacro expansion")
        return fail

    subst._eval_env = refused("$(env ...)")
    subst._eval_optenv = refused("$(optenv ...)")
    subst._eval_find = refused("$(find ...)")

    def guarded_open(name, mode="r", *args, **kwargs):
        if any(c in mode for c in "wax+"):
            raise PermissionError(errno.EACCES, "xacro may not write files", name)
        real = os.path.realpath(os.path.join(getattr(xacro, "root_dir", ""), name))
        if os.path.commonpath([real, root]) != root:
            raise PermissionError(errno.EACCES, f"outside the folder of the file being expanded ({root})", name)
        info = os.stat(real)
        if not stat.S_ISREG(info.st_mode):
            raise PermissionError(errno.EACCES, "not a regular file", name)
        if info.st_size > max_bytes:
            raise PermissionError(errno.EFBIG, f"{info.st_size} bytes, over the limit of {max_bytes}", name)
        return builtins.open(real, mode, *args, **kwargs)

    xacro.open = guarded_open  # xacro opens includes and load_yaml files through its module-global name
    try:
        doc = xacro.process_file(source)
        data = doc.toxml(encoding="utf-8")
    except MemoryError:
        sys.stderr.write("xacro ran out of its memory limit\n")
        return 3
    except RecursionError:
        sys.stderr.write("xacro recursed too deeply (a macro calling itself?)\n")
        return 3
    except BaseException as err:  # xacro raises its own exceptions and plain ones alike
        sys.stderr.write(" ".join(f"{type(err).__name__}: {err}".split())[:500] + "\n")
        return 3
    if len(data) > max_bytes:
        sys.stderr.write(f"the expanded URDF is {len(data)} bytes, over the limit of {max_bytes}\n")
        return 3
    with builtins.open(out, "wb") as fh:
        fh.write(data)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
