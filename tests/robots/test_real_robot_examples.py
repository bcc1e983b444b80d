"""The real-robot examples (URDF arms): validate's measured rates agree with the exact and
whole-loop predictions on every one (cross-check (c); the slow test), and the report's
section of both physics engines."""

import dataclasses
import os
import re

import pytest

pin = pytest.importorskip("pinocchio")

import delaystab  # noqa: E402
from delaystab.model.rigid_body import ROBOT_MODELS  # noqa: E402
from delaystab.spec.robot_section import robots_folder  # noqa: E402

from conftest import EXAMPLES  # noqa: E402

#: every example whose arms are URDF arms (found, not listed: a new one is checked too)
REAL = sorted(p.name for p in EXAMPLES.glob("*.yaml")
              if re.search(r"^robot:\n  (urdf:|mjcf:|model: (%s)\b)" % "|".join(ROBOT_MODELS),
                           p.read_text(), flags=re.M))


def test_the_real_robot_examples_are_found():
    assert {"ur5_ring.yaml", "panda_pinned.yaml", "ur5_payload_team.yaml",
            "mjcf_arm_line.yaml"} <= set(REAL)


@pytest.mark.skipif(not os.environ.get("DELAYSTAB_SLOW_TESTS"),
                    reason="validate on each real-robot example: exact, certify and three "
                    "full-loop runs of up to 136 s each, 20-40 s apiece (DELAYSTAB_SLOW_TESTS=1)")
@pytest.mark.skipif(robots_folder() is None, reason="example-robot-data is not installed")
@pytest.mark.parametrize("name", REAL)
def test_validate_agrees_on_every_real_robot_example(name):
    from delaystab.validation.agreement import validate
    v = validate(str(EXAMPLES / name))
    assert v.premise_broken is None
    assert v.checks and all(c.agrees for c in v.checks), v.to_text()
    assert v.ok


def short(net, t_end):
    setup = net.setup
    return dataclasses.replace(net, setup=dataclasses.replace(
        setup, simulation=dataclasses.replace(setup.simulation, t_end=t_end)))


@pytest.mark.skipif(robots_folder() is None, reason="example-robot-data is not installed")
def test_the_report_shows_both_engines():
    pytest.importorskip("mujoco")
    from delaystab.reporting.content import _engines
    net = short(delaystab.load(EXAMPLES / "ur5_payload_team.yaml"), 1.0)
    out = _engines(net, False, None)
    assert [r["engine"] for r in out["rows"]] == ["pinocchio", "mujoco"]
    assert all(r["premise"] is None and r["events"] == 0 for r in out["rows"])
    assert 0.0 < out["difference"] <= 1e-3             # [rad] first-order hold, 1 s, dt 1 ms
    assert _engines(net, True, None)["reason"].startswith("--quick")


def test_link_table_arms_have_no_engines_section():
    from delaystab.reporting.content import _engines
    assert _engines(delaystab.load(EXAMPLES / "paper_three_arms.yaml"), False, None) is None
