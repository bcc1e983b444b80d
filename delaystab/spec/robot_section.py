"""The ``robot`` section of a network file -> `delaystab.model.setup.Robot`.

Two kinds of arm, one kind per file (an override may change the arm's values, not its kind)::

    robot:                                  # a planar arm from a link table (symbolic.arm)
      model: planar-rods                    # or planar-point-masses
      gravity: 9.81                         # [m/s^2], along -y
      links: [{mass: 8.0, length: 0.4}, ...]      # [kg], [m]; one per joint (dof)
      overrides: {R3: {links: [...]}}       # optional, per agent

    robot:                                  # a URDF arm, dynamics by Pinocchio
      urdf: arm.urdf                        # relative to the network file; or model: ur5
      joints: [j1, j2, ...]                 # the actuated joints (default: every movable one)
      locked: {j7: 0.3}                     # [rad or m] the other movable joints' positions
                                            #   (default: the URDF's neutral position)
      payload: {mass: 2.0, com: [0, 0, 0.05]}     # [kg], [m] in the last joint's frame
      saturate: true                        # clip torques at the URDF's effort limits
      gravity: 9.81                         # [m/s^2], along -z
      reaching: {mass_error: 0.2, measurement: 0.2}   # the reaching estimate's model
                                            #   error (delaystab.robots.reaching)
      overrides: {R4: {payload: {mass: 2.0}}}

    robot:                                  # an MJCF arm (MuJoCo's XML), dynamics by Pinocchio
      mjcf: arm.xml                         # relative to the network file; every joint has
                                            #   a <motor> (no joints/locked keys)
      payload: ..., saturate: ..., gravity: ..., overrides: ...   # as for a URDF arm

``model`` names a toy arm (`delaystab.model.setup.MODELS`) or a robot that example-robot-data
ships (`delaystab.model.rigid_body.ROBOT_MODELS`: ur3, ur5, ur10, panda, xarm7, z1,
double_pendulum). The URDF is read here with the standard library (`delaystab.spec.urdf_file`:
the actuated joints, their order and limits), so a missing or invalid file, an unknown joint
or a robot whose actuated joints do not number the network's dof is one located line when the
file is loaded, without importing Pinocchio. An example-robot-data model whose data is not
installed is checked when it is simulated (which needs the robots extra anyway).
"""

from __future__ import annotations

import dataclasses
from importlib import metadata
from pathlib import Path

from ..model.rigid_body import ROBOT_MODELS, Payload, ReachingBox, RigidBody
from ..model.setup import MODELS, Arm, Link, Robot
from . import mjcf_file, urdf_file
from .reader import show

#: the keys of a link-table arm and of a URDF arm (besides ``overrides``)
TOY_KEYS = ("model", "gravity", "links")
URDF_KEYS = ("urdf", "mjcf", "model", "gravity", "joints", "locked", "payload", "saturate",
             "reaching")
#: the keys of ``robot.reaching`` (`delaystab.model.rigid_body.ReachingBox`)
REACHING_KEYS = ("mass_error", "measurement", "velocity", "acceleration", "eta", "samples")
#: the largest Sobol sample of the reaching estimate
MAX_SAMPLES = 2 ** 20
#: the description files a rigid arm may be given by
FILES = ("urdf", "mjcf")
#: where example-robot-data's wheel puts its robots, under its distribution's files
ROBOTS_FOLDER = "cmeel.prefix/share/example-robot-data/robots"


def robots_folder() -> Path | None:
    """example-robot-data's ``robots/`` folder, or None when the package is not installed
    (found from its distribution's metadata: nothing is imported)."""
    try:
        dist = metadata.distribution("example-robot-data")
    except metadata.PackageNotFoundError:
        return None
    folder = Path(dist.locate_file(ROBOTS_FOLDER))
    return folder if folder.is_dir() else None


def model_names() -> str:
    """Every accepted ``robot.model``, for messages and help texts."""
    return ", ".join(MODELS + tuple(ROBOT_MODELS))


def read(v, section) -> Robot:
    """The ``robot`` section, read with ``v`` (`delaystab.spec.simulation._Values`)."""
    r = v.r
    section = r.mapping(section, "robot", v.line("robot"))
    if "model" in section:
        _model(v, section, "robot")             # an unknown model first, with the names
    rigid = any(k in section for k in FILES) or section.get("model") in ROBOT_MODELS
    r.keys(section, "robot", (URDF_KEYS if rigid else TOY_KEYS) + ("overrides",),
           required=() if rigid else ("links",))
    common = _rigid(v, section, "robot", None) if rigid else _toy(v, section, "robot", None)
    overrides = {}
    if section.get("overrides") is not None:
        over = r.mapping(section["overrides"], "robot.overrides", section.line_of("overrides"))
        for a, item in over.items():
            key = f"robot.overrides.{a}"
            agent = v.agent(a, key, over.line_of(a))
            item = r.mapping(item, key, over.line_of(a))
            r.keys(item, key, URDF_KEYS if rigid else TOY_KEYS)
            overrides[agent] = (_rigid(v, item, key, common) if rigid
                                else _toy(v, item, key, common))
    return Robot(common.links, common.model, common.gravity,
                 tuple((a, overrides[a]) for a in v.agents if a in overrides), common.body)


def _toy(v, section, key, base: Arm | None) -> Arm:
    """A link-table arm; what it does not give comes from ``base`` (else `Arm`'s defaults)."""
    r = v.r
    values = {}
    if "model" in section:
        if section["model"] in ROBOT_MODELS:
            r.fail(f"{key}.model", f"{section['model']} is a URDF arm, the other arms have "
                   "link tables: one kind of arm per file", section.line_of("model"))
        values["model"] = _model(v, section, key)
    if "gravity" in section:
        values["gravity"] = v.number(section["gravity"], f"{key}.gravity",
                                     section.line_of("gravity"))
    if "links" not in section:
        return dataclasses.replace(base, **values)
    links = r.sequence(section["links"], f"{key}.links", section.line_of("links"))
    if len(links) != v.n:
        r.fail(f"{key}.links", f"the arm has {len(links)} links but dof is {v.n} (one "
               "link per joint)", section.line_of("links"))
    out = []
    for k, link in enumerate(links):
        lk = f"{key}.links[{k}]"
        link = r.mapping(link, lk, links.line_of(k))
        r.keys(link, lk, ("mass", "length"), required=("mass", "length"))
        out.append(Link(v.number(link["mass"], lk + ".mass", link.line_of("mass"),
                                 positive=True),
                        v.number(link["length"], lk + ".length", link.line_of("length"),
                                 positive=True)))
    if base is None:
        return Arm(tuple(out), **values)
    return dataclasses.replace(base, links=tuple(out), **values)


def _model(v, section, key) -> str:
    value = section["model"]
    if value not in MODELS + tuple(ROBOT_MODELS):
        v.r.fail(f"{key}.model", f"unknown model {show(value)} (expected one of: "
                 f"{model_names()}; or urdf: FILE)", section.line_of("model"))
    return value


def _rigid(v, section, key, base: Arm | None) -> Arm:
    """A URDF arm; an override without ``urdf`` or ``model`` keeps ``base``'s robot."""
    r = v.r
    given = [k for k in FILES + ("model",) if k in section]
    if len(given) > 1:
        r.fail(f"{key}.{given[1]}", "give one of urdf (a URDF file), mjcf (an MJCF file) or "
               "model (a robot example-robot-data ships), not "
               + ("both" if len(given) == 2 else "several"), section.line_of(given[1]))
    body = None if base is None else base.body
    gravity = 9.81 if base is None else base.gravity
    if "model" in section:
        name = _model(v, section, key)
        if name in MODELS:
            r.fail(f"{key}.model", f"{name} is a link-table arm, the other arms are URDF "
                   "arms: one kind of arm per file", section.line_of("model"))
        folder = robots_folder()
        path = "" if folder is None else str(folder / ROBOT_MODELS[name][0])
        body = RigidBody(path, name, ROBOT_MODELS[name][1])
        where = (f"{key}.model", section.line_of("model"))
    elif "urdf" in section:
        value = section["urdf"]
        if not isinstance(value, str) or not value.strip():
            r.fail(f"{key}.urdf", f"expected the path of a URDF file, got {show(value)}",
                   section.line_of("urdf"))
        body = RigidBody(str(_beside(r.file, value)))
        where = (f"{key}.urdf", section.line_of("urdf"))
    elif "mjcf" in section:
        value = section["mjcf"]
        if not isinstance(value, str) or not value.strip():
            r.fail(f"{key}.mjcf", f"expected the path of an MJCF file, got {show(value)}",
                   section.line_of("mjcf"))
        body = RigidBody(str(_beside(r.file, value)), format="mjcf")
        where = (f"{key}.mjcf", section.line_of("mjcf"))
    else:
        where = (f"{key}", getattr(section, "line", None))
    values = {}
    for k in ("joints", "locked"):
        if body.format == "mjcf" and k in section:
            r.fail(f"{key}.{k}", f"an MJCF arm has no {k} key: every joint of the file is "
                   "actuated (each by its <motor>)", section.line_of(k))
    if "joints" in section:
        joints = r.sequence(section["joints"], f"{key}.joints", section.line_of("joints"))
        for k, j in enumerate(joints):
            if not isinstance(j, str):
                r.fail(f"{key}.joints[{k}]", f"expected a joint's name, got {show(j)}",
                       section.line_of("joints"))
        if len(set(joints)) != len(joints):
            r.fail(f"{key}.joints", "a joint is named twice", section.line_of("joints"))
        values["joints"] = tuple(joints)
    if section.get("locked") is not None:
        locked = r.mapping(section["locked"], f"{key}.locked", section.line_of("locked"))
        values["locked"] = tuple((str(j), v.number(x, f"{key}.locked.{j}", locked.line_of(j)))
                                 for j, x in locked.items())
    if section.get("payload") is not None:
        values["payload"] = _payload(v, section["payload"], f"{key}.payload",
                                     section.line_of("payload"))
    if "saturate" in section:
        if not isinstance(section["saturate"], bool):
            r.fail(f"{key}.saturate", f"expected true or false, got {show(section['saturate'])}",
                   section.line_of("saturate"))
        values["saturate"] = section["saturate"]
    if "gravity" in section:
        gravity = v.number(section["gravity"], f"{key}.gravity", section.line_of("gravity"))
    if section.get("reaching") is not None:
        values["reaching"] = _reaching(v, section["reaching"], f"{key}.reaching",
                                       section.line_of("reaching"), body.reaching)
    body = dataclasses.replace(body, **values)
    return Arm((), "urdf", gravity, _checked(v, body, values, *where))


def _payload(v, value, key, line) -> Payload:
    r = v.r
    value = r.mapping(value, key, line)
    r.keys(value, key, ("mass", "com"), required=("mass",))
    mass = v.number(value["mass"], key + ".mass", value.line_of("mass"), positive=True)
    com = (0.0, 0.0, 0.0)
    if "com" in value:
        c = value["com"]
        if not isinstance(c, list) or len(c) != 3:
            r.fail(key + ".com", f"expected [x, y, z] in metres, got {show(c)}",
                   value.line_of("com"))
        com = tuple(v.number(x, f"{key}.com[{k}]", value.line_of("com"))
                    for k, x in enumerate(c))
    return Payload(mass, com)


def _reaching(v, value, key, line, base: ReachingBox) -> ReachingBox:
    """``robot.reaching``: what the reaching estimate assumes (`ReachingBox`)."""
    r = v.r
    value = r.mapping(value, key, line)
    r.keys(value, key, REACHING_KEYS)
    out = {}
    for name in ("mass_error", "measurement"):
        if name in value:
            x = v.number(value[name], f"{key}.{name}", value.line_of(name), nonnegative=True)
            if not x < 1:
                r.fail(f"{key}.{name}", "a relative error must be below 1, got "
                       f"{show(value[name])}", value.line_of(name))
            out[name] = x
    for name in ("velocity", "acceleration"):
        if name in value:
            out[name] = v.number(value[name], f"{key}.{name}", value.line_of(name),
                                 positive=True)
    if "eta" in value:
        out["eta"] = v.number(value["eta"], f"{key}.eta", value.line_of("eta"), nonnegative=True)
    if "samples" in value:
        n = value["samples"]
        if (isinstance(n, bool) or not isinstance(n, int) or n < 2 or n > MAX_SAMPLES
                or n & (n - 1)):
            r.fail(f"{key}.samples", f"expected a power of two from 2 to {MAX_SAMPLES} (a "
                   f"Sobol sample), got {show(n)}", value.line_of("samples"))
        out["samples"] = n
    return dataclasses.replace(base, **out)


def _beside(file: str | None, value: str) -> Path:
    """``value`` relative to the directory of the network ``file`` (when it is a path)."""
    path = Path(value).expanduser()
    if path.is_absolute() or not file or file.startswith("<"):
        return path
    return Path(file).resolve().parent / path


def _checked(v, body: RigidBody, values: dict, key: str, line) -> RigidBody:
    """``body`` with its actuated joints and their limits from its URDF, checked against the
    network's dof; unchanged when its file is not installed (a model without its data)."""
    r = v.r
    if not body.urdf:
        return body
    reader = mjcf_file if body.format == "mjcf" else urdf_file
    urdf = reader.read(body.urdf, file=r.file, key=key, line=line)
    if urdf.other:
        r.fail(key, f"URDF {body.urdf}: joint {urdf.other[0]!r} has several degrees of "
               "freedom (floating or planar): only revolute and prismatic joints are "
               "simulated", line)
    names = urdf.names
    joints = body.joints or names
    for j in joints:
        if j not in names:
            r.fail(key + (".joints" if "joints" in values else ""),
                   f"{body.label} has no movable joint {j!r} (its movable joints: "
                   f"{', '.join(names) or 'none'})", line)
    if list(joints) != sorted(joints, key=names.index):
        r.fail(key + ".joints", "list the joints in the URDF's order (from the base): "
               + ", ".join(j for j in names if j in joints), line)
    if len(joints) != v.n:
        r.fail(key, f"{body.label} has {len(joints)} actuated joints ({', '.join(joints)}) "
               f"but dof is {v.n}: set dof: {len(joints)} or "
               + (f"give an MJCF arm of {v.n} motors" if body.format == "mjcf" else
                  f"choose {v.n} of them with joints: [...]"), line)
    for j, _ in body.locked:
        if j not in names or j in joints:
            r.fail(f"{key}.locked.{j}", f"not a locked joint of {body.label} (its movable "
                   "joints not actuated: " + (", ".join(n for n in names if n not in joints)
                                              or "none") + ")", line)
    limits = tuple(urdf.joint(j) for j in joints)
    for lim in limits:
        if lim.kind == "continuous":
            r.fail(key, f"joint {lim.name!r} of {body.label} is continuous: it cannot be "
                   "actuated here (Pinocchio gives it two coordinates); lock it or choose "
                   "other joints", line)
        if body.saturate and lim.effort == 0:
            r.fail(key, f"joint {lim.name!r} of {body.label} has effort limit 0 in its "
                   f"{body.format.upper()}: every torque would be clipped to 0 (fix the file "
                   "or set saturate: false)", line)
    return dataclasses.replace(body, joints=tuple(joints), limits=limits)
