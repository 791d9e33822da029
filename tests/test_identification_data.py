"""Motion logs: the CSV format, its bounded reader's errors, and the zero-phase differentiation."""

import numpy as np
import pytest

import kinedyn as kd
from kinedyn.errors import ArgumentError
from kinedyn.identification import LogError, MotionLog, differentiate, read_log


def _log(rng, T=50, n=2, rates=False):
    t = np.arange(T) * 0.01
    q = rng.normal(size=(T, n))
    extra = {"qd": rng.normal(size=(T, n)), "qdd": rng.normal(size=(T, n))} if rates else {}
    return MotionLog(t=t, q=q, tau=rng.normal(size=(T, n)), **extra)


def test_csv_round_trip(rng, tmp_path):
    """to_csv then read_log gives the same arrays, with and without rates."""
    for rates in (False, True):
        log = _log(rng, rates=rates)
        back = read_log(log.to_csv(tmp_path / "log.csv"), n=2)
        for key in ("t", "q", "tau") + (("qd", "qdd") if rates else ()):
            assert np.array_equal(getattr(back, key), getattr(log, key))
        assert (back.qd is None) == (not rates)


def test_simulation_csv_is_a_log(tmp_path):
    """The CSV of kd.simulate (t, q, qd, qdd, tau, energy) reads as a log with measured rates."""
    arm = kd.load("planar2r")
    sim = kd.simulate(arm, [0.1, 0.2], [0.0, 0.0], 0.5, friction=False, t_eval=np.linspace(0, 0.5, 26))
    log = read_log(sim.to_csv(tmp_path / "sim.csv"), n=2)
    assert np.allclose(log.q, sim.q) and np.allclose(log.qdd, sim.qdd) and np.allclose(log.tau, sim.tau)


def test_columns_in_any_order_and_comments(tmp_path):
    """Columns may come in any order, extra ones are ignored, '#' lines are comments."""
    f = tmp_path / "log.csv"
    f.write_text("# a log\nnote,tau1,t,q1\n7,1.0,0.0,0.5\n8,2.0,0.1,0.6\n")
    log = read_log(f)
    assert log.n == 1 and np.array_equal(log.tau[:, 0], [1.0, 2.0]) and np.array_equal(log.t, [0.0, 0.1])


@pytest.mark.parametrize("text, message", [
    ("t,q1\n0,1\n1,2\n", "missing column.*tau1"),
    ("q1,tau1\n0,1\n1,2\n", "no column 't'"),
    ("t,q1,tau1\n0,1,2\n0.1,x,3\n", r"row 3: column 'q1': expected a number, got 'x'"),
    ("t,q1,tau1\n0,1,2\n0.1,nan,3\n", r"row 3: column 'q1': expected a finite number"),
    ("t,q1,tau1\n0,1,2\n0.1,1\n", r"row 3: expected 3 comma-separated values"),
    ("t,q1,tau1\n0,1,2\n0,1,3\n", r"row 3: column 't': times must increase"),
    ("t,q1,tau1,qd1\n0,1,2,3\n0.1,1,3,4\n", None),
    ("t,q1,q2,tau1,tau2,qd1\n0,1,2,3,4,5\n0.1,1,3,4,5,6\n", r"qd1..qd2 are incomplete \(missing qd2\)"),
    ("t,q1,tau1\n0,1,2\n", "at least two data rows"),
    ("", "empty"),
    ("t,t,q1,tau1\n0,0,1,2\n1,1,1,2\n", "'t' appears twice"),
])
def test_bad_files_name_file_row_and_column(tmp_path, text, message):
    """Each broken file raises LogError naming the file and where."""
    f = tmp_path / "bad.csv"
    f.write_text(text)
    if message is None:
        assert read_log(f).qd is not None and read_log(f).qdd is None
        return
    with pytest.raises(LogError, match=message) as err:
        read_log(f)
    assert "bad.csv" in str(err.value)


def test_size_and_row_caps(tmp_path):
    """Files over the byte or row cap are refused before parsing."""
    f = tmp_path / "big.csv"
    f.write_text("t,q1,tau1\n" + "".join(f"{i},0,0\n" for i in range(100)))
    with pytest.raises(LogError, match="bytes"):
        read_log(f, max_bytes=100)
    with pytest.raises(LogError, match="rows"):
        read_log(f, max_rows=10)
    with pytest.raises(LogError, match="cannot read"):
        read_log(tmp_path / "missing.csv")
    (tmp_path / "bin.csv").write_bytes(b"t,q1,tau1\n\xff\xfe\n")
    with pytest.raises(LogError, match="UTF-8"):
        read_log(tmp_path / "bin.csv")


def test_differentiation_matches_the_analytic_derivatives():
    """Filtered q and its differences match sin's derivatives well below the cut-off."""
    t = np.arange(0, 6, 0.005)
    w = 2 * np.pi * 0.5
    q = np.column_stack([np.sin(w * t), 0.3 * np.cos(2 * w * t)])
    qf, qd, qdd, fc = differentiate(t, q, cutoff=8.0)
    inner = slice(200, -200)
    assert fc == 8.0
    assert np.abs(qd[inner] - np.column_stack([w * np.cos(w * t), -0.6 * w * np.sin(2 * w * t)])[inner]).max() < 1e-4
    assert np.abs(qdd[inner] + np.column_stack([w * w * np.sin(w * t), 1.2 * w * w * np.cos(2 * w * t)])[inner]).max() < 1e-3


def test_differentiation_arguments():
    """Uneven samples, cut-offs above Nyquist and too short logs are refused."""
    t = np.arange(100) * 0.01
    q = np.zeros((100, 1))
    with pytest.raises(ArgumentError, match="Nyquist"):
        differentiate(t, q, cutoff=60.0)
    t2 = t.copy()
    t2[50:] += 0.003
    with pytest.raises(ArgumentError, match="evenly spaced"):
        differentiate(t2, q)
    with pytest.raises(ArgumentError, match="samples"):
        differentiate(t[:10], q[:10])
    assert differentiate(t, q)[3] == 10.0                        # the default cut-off


def test_log_validation(rng):
    """Shapes, NaN and non-increasing times in the arrays raise errors naming them."""
    t = np.arange(5) * 0.1
    with pytest.raises(ArgumentError, match="tau"):
        MotionLog(t=t, q=np.zeros((5, 2)), tau=np.zeros((4, 2)))
    with pytest.raises(ArgumentError, match="finite"):
        MotionLog(t=t, q=np.full((5, 2), np.nan), tau=np.zeros((5, 2)))
    with pytest.raises(ArgumentError, match="increasing"):
        MotionLog(t=t[::-1], q=np.zeros((5, 2)), tau=np.zeros((5, 2)))
    assert "5 samples of 2 joints" in repr(MotionLog(t=t, q=np.zeros((5, 2)), tau=np.zeros((5, 2))))
