"""`kinedyn demo`: the guided tour runs on a machine without a display and writes every figure it lists."""

import os
import re
import subprocess
import sys

import matplotlib.image
import numpy as np

from kinedyn.cli import main
from kinedyn.cli.demo import STEPS


def test_demo_writes_every_figure_it_lists(tmp_path):
    """The whole tour, headless (no DISPLAY, no MPLBACKEND), in a fresh process: every listed file is a picture."""
    folder = tmp_path / "tour"
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "MPLBACKEND", "WAYLAND_DISPLAY")}
    env["COLUMNS"] = "250"
    run = subprocess.run([sys.executable, "-c", "import sys; from kinedyn.cli import main; sys.exit(main())",
                          "demo", "--out", str(folder)], capture_output=True, text=True, env=env, timeout=420)
    assert run.returncode == 0, run.stderr[-2000:]
    out = run.stdout
    for k, (title, _) in enumerate(STEPS, 1):
        assert f"Step {k} of {len(STEPS)}. {title}" in out
    listed = re.findall(r"^  (\S+\.(?:png|gif)): ", out, flags=re.M)
    announced = re.findall(r"figure: (\S+)$", out, flags=re.M)
    assert len(listed) >= len(STEPS) and sorted(listed) == sorted(announced)
    assert sorted(os.listdir(folder)) == sorted(os.path.basename(p) for p in listed)   # nothing unlisted
    for name in listed:
        img = matplotlib.image.imread(name)
        img = img if img.dtype == np.uint8 else (np.clip(img, 0, 1) * 255).astype(np.uint8)
        assert img.shape[0] >= 250 and img.shape[1] >= 250, name
        rgb = img[..., :3].reshape(-1, 3)
        assert len(np.unique(rgb.astype(np.uint32) @ [65536, 256, 1])) >= 40, name
        assert np.mean(np.any(rgb < 235, axis=1)) > 0.02, name
    for name in [p for p in listed if p.endswith(".gif")]:
        from PIL import Image

        with Image.open(name) as im:
            assert im.n_frames >= 10, name
    # the numbers the tour explains are there
    for text in ("singular values [2.236, 0]", "inconsistent", "8 joint configurations", "tau = [20, 10] N m",
                 "tau1 = 2 tau2", "interferes", "no peg goes below the table top"):
        assert text in out, text


def test_demo_steps_option(capsys, tmp_path):
    """--steps runs a subset; a bad step list is refused with one line."""
    code = main(["demo", "--out", str(tmp_path / "d"), "--steps", "5"])
    out, _ = capsys.readouterr()
    assert code == 0 and "Step 5 of" in out and "Step 1 of" not in out
    assert sorted(os.listdir(tmp_path / "d")) == ["01-planar-statics.png"]
    code = main(["demo", "--steps", "0,99"])
    _, err = capsys.readouterr()
    assert code == 2 and "--steps: expected step numbers" in err


def test_demo_refuses_an_unusable_folder(capsys, tmp_path):
    """--out naming an existing file is a clear error."""
    target = tmp_path / "taken"
    target.write_text("x")
    code = main(["demo", "--out", str(target), "--steps", "5"])
    _, err = capsys.readouterr()
    assert code == 2 and "cannot create the folder" in err
