"""An MJCF file's joints and actuators, read with the standard library (no MuJoCo, no
Pinocchio): what loading a network file checks of a ``robot: {mjcf: ...}`` arm.

MJCF is MuJoCo's XML format (https://mujoco.readthedocs.io/en/stable/XMLreference.html):
``<mujoco>`` holds ``<worldbody>``, whose nested ``<body>`` elements carry ``<joint>``s
(``type`` hinge [rad] or slide [m]; ``range`` in degrees unless ``<compiler
angle="radian">``; limited when it has a range unless ``limited="false"``, MuJoCo's
``autolimits``), and ``<actuator>`` whose ``<motor joint=... gear ctrlrange forcerange>``
elements drive them. Attributes a ``<default>`` class gives (``class``, a body's
``childclass``, nested classes) are resolved as MuJoCo resolves them.

What is simulated: a tree of hinge and slide joints, each driven by exactly one ``<motor>``
(the controller commands joint torques). Refused, each in one line: a free or ball joint,
a joint without a motor or with two, another kind of actuator (position, velocity,
general: their force depends on the state), ``<tendon>``, ``<equality>`` and ``<contact>``
(constraints and couplings Pinocchio ignores), ``<include>`` (one self-contained file is
read: no include loops), composites and flexes. A joint's effort limit [N m or N] is
|gear| times the smaller of the motor's control and force ranges' magnitudes (the smaller
side of an asymmetric range), and its ``actuatorfrcrange`` where given; no limit: inf. MJCF
has no velocity limit (inf).

The file comes from a stranger: its size is bounded (`delaystab.limits.MAX_FILE_BYTES`),
its bodies nest at most `MAX_DEPTH` deep and number at most `MAX_BODIES` (read without
recursion, before anything walks the tree), expat refuses entity bombs, and every problem is
one `SpecError` naming the file.
"""

from __future__ import annotations

import io
import math
import xml.etree.ElementTree as ET
from pathlib import Path

from .. import limits
from ..errors import SpecError
from ..model.rigid_body import JointLimit
from .urdf_file import UrdfJoints

#: the deepest body nesting and the most bodies read (a 7-joint arm needs 8 and 10)
MAX_DEPTH = 64
MAX_BODIES = 1000
#: elements refused anywhere in the file, and why
REFUSED = {
    "include": "includes are not read: give one self-contained MJCF file",
    "tendon": "tendons couple the joints, and Pinocchio ignores them",
    "equality": "equality constraints couple the joints, and Pinocchio ignores them",
    "contact": "explicit contact pairs are not simulated (the arms touch nothing)",
    "freejoint": "a free joint (a floating base) is not simulated",
    "composite": "composites are not supported",
    "flexcomp": "flexes are not supported",
    "deformable": "flexes are not supported",
    "replicate": "replicate is not supported: write the bodies out",
    "frame": "frames are not supported: give each body its pos/quat",
}
ACTUATORS = ("motor", "general", "position", "velocity", "intvelocity", "damper",
             "cylinder", "muscle", "adhesion", "plugin")


def read(path, *, file: str | None = None, key: str | None = None,
         line: int | None = None) -> UrdfJoints:
    """The actuated joints of the MJCF at ``path`` in MuJoCo's (and Pinocchio's) order, depth
    first in file order, with their limits; every problem raises a `SpecError` located at
    ``file``'s ``key`` (``line``), naming ``path``."""
    path = Path(path)

    def fail(problem):
        raise SpecError(f"MJCF {path}: {problem}", file=file, key=key, line=line)
    try:
        if path.is_dir():
            fail("is a directory, not an MJCF file")
        if path.stat().st_size > limits.MAX_FILE_BYTES:
            fail(limits.over("MAX_FILE_BYTES", f"larger than {limits.MAX_FILE_BYTES} bytes"))
        data = path.read_bytes()
    except FileNotFoundError:
        fail("no such file")
    except OSError as err:
        fail(f"cannot read: {err.strerror}")
    root = _parse(data, fail)
    if root.tag != "mujoco":
        fail(f"the root element is <{root.tag}>, not <mujoco>")
    for el in root.iter():
        if el.tag in REFUSED:
            fail(f"<{el.tag}>: {REFUSED[el.tag]}")
    degrees = all(c.get("angle", "degree") != "radian" for c in root.iter("compiler"))
    autolimits = all(c.get("autolimits", "true") != "false" for c in root.iter("compiler"))
    classes = _defaults(root)
    world = root.findall("worldbody")
    if len(world) != 1:
        fail(f"expected one <worldbody>, found {len(world)}")
    joints = []
    stack = [(world[0], "main")]
    while stack:                        # depth first, children in file order
        el, inherited = stack.pop()
        if el.tag == "body":
            inherited = el.get("childclass", inherited)
        for child in reversed(list(el)):
            if child.tag == "body":
                stack.append((child, inherited))
        if el.tag != "body":
            continue
        for j in el.findall("joint"):
            attrs = _resolved(classes, j.get("class", inherited), "joint", j, fail)
            joints.append(_joint(attrs, degrees, autolimits, len(joints), fail))
    motors = _motors(root, classes, fail)
    names = [j["name"] for j in joints]
    for name in motors:
        if name not in names:
            fail(f"a motor drives joint {name!r}, which the file does not have")
    out = []
    for j in joints:
        if j["name"] not in motors:
            fail(f"joint {j['name']!r} has no <motor>: every joint of an MJCF arm is actuated "
                 "(remove the joint, or add its motor)")
        effort = min(motors[j["name"]], j["force"])
        out.append(JointLimit(j["name"], "revolute" if j["type"] == "hinge" else "prismatic",
                              j["lower"], j["upper"], math.inf, effort))
    return UrdfJoints(root.get("model") or path.stem, tuple(out))


def _parse(data: bytes, fail):
    """The root element; nesting and body count checked while parsing (no recursion)."""
    depth = bodies = 0
    root = None
    try:
        for event, el in ET.iterparse(io.BytesIO(data), events=("start", "end")):
            if root is None:
                root = el
            if event == "start":
                depth += 1
                if el.tag == "body":
                    bodies += 1
                if depth > MAX_DEPTH + 2:
                    fail(f"elements nest deeper than {MAX_DEPTH + 2}")
                if bodies > MAX_BODIES:
                    fail(f"more than {MAX_BODIES} bodies")
            else:
                depth -= 1
    except SpecError:
        raise
    except ET.ParseError as err:
        fail(f"not valid XML ({err})")
    except (ValueError, RecursionError) as err:
        fail(f"not valid XML ({type(err).__name__})")
    if root is None:
        fail("empty file")
    return root


def _defaults(root) -> dict:
    """{class: {element tag: {attribute: value}}}: each ``<default>`` class with what its
    ancestors give (the top one is ``main``)."""
    out = {}
    stack = [(el, {}) for el in root.findall("default")]
    while stack:
        el, parent = stack.pop()
        own = {tag: dict(attrs) for tag, attrs in parent.items()}
        for child in el:
            if child.tag != "default":
                own.setdefault(child.tag, {}).update(child.attrib)
        out[el.get("class", "main")] = own
        stack.extend((child, own) for child in el.findall("default"))
    return out


def _resolved(classes, name, tag, el, fail) -> dict:
    if name not in classes and name != "main":
        fail(f"<{tag} name={el.get('name')!r}>: unknown default class {name!r}")
    attrs = dict(classes.get(name, {}).get(tag, {}))
    attrs.update(el.attrib)
    return attrs


def _numbers(text, count, what, fail) -> list[float]:
    try:
        values = [float(v) for v in text.split()]
    except ValueError:
        fail(f"{what} {text!r} is not {count} numbers")
    if len(values) != count or not all(math.isfinite(v) for v in values):
        fail(f"{what} {text!r} is not {count} finite numbers")
    return values


def _joint(attrs, degrees, autolimits, k, fail) -> dict:
    """One joint: name, type, position range [rad or m], actuator force limit."""
    name = attrs.get("name")
    if not name:
        fail(f"joint {k + 1} has no name (the network file names joints)")
    kind = attrs.get("type", "hinge")
    if kind in ("free", "ball"):
        fail(f"joint {name!r} is a {kind} joint: only hinge and slide joints are simulated")
    if kind not in ("hinge", "slide"):
        fail(f"joint {name!r} has type {kind!r} (expected hinge or slide)")
    lower, upper = -math.inf, math.inf
    limited = attrs.get("limited", "auto")
    if "range" in attrs and (limited == "true" or (limited == "auto" and autolimits)):
        lower, upper = _numbers(attrs["range"], 2, f"joint {name!r}: range", fail)
        if lower > upper:
            fail(f"joint {name!r}: range lower {lower:g} exceeds upper {upper:g}")
        if kind == "hinge" and degrees:
            lower, upper = math.radians(lower), math.radians(upper)
    force = math.inf
    if "actuatorfrcrange" in attrs and attrs.get("actuatorfrclimited", "auto") != "false":
        lo, hi = _numbers(attrs["actuatorfrcrange"], 2, f"joint {name!r}: actuatorfrcrange",
                          fail)
        force = min(abs(lo), abs(hi))
    return {"name": name, "type": kind, "lower": lower, "upper": upper, "force": force}


def _motors(root, classes, fail) -> dict:
    """{joint: effort limit [N m or N]} of the ``<motor>`` actuators (one per joint)."""
    out = {}
    for section in root.findall("actuator"):
        for el in section:
            if el.tag not in ACTUATORS:
                continue
            label = el.get("name") or el.get("joint") or "?"
            if el.tag != "motor":
                fail(f"actuator {label!r} is a <{el.tag}>: only <motor> actuators are "
                     "simulated (the controller commands torques)")
            attrs = _resolved(classes, el.get("class", "main"), "motor", el, fail)
            joint = attrs.get("joint")
            if not joint:
                fail(f"motor {label!r} drives no joint (tendons, sites and bodies are not "
                     "simulated)")
            if joint in out:
                fail(f"joint {joint!r} has two motors (one per joint)")
            text = attrs.get("gear", "1")
            gear = abs(_numbers(text, len(text.split()) or 1, f"motor {label!r}: gear",
                                fail)[0])
            if gear == 0:
                fail(f"motor {label!r} has gear 0: it cannot move its joint")
            bound = math.inf
            for what in ("ctrl", "force"):
                text = attrs.get(f"{what}range")
                if text is not None and attrs.get(f"{what}limited", "auto") != "false":
                    lo, hi = _numbers(text, 2, f"motor {label!r}: {what}range", fail)
                    if lo > hi:
                        fail(f"motor {label!r}: {what}range lower {lo:g} exceeds upper {hi:g}")
                    bound = min(bound, abs(lo), abs(hi))
            out[joint] = gear * bound
    return out
