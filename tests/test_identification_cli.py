"""`kinedyn excite` and `kinedyn identify`: files, JSON, the robot file, the plot, and clean errors."""

import json

import numpy as np

import kinedyn as kd
from kinedyn.cli import main
from kinedyn.identification import read_log


def run(capsys, *args):
    code = main([str(a) for a in args])
    out, err = capsys.readouterr()
    return code, out, err


def test_excite_then_identify(capsys, tmp_path):
    """excite writes a log with the model's torques; identify recovers the model's base parameters from it."""
    csv = tmp_path / "excite.csv"
    code, out, _ = run(capsys, "excite", "planar2r", "--duration", "4", "--harmonics", "3", "--maxiter", "3",
                       "--rate", "50", "--out", csv, "--json")
    assert code == 0
    info = json.loads(out)
    log = read_log(csv, n=2)
    arm = kd.load("planar2r")
    assert log.samples == info["samples"] == 201 and log.qdd is not None
    assert np.allclose(log.tau, arm.rnea(log.q, log.qd, log.qdd))
    yaml = tmp_path / "id.yaml"
    code, out, _ = run(capsys, "identify", "planar2r", csv, "--out", yaml, "--plot", tmp_path / "fit.png", "--json")
    assert code == 0
    res = json.loads(out)
    for row in res["base"]:
        assert abs(row["estimate"] - row["nominal"]) < 1e-6 * max(1.0, abs(row["nominal"])), row
    assert res["cutoff"] is None and kd.load(yaml).n == 2 and (tmp_path / "fit.png").stat().st_size > 1000


def test_simulated_log_and_text_report(capsys, tmp_path):
    """excite --simulate writes a noisy log without rates; identify prints the table, RMS and validation."""
    csv = tmp_path / "run.csv"
    code, out, err = run(capsys, "excite", "planar2r", "--duration", "3", "--harmonics", "2", "--maxiter", "2",
                         "--rate", "100", "--simulate", "--noise", "0.02", "--encoder-bits", "20", "--out", csv)
    assert code == 0 and "simulated log" in out and "simulating" in err
    log = read_log(csv, n=2)
    assert log.qd is None and log.samples == 301
    code, out, _ = run(capsys, "identify", "planar2r", csv, "--method", "wls", "--validate", csv)
    assert code == 0
    assert "WLS identification" in out and "mc_x1 + m1 + m2" in out and "validation on" in out


def test_errors_are_one_line(capsys, tmp_path):
    """Bad files and options exit 2 with one line on stderr."""
    bad = tmp_path / "bad.csv"
    bad.write_text("t,q1,q2,tau1,tau2\n0,0,0,0,x\n")
    for args in (("identify", "planar2r", bad), ("identify", "planar2r", tmp_path / "none.csv"),
                 ("identify", "planar2r", bad, "--method", "magic"), ("identify", "planar2r", bad, "--out", "x.txt"),
                 ("excite", "planar2r", "--duration", "-1", "--out", tmp_path / "e.csv"),
                 ("excite", "planar2r", "--encoder-bits", "99", "--out", tmp_path / "e.csv")):
        code, _, err = run(capsys, *args)
        assert code == 2 and err.startswith("kinedyn: error:") and len(err.strip().splitlines()) == 1, (args, err)
