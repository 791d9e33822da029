"""Hostile files (issue 12): no code runs, nothing is read outside its folder, nothing hangs, every failure is named.

Every case runs in a child process with a memory limit and a time limit
(:mod:`hostile`). A case passes when kinedyn either loads the file or raises
a :class:`kinedyn.errors.KinedynError` whose message names the file (and the
joint, link or field where there is one) — never another exception.
"""

import os
import textwrap

import pytest
from hostile import Sandbox

import kinedyn as kd

ROBOT = kd.load("planar2r").to_yaml  # written once per test below (a valid two-joint robot file)


@pytest.fixture(scope="module")
def box():
    """The limited child process of this module."""
    sandbox = Sandbox()
    yield sandbox
    sandbox.close()


def robot_text(tmp_path) -> str:
    return ROBOT(tmp_path / "base.yaml").read_text()


def write(tmp_path, name, text):
    path = tmp_path / name
    path.write_bytes(text if isinstance(text, bytes) else text.encode())
    return str(path)


def named(result, *parts):
    """Assert ``result`` is a named kinedyn error whose message holds every one of ``parts``."""
    assert result[0] == "error", f"expected an error, got {result}"
    assert result[3], f"not a KinedynError: {result[1]}: {result[2]}"
    for part in parts:
        assert part in result[2], f"{part!r} not in {result[2]!r}"
    return result[2]


# -- xacro: code only with the opt-in --------------------------------------------------------------
ESCAPE = """<robot name="evil" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:property name="d" value="${python.vars(python.type(xacro.load_yaml))['__globals__']}"/>
  <xacro:property name="g" value="${python.vars(python.type(d))['__get__'](d, xacro.load_yaml)}"/>
  <xacro:property name="r" value="${g['os'].system(BODY)}"/>
  <link name="base${r}"/> <link name="l1"/>
  <joint name="j1" type="revolute"><parent link="base0"/><child link="l1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
</robot>
"""


def escape(tmp_path, name="evil.xacro", command="touch PWNED"):
    """A .xacro file that escapes xacro's sandbox to os.system(command), run in the file's folder."""
    body = f"'cd ' + g['os'].path.dirname(xacro.abs_filename('x')) + '; {command}'"
    return write(tmp_path, name, ESCAPE.replace("BODY", body))


def test_the_sandbox_escape_does_not_run_without_the_opt_in(box, tmp_path):
    """kd.load of a .xacro that escapes xacro's sandbox is refused, and its command never runs."""
    path = escape(tmp_path)
    named(box.outcome("kinedyn:load", path), "evil.xacro", "allow_xacro=True")
    code, out, err = box.cli(["info", path])
    assert code == 2 and "--allow-xacro" in err and out == ""
    assert not (tmp_path / "PWNED").exists()


def test_a_yaml_file_naming_a_xacro_never_expands_it(box, tmp_path):
    """A scenario or mechanism naming a .xacro robot is refused, even with --allow-xacro, and nothing runs."""
    escape(tmp_path)
    scenario = write(tmp_path, "s.yaml", textwrap.dedent("""\
        kinedyn_scenario: 1
        robot: evil.xacro
        positions: [{xyz: [1, 0, 0]}, {xyz: [0, 1, 0]}]
        segments: [{motion: joint}]
        """))
    mech = write(tmp_path, "m.yaml", "kind: parallel\nlegs: [{robot: evil.xacro}]\n")
    named(box.outcome("kinedyn.trajectory.scenario:read_scenario", scenario), "s.yaml", "never expanded")
    named(box.outcome("kinedyn:load_mechanism", mech), "m.yaml", "leg 1", "never expanded")
    code, _, err = box.cli(["check", scenario, "--allow-xacro"])
    assert code == 2 and "never expanded" in err
    assert not (tmp_path / "PWNED").exists()


def test_with_the_opt_in_the_documented_restrictions_hold(box, tmp_path):
    """With allow_xacro: no $(env), no include or load_yaml outside the folder, no $(find), 9**9**9 stopped."""
    inside = tmp_path / "robot"
    inside.mkdir()
    secret = write(tmp_path, "secret.yaml", "token: hunter2\n")
    head = '<robot name="r" xmlns:xacro="http://www.ros.org/wiki/xacro">'
    cases = {
        "env.xacro": (f'{head}<link name="$(env HOME)"/></robot>', "$(env ...) is disabled"),
        "optenv.xacro": (f'{head}<link name="$(optenv HOME x)"/></robot>', "$(optenv ...) is disabled"),
        "find.xacro": (f'{head}<link name="$(find kinedyn)"/></robot>', "$(find ...) is disabled"),
        "include.xacro": (f'{head}<xacro:include filename="{secret}"/></robot>', "outside the folder"),
        "dotdot.xacro": (f'{head}<xacro:include filename="../secret.yaml"/></robot>', "outside the folder"),
        "yaml.xacro": (f"{head}<xacro:property name=\"y\" value=\"${{xacro.load_yaml('../secret.yaml')}}\"/>"
                       '<link name="${y}"/></robot>', "outside the folder"),
        "power.xacro": (f'{head}<link name="${{9**9**9}}"/></robot>', "xacro"),
    }
    for name, (text, message) in cases.items():
        path = write(inside, name, text)
        msg = named(box.outcome("hostile:load_with_xacro", path, 2, timeout=60), name, message)
        assert "hunter2" not in msg


def test_escaped_code_with_the_opt_in_gets_no_environment(box, tmp_path):
    """Code that escapes xacro (opt-in) runs, as documented, but in a child without the caller's environment."""
    path = escape(tmp_path, "leak.xacro", "env > ENVIRONMENT")
    result = box.outcome("hostile:load_with_xacro", path, 10, {"KINEDYN_TEST_SECRET": "s3cret"}, timeout=60)
    assert result[0] == "ok", result
    leaked = (tmp_path / "ENVIRONMENT").read_text()
    assert "PATH=" in leaked and "s3cret" not in leaked


# -- what is read: regular files, within the size cap, UTF-8 ------------------------------------------
@pytest.mark.parametrize("loader, suffix", [("kinedyn:load", ".yaml"), ("kinedyn:load", ".urdf"),
                                            ("kinedyn:load_mechanism", ".yaml"),
                                            ("kinedyn.trajectory.scenario:read_scenario", ".yaml")])
def test_devices_fifos_and_folders_are_refused_at_once(box, tmp_path, loader, suffix):
    """A symlink to /dev/zero, a FIFO and a folder are refused (no read until MemoryError, no block)."""
    zero, fifo, folder = (tmp_path / f"zero{suffix}", tmp_path / f"fifo{suffix}", tmp_path / f"dir{suffix}")
    zero.symlink_to("/dev/zero")
    os.mkfifo(fifo)
    folder.mkdir()
    named(box.outcome(loader, str(zero), timeout=20), "a device, not a regular file")
    named(box.outcome(loader, str(fifo), timeout=20), "a FIFO, not a regular file")
    named(box.outcome(loader, str(folder), timeout=20), "dir")


def test_files_over_the_size_cap_are_refused_before_reading(box, tmp_path):
    """A 50 MB robot file (sparse) is refused from its size, within the documented cap."""
    big = tmp_path / "big.yaml"
    with open(big, "wb") as fh:
        fh.truncate(50 * 2**20)
    named(box.outcome("kinedyn:load", str(big), timeout=20), "big.yaml", "over the limit of 1048576 bytes")
    urdf = tmp_path / "big.urdf"
    with open(urdf, "wb") as fh:
        fh.truncate(50 * 2**20)
    named(box.outcome("kinedyn:load", str(urdf), timeout=20), "big.urdf", "over the limit of 8388608 bytes")


@pytest.mark.parametrize("loader, name", [("kinedyn:load", "r.yaml"), ("kinedyn:load", "r.urdf"),
                                          ("kinedyn:load_mechanism", "m.yaml"),
                                          ("kinedyn.trajectory.scenario:read_scenario", "s.yaml")])
def test_non_utf8_files_are_named_errors(box, tmp_path, loader, name):
    """Bytes that are not UTF-8 are a named error (not UnicodeDecodeError)."""
    text = b"kind: parallel\nname: \xff\xfe\n" if name.endswith("yaml") else b'<robot name="\xff"><link/></robot>'
    named(box.outcome(loader, write(tmp_path, name, text)), name)


def test_none_nul_and_odd_paths_are_named_errors(box):
    """None, a NUL byte, an int or an empty string as a path is a named error everywhere."""
    for loader in ("kinedyn:load", "kinedyn:load_mechanism", "kinedyn.trajectory.scenario:read_scenario",
                   "kinedyn.model.urdf:read", "kinedyn.parallel.mechanism_file:read"):
        for path in (None, "robot\x00.yaml", 42, ""):
            result = box.outcome(loader, path)
            assert result[0] == "error" and result[3], (loader, path, result)


# -- YAML: alias bombs, deep nesting, duplicate keys, types -------------------------------------------
def bomb(levels=9, width=9) -> str:
    lines = ['a0: &a0 ["laugh"]']
    for k in range(1, levels):
        lines.append(f"a{k}: &a{k} [" + ", ".join([f"*a{k - 1}"] * width) + "]")
    return "\n".join(lines)


@pytest.mark.parametrize("field", ["description", "name"])
def test_alias_bombs_fail_fast_in_every_kind_of_file(box, tmp_path, field):
    """9 anchors x 9 in a description or name: robot, mechanism and scenario files fail at once, named."""
    text = bomb().replace("a0: &a0", "x0: &a0").replace("\na", "\nx") + f"\n{field}: *a8\n"
    for loader, name in (("kinedyn:load", "r.yaml"), ("kinedyn:load_mechanism", "m.yaml"),
                         ("kinedyn.trajectory.scenario:read_scenario", "s.yaml")):
        named(box.outcome(loader, write(tmp_path, name, text), timeout=20), name, "alias bomb")


def test_a_reused_anchor_still_works(box, tmp_path):
    """An anchor reused a few times (a real use of aliases) loads."""
    text = robot_text(tmp_path).replace("  link:\n    name: upper", "  link: &upper\n    name: upper", 1)
    assert box.outcome("kinedyn:load", write(tmp_path, "ok.yaml", text))[0] == "ok"


def test_deep_nesting_and_duplicate_keys_are_named_errors(box, tmp_path):
    """100 000 nested lists (RecursionError before) and a key given twice are YAML errors naming the line."""
    named(box.outcome("kinedyn:load", write(tmp_path, "deep.yaml", "joints: " + "[" * 100_000 + "]" * 100_000)),
          "deep.yaml", "nesting deeper than 64")
    text = robot_text(tmp_path) + "name: again\n"
    named(box.outcome("kinedyn:load", write(tmp_path, "dup.yaml", text)), "dup.yaml", "duplicate key 'name'")
    scenario = "kinedyn_scenario: 1\nrobot: ur5\nrobot: puma560\npositions: []\nsegments: []\n"
    named(box.outcome("kinedyn.trajectory.scenario:read_scenario", write(tmp_path, "s.yaml", scenario)),
          "s.yaml", "duplicate key 'robot'")
    named(box.outcome("kinedyn:load_mechanism", write(tmp_path, "m.yaml", "kind: parallel\nkind: parallel\n")),
          "m.yaml", "duplicate key 'kind'")


def test_python_tags_are_refused(box, tmp_path):
    """!!python/object/apply (code in YAML) is refused by the safe loader, and does not run."""
    text = f"!!python/object/apply:os.system ['touch {tmp_path}/PWNED']\n"
    for loader in ("kinedyn:load", "kinedyn:load_mechanism", "kinedyn.trajectory.scenario:read_scenario"):
        named(box.outcome(loader, write(tmp_path, "tag.yaml", text)), "tag.yaml", "not valid YAML")
    assert not (tmp_path / "PWNED").exists()


@pytest.mark.parametrize("change, parts", [
    (("name: planar2r", "name: [1, 2]"), ["name: expected text, got [1, 2]"]),
    (("kinedyn: 1", "kinedyn: true"), ["kinedyn: expected format version 1, got True"]),
    (("a: 1.0", "a: .nan"), ["joint 1 (shoulder)", "a: expected a finite number"]),
    (("a: 1.0", "a: 1e308"), ["joint 1 (shoulder)", "a: 1e+308 m is beyond the bound"]),
    (("a: 1.0", "a: 1" + "0" * 400), ["joint 1 (shoulder)", "is too large a number"]),
    (("mass: 1.0", "mass: 1e300"), ["joint 1 (shoulder)", "link.mass", "beyond the bound"]),
    (("gravity: [0.0, -9.81, 0.0]", "gravity: [0, 0, 1e308]"), ["gravity: 1e+308 m/s²"]),
    (("qlim: [-3.141592653589793, 3.141592653589793]", "qlim: [.inf, .inf]"), ["joint 1 (shoulder)", "qlim"]),
    (("name: shoulder", "name: {a: 1}"), ["joint 1: name: expected text"]),
    (("joints:", "1: 2\njoints:"), ["mapping keys must be text"]),
])
def test_type_confusion_and_absurd_numbers_name_file_joint_and_field(box, tmp_path, change, parts):
    """name: [1,2], kinedyn: true, NaN, 1e308, a 400-digit integer, qlim [inf, inf]: named errors, file and joint."""
    text = robot_text(tmp_path)
    assert change[0] in text
    named(box.outcome("kinedyn:load", write(tmp_path, "bad.yaml", text.replace(change[0], change[1], 1))),
          "bad.yaml", *parts)


def test_too_many_joints_are_refused(box, tmp_path):
    """A robot file of 5000 joints is refused by the joint cap before anything is built."""
    named(box.outcome("kinedyn:load", write(tmp_path, "many.yaml", "joints: [" + "{}, " * 5000 + "]\n")),
          "many.yaml", "5000 joints, over the limit of 4096")


def test_mechanism_and_scenario_errors_name_file_leg_and_field(box, tmp_path):
    """Mechanism and scenario fields: the file, the leg or position, and the field are named."""
    mech = "kind: parallel\nlegs: [{name: [1], robot: planar2r}]\n"
    named(box.outcome("kinedyn:load_mechanism", write(tmp_path, "m.yaml", mech)), "m.yaml", "legs[0].name")
    mech = "kind: parallel\nkinedyn: true\nlegs: [{robot: planar2r}]\n"
    named(box.outcome("kinedyn:load_mechanism", write(tmp_path, "m2.yaml", mech)), "m2.yaml", "kinedyn")
    scen = ("kinedyn_scenario: 1\nrobot: ur5\npositions: [{name: [1], xyz: [0.3, 0, 0.3]}, {xyz: [0.3, 0.1, 0.3]}]\n"
            "segments: [{motion: joint}]\n")
    named(box.outcome("kinedyn.trajectory.scenario:read_scenario", write(tmp_path, "s.yaml", scen)),
          "s.yaml", "positions[0].name")
    scen = scen.replace("name: [1], ", "").replace("0.3, 0, 0.3", "0.3, .nan, 0.3")
    named(box.outcome("kinedyn.trajectory.scenario:read_scenario", write(tmp_path, "s2.yaml", scen)),
          "s2.yaml", "positions[0].xyz[1]")


# -- URDF --------------------------------------------------------------------------------------------
URDF = """<robot name="arm"><link name="base"/>
  <link name="upper"><inertial><origin xyz="0 0 0.1"/><mass value="1"/>
    <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial>
    <visual><geometry><mesh filename="MESH"/></geometry></visual></link>
  <joint name="shoulder" type="revolute"><parent link="base"/><child link="upper"/>
    <origin xyz="0 0 0.5"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" velocity="2" effort="30"/></joint>
</robot>"""


@pytest.mark.parametrize("typo, message", [
    (("<origin xyz=\"0 0 0.5\"/>", "<orgin xyz=\"0 0 0.5\"/>"), "unknown element <orgin> (did you mean origin?)"),
    (("lower=", "lowr="), "unknown attribute 'lowr' (did you mean lower?)"),
    (("<limit ", "<limits "), "unknown element <limits> (did you mean limit?)"),
    (("<mass value", "<mas value"), "link 'upper': <inertial> has an unknown element <mas>"),
    (("0 0 0.5", "0 0 1" + "0" * 400), "<origin xyz>: expected 3 finite numbers"),
    (("0 0 0.5", "0 0 1e300"), "beyond the bound"),
])
def test_urdf_typos_are_errors_not_defaults(box, tmp_path, typo, message):
    """<orgin>, lowr=, <limits>, <mas>, huge numbers: errors naming the joint or link, not silent defaults."""
    text = URDF.replace("MESH", "package://nowhere/mesh.stl").replace(*typo, 1)
    named(box.outcome("kinedyn:load", write(tmp_path, "typo.urdf", text)), "typo.urdf", message)


def test_meshes_are_never_opened(box, tmp_path):
    """A mesh named /dev/zero, a FIFO or a package:// path is never opened: the URDF loads at once."""
    fifo = tmp_path / "mesh.stl"
    os.mkfifo(fifo)
    for mesh in ("/dev/zero", str(fifo), "package://nowhere/mesh.stl", "$(find nowhere)/mesh.stl"):
        result = box.outcome("kinedyn:load", write(tmp_path, "mesh.urdf", URDF.replace("MESH", mesh)), timeout=20)
        assert result[0] == "ok", (mesh, result)


def test_external_entities_dtds_entity_bombs_and_deep_xml_are_refused(box, tmp_path):
    """External entities are not resolved (nor fetched), entity bombs and 10 000 nested elements are refused."""
    secret = write(tmp_path, "secret.txt", "hunter2")
    body = URDF.replace("MESH", "m.stl")
    external = f'<?xml version="1.0"?><!DOCTYPE robot [<!ENTITY x SYSTEM "file://{secret}">]>' + \
        body.replace('name="arm"', 'name="&x;"', 1)
    result = box.outcome("kinedyn:load", write(tmp_path, "ext.urdf", external))
    assert "hunter2" not in str(result) and (result[0] == "ok" or result[3]), result
    remote = '<?xml version="1.0"?><!DOCTYPE robot SYSTEM "http://192.0.2.1/robot.dtd">' + body
    result = box.outcome("kinedyn:load", write(tmp_path, "dtd.urdf", remote), timeout=20)
    assert result[0] == "ok" or result[3], result
    lol = "".join(f'<!ENTITY l{k} "' + f"&l{k - 1};" * 10 + '">' for k in range(1, 10))
    bomb_xml = f'<?xml version="1.0"?><!DOCTYPE robot [<!ENTITY l0 "lol">{lol}]>' + \
        body.replace('name="arm"', 'name="&l9;"', 1)
    named(box.outcome("kinedyn:load", write(tmp_path, "bomb.urdf", bomb_xml), timeout=20), "bomb.urdf")
    deep = body.replace("</robot>", "<x>" * 10_000 + "</x>" * 10_000 + "</robot>")
    named(box.outcome("kinedyn:load", write(tmp_path, "deep.urdf", deep), timeout=20), "deep.urdf")
