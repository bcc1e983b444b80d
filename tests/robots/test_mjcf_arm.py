"""MJCF arms (robot: {mjcf: FILE}): read without MuJoCo or Pinocchio when the network file
loads (delaystab.spec.mjcf_file), refused in one located line where not supported, and
built by Pinocchio with its M(q) checked against MuJoCo's (delaystab.robots.mjcf_check)."""

import math
import textwrap

import numpy as np
import pytest

import delaystab
from delaystab.cli import main
from delaystab.errors import SpecError

from conftest import EXAMPLES

ARM = (EXAMPLES / "three_link_arm.xml").read_text()

#: a 2-joint arm in degrees, its joints' type, range and motors' ranges from default classes
DEGREES = """\
<mujoco model="two">
  <default>
    <joint type="hinge" range="-90 90"/>
    <motor ctrlrange="-10 10" gear="2"/>
    <default class="wide"><joint range="-180 120"/><motor forcerange="-4 5"/></default>
  </default>
  <worldbody>
    <body name="a" childclass="wide">
      <joint name="j1" axis="0 0 1"/>
      <inertial pos="0.1 0 0" mass="1" diaginertia="0.01 0.01 0.01"/>
      <body name="b" pos="0.2 0 0">
        <joint name="j2" class="main" axis="0 1 0" actuatorfrcrange="-3 3"/>
        <geom type="capsule" fromto="0 0 0 0.2 0 0" size="0.02" mass="0.5"/>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor joint="j1" class="wide"/>
    <motor joint="j2"/>
  </actuator>
</mujoco>
"""


def network(robot: str, dof: int = 2) -> str:
    return textwrap.dedent(f"""\
        name: mjcf arms
        dof: {dof}
        agents: [R1, R2]
        coupling:
          scheme: cross-coupled
          edges:
            - {{between: [R1, R2], weight: 1.0}}
        delay: {{tau: 0.1}}
        robot: {robot}
        controller: {{lambda: 4.0, K: 10.0, boundary_layer: 0.05}}
        simulation: {{t_end: 0.05, dt: 0.001}}
        """)


def write(folder, name, text):
    path = folder / name
    path.write_text(text)
    return path


def test_joints_limits_and_default_classes_are_read_as_mujoco_reads_them(tmp_path):
    write(tmp_path, "two.xml", DEGREES)
    body = delaystab.load(write(tmp_path, "net.yaml", network("{mjcf: two.xml}"))).setup \
        .robot.common.body
    assert body.format == "mjcf" and body.joints == ("j1", "j2")
    j1, j2 = body.limits
    assert (j1.lower, j1.upper) == pytest.approx((-math.pi, math.radians(120)))   # degrees
    assert (j2.lower, j2.upper) == pytest.approx((-math.pi / 2, math.pi / 2))
    assert j1.effort == 2 * 4 and j2.effort == 3      # gear x min(ctrl, force); actuatorfrcrange
    mujoco = pytest.importorskip("mujoco")
    from delaystab.robots import mujoco_model
    team = mujoco_model.team([body, body], 9.81, 1e-3)      # attached: degrees still read
    np.testing.assert_allclose(team.model.jnt_range, 2 * [[j1.lower, j1.upper],
                                                          [j2.lower, j2.upper]])
    assert mujoco.MjModel.from_xml_string(DEGREES).njnt == 2


@pytest.mark.parametrize("change, words", [
    (("<joint name=\"elbow\" type=\"hinge\"", "<joint name=\"elbow\" type=\"ball\""),
     "ball joint"),
    (("<body name=\"link1\" pos=\"0 0 0.1\">", "<body name=\"link1\" pos=\"0 0 0.1\"><freejoint/>"),
     "free joint"),
    (("</worldbody>", "</worldbody><tendon><fixed name='t'><joint joint='elbow' coef='1'/>"
      "</fixed></tendon>"), "tendons"),
    (("</worldbody>", "</worldbody><equality><joint joint1='elbow' joint2='shoulder_pitch'/>"
      "</equality>"), "equality constraints"),
    (("</worldbody>", "</worldbody><include file='arm.xml'/>"), "includes are not read"),
    (("<motor name=\"m3\" joint=\"elbow\" ctrlrange=\"-30 30\"/>", ""), "'elbow' has no <motor>"),
    (("<motor name=\"m3\" joint=\"elbow\"", "<position name=\"m3\" joint=\"elbow\""),
     "only <motor> actuators"),
    (("<motor name=\"m3\" joint=\"elbow\"", "<motor name=\"m3\" joint=\"shoulder_pitch\""),
     "two motors"),
    (("range=\"-2.5 2.5\"", "range=\"2.5 -2.5\""), "lower 2.5 exceeds upper"),
    (("ctrlrange=\"-30 30\"", "ctrlrange=\"-30 nan\""), "finite numbers"),
    (("</mujoco>", "</mujoco></robot>"), "not <mujoco>"),
    (("</mujoco>", "</robot>"), "not valid XML"),
])
def test_what_is_not_supported_is_one_line_naming_file_and_key(tmp_path, change, words, capsys):
    assert change[0] in ARM
    text = ARM.replace(*change)
    if words == "not <mujoco>":
        text = "<robot>" + text.split("?>")[-1]
    write(tmp_path, "arm.xml", text)
    path = write(tmp_path, "net.yaml", network("{mjcf: arm.xml}", dof=3))
    with pytest.raises(SpecError) as info:
        delaystab.load(path)
    assert info.value.key == "robot.mjcf" and words in info.value.problem, str(info.value)
    assert main(["derive", str(path)]) == 2
    lines = capsys.readouterr().err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(f"{path}: robot.mjcf: "), lines


@pytest.mark.parametrize("robot, dof, key, words", [
    ("{mjcf: arm.xml}", 2, "robot.mjcf", "3 actuated joints (shoulder_yaw, shoulder_pitch, "
     "elbow) but dof is 2: set dof: 3 or give an MJCF arm of 2 motors"),
    ("{mjcf: arm.xml, joints: [elbow]}", 3, "robot.joints", "no joints key"),
    ("{mjcf: arm.xml, locked: {elbow: 0}}", 3, "robot.locked", "no locked key"),
    ("{mjcf: arm.xml, urdf: arm.urdf}", 3, "robot.mjcf", "not both"),
    ("{mjcf: [1]}", 3, "robot.mjcf", "expected the path of an MJCF file"),
    ("{mjcf: missing.xml}", 3, "robot.mjcf", "no such file"),
])
def test_bad_mjcf_sections_are_one_line(tmp_path, robot, dof, key, words):
    write(tmp_path, "arm.xml", ARM)
    with pytest.raises(SpecError) as info:
        delaystab.load(write(tmp_path, "net.yaml", network(robot, dof)))
    assert info.value.key == key and words in info.value.problem, str(info.value)


@pytest.mark.parametrize("text, words", [
    ("<mujoco><worldbody>" + "<body>" * 5000 + "</body>" * 5000 + "</worldbody></mujoco>",
     "nest deeper than"),
    ("<mujoco><worldbody>" + "<body/>" * 1001 + "</worldbody></mujoco>", "more than 1000 bodies"),
    ('<?xml version="1.0"?><!DOCTYPE m [<!ENTITY a "aaaaaaaaaa"><!ENTITY b "&a;&a;&a;&a;&a;'
     '&a;&a;&a;&a;&a;"><!ENTITY c "&b;&b;&b;&b;&b;&b;&b;&b;&b;&b;"><!ENTITY d "&c;&c;&c;&c;'
     '&c;&c;&c;&c;&c;&c;"><!ENTITY e "&d;&d;&d;&d;&d;&d;&d;&d;&d;&d;"><!ENTITY f "&e;&e;&e;'
     '&e;&e;&e;&e;&e;&e;&e;"><!ENTITY g "&f;&f;&f;&f;&f;&f;&f;&f;&f;&f;">]><mujoco model="&g;'
     '"/>', "not valid XML"),
])
def test_a_hostile_mjcf_is_refused_quickly(tmp_path, text, words):
    write(tmp_path, "arm.xml", text)
    with pytest.raises(SpecError) as info:
        delaystab.load(write(tmp_path, "net.yaml", network("{mjcf: arm.xml}", dof=3)))
    assert words in info.value.problem, str(info.value)


def test_pinocchio_and_mujoco_read_the_example_with_one_mass_matrix(tmp_path):
    pytest.importorskip("pinocchio")
    pytest.importorskip("mujoco")
    from delaystab.robots import mjcf_check, pinocchio_model
    net = delaystab.load(EXAMPLES / "mjcf_arm_line.yaml")
    body = net.setup.robot.arm("R3").body            # with its payload
    rigid = pinocchio_model.build(body, 9.81)
    assert rigid.effort.tolist() == [60.0, 60.0, 30.0]
    assert rigid.lower.tolist() == [-2.8, -2.0, -2.5]
    import mujoco
    arm = __import__("delaystab.robots.mujoco_model", fromlist=["x"]).build(body, 9.81, 1e-3,
                                                                            ideal=True)
    d = arm.data()
    for q in mjcf_check.configurations(rigid.lower, rigid.upper):
        M = mjcf_check.mass_matrix(mujoco, arm.model, d, arm.qpos, arm.dof, q)
        np.testing.assert_allclose(M, rigid.mass_matrix(q), atol=1e-12)


def test_a_file_the_two_read_differently_is_refused_naming_the_difference(tmp_path, capsys):
    pytest.importorskip("pinocchio")
    pytest.importorskip("mujoco")
    # settotalmass rescales MuJoCo's masses; Pinocchio's parser ignores it
    write(tmp_path, "arm.xml", ARM.replace('autolimits="true"',
                                           'autolimits="true" settotalmass="12"'))
    path = write(tmp_path, "net.yaml", network("{mjcf: arm.xml}", dof=3))
    assert main(["simulate", str(path), "--quiet"]) == 2
    lines = capsys.readouterr().err.strip().splitlines()
    assert len(lines) == 1 and "Pinocchio and MuJoCo read different" in lines[0]
    assert "differs by" in lines[0] and "at q = [" in lines[0], lines


def test_the_mujoco_engine_runs_the_mjcf_itself_and_matches_pinocchio(tmp_path):
    pytest.importorskip("pinocchio")
    pytest.importorskip("mujoco")
    from delaystab import simulate
    net = delaystab.load(EXAMPLES / "mjcf_arm_line.yaml")
    ref = simulate(net, t_end=0.3)
    ideal = simulate(net, t_end=0.3, engine="mujoco", ideal=True)
    assert ideal.dynamics == "mujoco (ideal)"
    assert np.abs(ideal.q - ref.q).max() < 1e-4


def test_without_mujoco_an_mjcf_arm_is_refused_in_one_line(monkeypatch, capsys):
    pytest.importorskip("pinocchio")
    import sys
    monkeypatch.setitem(sys.modules, "mujoco", None)
    assert main(["simulate", str(EXAMPLES / "mjcf_arm_line.yaml"), "--quiet"]) == 2
    lines = capsys.readouterr().err.strip().splitlines()
    assert len(lines) == 1 and "robot.mjcf: an MJCF arm needs the mujoco extra too" in lines[0]
