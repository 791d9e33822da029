"""docs/velocity-statics.md and docs/dynamics.md: every ```python block runs as it stands, in order per page."""

import os
import re
from pathlib import Path

import pytest

DOCS = Path(__file__).resolve().parent.parent / "docs"


@pytest.mark.parametrize("page", ["velocity-statics.md", "dynamics.md"])
def test_python_blocks_run_in_order(page, tmp_path):
    """Each page's blocks, executed in order in a scratch folder (files they write go there)."""
    blocks = re.findall(r"```python\n(.*?)```", (DOCS / page).read_text(encoding="utf-8"), flags=re.S)
    assert len(blocks) >= 5
    namespace = {"__name__": "docs"}
    here = os.getcwd()
    os.chdir(tmp_path)
    try:
        for i, block in enumerate(blocks):
            exec(compile(block, f"docs/{page} python block {i + 1}", "exec"), namespace)
    finally:
        os.chdir(here)
