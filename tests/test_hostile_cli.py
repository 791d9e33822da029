"""Extreme options and signals on the command line (issue 12): one line on stderr, the right exit code, no mess.

Commands run in a child process with a memory and a time limit
(:mod:`hostile`); the signal tests run ``kinedyn`` as its own process.
"""

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from hostile import Sandbox

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "pick_and_place.yaml"


@pytest.fixture(scope="module")
def box():
    """The limited child process of this module."""
    sandbox = Sandbox()
    yield sandbox
    sandbox.close()


def refused(result, option, *parts):
    """Exit code 2, one line on stderr naming ``option``, nothing before it (no progress, no warnings)."""
    code, out, err = result
    assert code == 2, result
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(f"kinedyn: error: {option}"), err
    for part in parts:
        assert part in lines[0], (part, lines[0])
    return out


@pytest.mark.parametrize("args, option, parts", [
    (["trajectory", "puma560", "--via", "zero;ready", "--dt", "1e-12", "--out", "x.csv"], "--dt", ["cap of"]),
    (["trajectory", "puma560", "--via", "zero;ready", "--duration", "1e-300"], "duration", ["at least 1e-09 s"]),
    (["trajectory", "puma560", "--via", "zero;ready", "--dt", "nan"], "--dt", []),
    (["simulate", "planar2r", "--samples", "10000000000"], "--samples", ["over the cap of 10000000 samples"]),
    (["simulate", "planar2r", "--t", "inf"], "--t", []),
    (["simulate", "planar2r", "--kp", "nan"], "--kp", []),
    (["workspace", "planar2r", "--samples", "10000000000"], "--samples", ["over the cap"]),
    (["singularity", "puma560", "--find", "100000000"], "--find", ["over the cap of 1000000 starts"]),
    (["ik", "puma560", "--from-q", "ready", "--max-iter", "1" + "0" * 23], "--max-iter", ["cap"]),
    (["ik", "puma560", "--from-q", "ready", "--restarts", "1000000000"], "--restarts", ["cap"]),
    (["animate", "planar2r", "--via", "zero;zero", "--fps", "1e9"], "--fps", []),
    (["fk", "puma560", "--q", "1e400,0,0,0,0,0"], "--q", ["finite"]),
    (["fk", "bad\x00name.yaml"], "robot", ["NUL byte"]),
])
def test_extreme_options_are_refused_before_any_work(box, tmp_path, args, option, parts):
    """--dt 1e-12, --samples 1e10, --find 1e8, --max-iter 1e23, --duration 1e-300, NaN: exit 2, one clean line."""
    refused(box.cli(args, tmp_path), option, *parts)
    assert not any(p.name.startswith(".") for p in tmp_path.iterdir())


def test_check_coarse_dt_before_planning(box):
    """check --dt 1e-12 is refused from the segment times before anything is planned."""
    refused(box.cli(["check", str(EXAMPLE), "--dt", "1e-12"]), "--dt", "cap of")
    refused(box.cli(["check", str(EXAMPLE), "--dt", "-1"]), "--dt")


def test_json_failures_print_an_error_object_on_stdout(box):
    """--json on failure: {"error": {"type", "message"}} on stdout, and the one line on stderr."""
    code, out, err = box.cli(["fk", "puma560", "--q", "1,2", "--json"])
    assert code == 2 and err.startswith("kinedyn: error: --q: expected 6 numbers")
    assert json.loads(out) == {"error": {"type": "ArgumentError", "message": "--q: expected 6 numbers, got 2 ('1,2')"}}
    code, out, _ = box.cli(["simulate", "planar2r", "--samples", "1", "--json"])
    assert code == 2 and json.loads(out)["error"]["message"].startswith("--samples")


def test_simulate_stops_at_its_budget_with_exit_code_1(box):
    """simulate --t 1e12 and PD gains of 1e12 end at the evaluation budget: exit 1, the reason printed."""
    code, out, _ = box.cli(["simulate", "planar2r", "--t", "1e12", "--max-evaluations", "2000"])
    assert code == 1 and "budget of 2000 forward-dynamics evaluations" in out
    code, out, _ = box.cli(["simulate", "planar2r", "--controller", "pd", "--target", "0.5,0.5", "--kp", "1e12",
                            "--kd", "2e6", "--max-evaluations", "2000", "--json"])
    assert code == 1 and json.loads(out)["success"] is False


@pytest.fixture(scope="module")
def joint_scenario(tmp_path_factory):
    """The lecture's scenario with segment 1→2 a joint motion of 1 s (the pegs dig 16.3 mm into the table)."""
    text = EXAMPLE.read_text().replace("- {motion: translate, duration: 1.0}                   # 1 -> 2",
                                       "- {motion: joint, duration: 1.0}                       # 1 -> 2")
    assert "motion: joint, duration: 1.0}" in text
    path = tmp_path_factory.mktemp("scenario") / "joint.yaml"
    path.write_text(text)
    return path


@pytest.mark.parametrize("dt", [0.005, 0.2, 2.0, 10.0])
def test_a_coarse_dt_finds_the_same_penetration(box, joint_scenario, dt):
    """check at dt 0.005, 0.2, 2 and 10 s: 'interferes', 16.3 mm, exit 1 (dt 2 said 'touches', exit 0 before)."""
    verdict, depth = box.call("hostile:check_dt", str(joint_scenario), dt)
    assert verdict == "interferes" and round(depth, 1) == 16.3
    if dt == 2.0:
        code, out, _ = box.cli(["check", str(joint_scenario), "--dt", "2"])
        assert code == 1 and "interferes: peg3 goes 16.3 mm into table" in out


def test_allow_xacro_is_accepted_by_commands_that_load_a_robot(box, tmp_path):
    """--allow-xacro expands a trusted .xacro for any ROBOT command; without it, exit 2."""
    xacro = tmp_path / "arm.urdf.xacro"
    xacro.write_text('<robot name="a" xmlns:xacro="http://www.ros.org/wiki/xacro"><xacro:property name="h"'
                     ' value="0.5"/><link name="b"/><link name="l"/><joint name="j" type="revolute"><parent link="b"/>'
                     '<child link="l"/><origin xyz="0 0 ${h}"/><limit lower="-1" upper="1" effort="1" velocity="1"/>'
                     '</joint></robot>')
    refused(box.cli(["fk", str(xacro)]), str(xacro), "--allow-xacro")
    code, out, err = box.cli(["fk", str(xacro), "--allow-xacro", "--json"])
    assert code == 0, err
    assert json.loads(out)["frames"][0]["T"][2][3] == 0.5


def _animate(tmp_path):
    cmd = [sys.executable, "-c", "from kinedyn.cli import main; main()", "animate", "puma560", "--via",
           "zero;ready;zero;ready", "--duration", "30", "--fps", "30", "--out", str(tmp_path / "arm.gif")]
    env = {**os.environ, "MPLBACKEND": "Agg"}
    return subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, env=env, cwd=tmp_path)


def _wait_for_temp_file(folder, proc, deadline):
    while not any(p.name.startswith(".arm.") for p in folder.iterdir()):
        if proc.poll() is not None or time.time() > deadline:
            proc.kill()
            raise AssertionError(f"animate ended (or took too long) before writing: {proc.communicate()}")
        time.sleep(0.05)


def test_signals_during_animate_remove_the_temp_file_and_say_interrupted(tmp_path):
    """SIGINT / SIGTERM while the GIF is written: 'kinedyn: interrupted', exit 130 / 143, no file left behind."""
    runs, deadline = {}, time.time() + 180
    for sig in (signal.SIGINT, signal.SIGTERM):  # one after the other (not two cold starts at once), overlapping
        folder = tmp_path / sig.name
        folder.mkdir()
        runs[sig] = (folder, _animate(folder))
        _wait_for_temp_file(folder, runs[sig][1], deadline)
    for sig, (folder, proc) in runs.items():
        proc.send_signal(sig)
    for sig, (folder, proc) in runs.items():
        _, err = proc.communicate(timeout=60)
        text = err.decode()
        assert proc.returncode == {signal.SIGINT: 130, signal.SIGTERM: 143}[sig], text
        assert text.strip().splitlines()[-1] == "kinedyn: interrupted", text
        assert "internal error" not in text and "Traceback" not in text, text
        assert list(folder.iterdir()) == [], list(folder.iterdir())
