"""Make the figure of docs/identification.md by running its code: ``python docs/make_identification_figure.py``.

The ```python blocks of the page run in order in a scratch folder (the page's
code writes ``identification-fit.png`` there); the figure is shrunk to a
128-colour palette and moved into ``docs/figures/``, whole or not at all.
"""

from __future__ import annotations

import os
import shutil
import sys
import tempfile
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

from make_figures import FIGURES, code_blocks, run_blocks, shrink  # noqa: E402

PAGE = HERE / "identification.md"
FIGURE = "identification-fit.png"


def main() -> int:
    import matplotlib

    matplotlib.use("Agg")
    scratch = Path(tempfile.mkdtemp(prefix=".figures-", dir=HERE))
    try:
        run_blocks(code_blocks(PAGE.read_text(encoding="utf-8")), scratch)
        made = scratch / FIGURE
        if not made.is_file():
            print(f"{PAGE.name} did not write {FIGURE}", file=sys.stderr)
            return 1
        shrink(made)
        os.chmod(made, 0o644)
        os.replace(made, FIGURES / FIGURE)
    finally:
        shutil.rmtree(scratch, ignore_errors=True)
    print(f"{FIGURES / FIGURE}: {(FIGURES / FIGURE).stat().st_size / 1000:.0f} kB")
    return 0


if __name__ == "__main__":
    sys.exit(main())
