"""The simulator's sections of a network file, validated into a `Setup`.

`delaystab.spec.load` keeps ``robot``, ``controller``, ``reference``, ``initial``,
``disturbances`` and ``simulation`` as given; `read` checks them against the network (its
dof and agents) and raises `SpecError` with the key path and line of the first problem::

    robot:
      model: planar-rods          # or planar-point-masses (symbolic.arm)
      gravity: 9.81               # [m/s^2], along -y
      links: [{mass: 8.0, length: 0.4}, ...]     # [kg], [m]; one per joint (dof)
      overrides: {R3: {links: [...], model: ..., gravity: ...}}   # optional, per agent
    controller:
      lambda: 5.0                 # [1/s], scalar or one per joint
      K: 20.0                     # [1/s^2 for the corrected law], scalar or one per joint
      boundary_layer: 0.05        # phi in tanh(s / phi); 0 means sign(s)
      law: corrected              # or seed-literal (symbolic.smc)
    reference:
      q_d: ["0.5*sin(t)", ...]    # [rad], one expression of t per joint (default 0)
    initial:
      offset: {R1: [0.1, ...]}    # q_i(0) = q_d(0) + offset [rad] (scalar or per joint)
      velocity: zero              # or reference: q_i'(0) = q_d'(0)
      history: constant           # before t = 0 at rest at q_i(0); or reference (q_d)
    disturbances:
      - {agent: R1, kind: measurement, on: position, gain: 0.2}   # uses (1 + gain) q
      - {agent: R1, kind: measurement, on: velocity, noise: {std: 0.01, seed: 1}}
      - {agent: R2, kind: torque, expr: ["2*sin(10*t)", "0", "0"]}   # [N m]
      - {agent: [R1, R2], kind: saturation, limit: 50.0}            # |u_k| <= limit [N m]
    simulation: {t_end: 10.0, dt: 0.001, record_dt: 0.001, tau: "0.3 + 0.2*sin(t)",
                 blowup: 1.0e6}

``gain`` may be an expression of t (a sinusoidal error); noise is Gaussian, held over each
step, reproducible from its seed. ``simulation.tau`` is the delay tau(t) [s] of the
time-varying edges (required when the network has any), checked against the bounds the
network declares. Values are numbers (or expressions of t where stated): the simulator does
not take parameters.

Size: about 490 lines, one validator per simulator section with its located errors;
issue 13 moves this typed setup into `delaystab.spec`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import sympy as sp

from .. import expression
from ..errors import SpecError
from ..expression import TIME
from ..network import Network
from ..spec import _Reader, _show
from ..symbolic.arm import MODELS, ArmModel, Link
from ..symbolic.smc import LAWS

DEFAULT_T_END = 10.0
DEFAULT_DT = 1e-3
DEFAULT_BLOWUP = 1e6
MAX_STEPS = 50_000_000


@dataclass(frozen=True)
class ArmSpec:
    """One robot's arm: model, link masses [kg] and lengths [m], gravity [m/s^2]."""

    model: str
    masses: tuple[float, ...]
    lengths: tuple[float, ...]
    gravity: float

    @property
    def parameters(self) -> np.ndarray:
        """(m_1..m_n, l_1..l_n, g): the ``par`` of `delaystab.symbolic.arm.parametric_arm`."""
        return np.array(self.masses + self.lengths + (self.gravity,), dtype=float)

    def arm_model(self) -> ArmModel:
        """The symbolic model of this arm with its numbers (exact rationals)."""
        return ArmModel(tuple(Link(sp.Rational(repr(m)), sp.Rational(repr(l)))
                              for m, l in zip(self.masses, self.lengths)), model=self.model,
                        gravity=sp.Rational(repr(self.gravity)))


@dataclass(frozen=True)
class Controller:
    """Sliding-mode gains per joint: lambda [1/s], K; boundary layer phi (0: sign); law."""

    lam: tuple[float, ...]
    K: tuple[float, ...]
    boundary_layer: float = 0.0
    law: str = "corrected"


@dataclass(frozen=True)
class Initial:
    """q_i(0) = q_d(0) + offset[i]; velocity ``zero`` | ``reference``; history before t = 0
    ``constant`` (at rest at q_i(0)) | ``reference`` (q_d and its derivatives)."""

    offset: dict
    velocity: str = "zero"
    history: str = "constant"


@dataclass(frozen=True)
class Measurement:
    """Agent ``agent`` measures (1 + gain(t)) x + noise on ``on`` (position | velocity)
    and uses and sends that value. Noise: Gaussian, std [rad or rad/s], held per step."""

    agent: str
    on: str
    gain: sp.Expr = sp.Integer(0)
    noise_std: float = 0.0
    noise_seed: int = 0


@dataclass(frozen=True)
class Torque:
    """An external joint torque [N m] on agent ``agent``, one expression of t per joint."""

    agent: str
    expr: tuple


@dataclass(frozen=True)
class Saturation:
    """Actuator limits |u_k| <= limit_k [N m] of agent ``agent``."""

    agent: str
    limit: tuple[float, ...]


@dataclass(frozen=True)
class Settings:
    """t_end, dt, record_dt [s]; tau(t) of time-varying edges; blow-up bound on |x|."""

    t_end: float = DEFAULT_T_END
    dt: float = DEFAULT_DT
    record_dt: float | None = None
    tau: sp.Expr | None = None
    blowup: float = DEFAULT_BLOWUP

    @property
    def n_steps(self) -> int:
        return int(round(self.t_end / self.dt))

    @property
    def record_every(self) -> int:
        return 1 if self.record_dt is None else max(1, int(round(self.record_dt / self.dt)))


@dataclass(frozen=True)
class Setup:
    """Everything a simulation of a network file needs (validated)."""

    network: Network
    arms: tuple[ArmSpec, ...] | None          # per agent, in agent order (None: no robot)
    controller: Controller | None
    reference: tuple                          # q_d: n sympy expressions of t
    initial: Initial
    measurements: tuple[Measurement, ...] = ()
    torques: tuple[Torque, ...] = ()
    saturations: tuple[Saturation, ...] = ()
    settings: Settings = field(default_factory=Settings)

    @property
    def has_robots(self) -> bool:
        return self.arms is not None


def read(network: Network, *, t_end=None, dt=None, record_dt=None, constant_tau=False) -> Setup:
    """Validate the simulator's sections of ``network`` (command-line values for t_end, dt,
    record_dt [s] take precedence; ``constant_tau``: every delay will be replaced by a
    constant, so no tau(t) is needed)."""
    r = _Reader(network.file)
    sec = network.sections
    n = network.dof
    agents = network.agents
    v = _Values(r, n, agents, sec)

    arms = None
    controller = None
    if "robot" in sec:
        arms = v.robots(sec["robot"])
        if "controller" not in sec:
            r.fail("controller", "missing: a file with a robot needs a controller section "
                   "(lambda, K)", v.line("robot"))
        controller = v.controller(sec["controller"])
    elif "controller" in sec:
        r.fail("robot", "missing: the controller section needs a robot section (model, links)",
               v.line("controller"))

    reference = tuple(sp.Integer(0) for _ in range(n))
    if "reference" in sec:
        reference = v.reference(sec["reference"])
    initial = v.initial(sec.get("initial"))
    measurements, torques, saturations = v.disturbances(sec.get("disturbances"))
    if arms is None and (torques or saturations or measurements):
        what = "torque" if torques else "saturation" if saturations else "measurement"
        r.fail("disturbances", f"a {what} disturbance needs robots (a robot section); the "
               "linear error DDE has no torques or measurements", v.line("disturbances"))
    settings = v.settings(sec.get("simulation"), network, t_end, dt, record_dt, constant_tau)
    return Setup(network, arms, controller, reference, initial, measurements, torques,
                 saturations, settings)


class _Values:
    """Checks of the simulator's values (numbers, per-joint lists, expressions of t)."""

    def __init__(self, r: _Reader, n: int, agents, sections):
        self.r, self.n, self.agents, self.sections = r, n, tuple(agents), sections

    def line(self, name):
        """The line of a top-level section of the file."""
        return getattr(self.sections, "line_of", lambda _: None)(name)

    # -- scalars
    def number(self, value, key, line, *, positive=False, nonnegative=False) -> float:
        e = self.expression(value, key, line, time=False)
        x = float(e)
        if positive and not x > 0:
            self.r.fail(key, f"must be positive, got {_show(value)}", line)
        if nonnegative and not x >= 0:
            self.r.fail(key, f"cannot be negative, got {_show(value)}", line)
        return x

    def expression(self, value, key, line, *, time=True) -> sp.Expr:
        try:
            e = expression.parse(value, allow_time=time)
        except SpecError as err:
            self.r.fail(key, err.problem, line)
        names = expression.parameter_names(e)
        if names:
            self.r.fail(key, f"unknown name {sorted(names)[0]!r}: the simulator's sections take "
                        "numbers" + (" and expressions of t" if time else ""), line)
        if time:
            f = sp.lambdify(TIME, e, modules="math")
            try:
                ok = math.isfinite(float(f(0.0)))
            except (ValueError, ZeroDivisionError, OverflowError, TypeError):
                ok = False
            if not ok:
                self.r.fail(key, f"{_show(value)} is not a finite real number at t = 0", line)
        return e

    def agent(self, value, key, line) -> str:
        if isinstance(value, bool) or not isinstance(value, (str, int)) or str(value) not in self.agents:
            self.r.fail(key, f"unknown agent {_show(value)} (agents: {', '.join(self.agents)})",
                        line)
        return str(value)

    def per_joint(self, value, key, line, what, **checks) -> tuple[float, ...]:
        """A scalar (the same for every joint) or a list of one value per joint."""
        if isinstance(value, list):
            if len(value) != self.n:
                self.r.fail(key, f"expected a scalar or a list of {self.n} {what} (dof is "
                            f"{self.n}), got a list of {len(value)}", line)
            return tuple(self.number(x, f"{key}[{k}]", line, **checks) for k, x in enumerate(value))
        if isinstance(value, dict):
            self.r.fail(key, f"expected a scalar or a list of {self.n} {what}, got a mapping", line)
        x = self.number(value, key, line, **checks)
        return (x,) * self.n

    def choice(self, value, key, line, options) -> str:
        if value not in options:
            self.r.fail(key, f"unknown value {_show(value)} (expected one of: "
                        + ", ".join(options) + ")", line)
        return value

    # -- sections
    def robots(self, section) -> tuple[ArmSpec, ...]:
        r = self.r
        section = r.mapping(section, "robot", self.line("robot"))
        r.keys(section, "robot", ("model", "gravity", "links", "overrides"), required=("links",))
        base = self.arm(section, "robot", {})
        arms = {a: base for a in self.agents}
        if section.get("overrides") is not None:
            over = r.mapping(section["overrides"], "robot.overrides", section.line_of("overrides"))
            for a, item in over.items():
                key = f"robot.overrides.{a}"
                agent = self.agent(a, key, over.line_of(a))
                item = r.mapping(item, key, over.line_of(a))
                r.keys(item, key, ("model", "gravity", "links"))
                arms[agent] = self.arm(item, key, base)
        return tuple(arms[a] for a in self.agents)

    def arm(self, section, key, base) -> ArmSpec:
        r = self.r
        model = section.get("model", getattr(base, "model", "planar-rods"))
        model = self.choice(model, f"{key}.model", section.line_of("model"), MODELS)
        gravity = getattr(base, "gravity", 9.81)
        if "gravity" in section:
            gravity = self.number(section["gravity"], f"{key}.gravity", section.line_of("gravity"))
        if "links" not in section:
            return ArmSpec(model, base.masses, base.lengths, gravity)
        links = r.sequence(section["links"], f"{key}.links", section.line_of("links"))
        if len(links) != self.n:
            r.fail(f"{key}.links", f"the arm has {len(links)} links but dof is {self.n} (one "
                   "link per joint)", section.line_of("links"))
        masses, lengths = [], []
        for k, link in enumerate(links):
            lk = f"{key}.links[{k}]"
            link = r.mapping(link, lk, links.line_of(k))
            r.keys(link, lk, ("mass", "length"), required=("mass", "length"))
            masses.append(self.number(link["mass"], lk + ".mass", link.line_of("mass"),
                                      positive=True))
            lengths.append(self.number(link["length"], lk + ".length", link.line_of("length"),
                                       positive=True))
        return ArmSpec(model, tuple(masses), tuple(lengths), gravity)

    def controller(self, section) -> Controller:
        r = self.r
        section = r.mapping(section, "controller", self.line("controller"))
        r.keys(section, "controller", ("lambda", "K", "boundary_layer", "law"),
               required=("lambda", "K"))
        lam = self.per_joint(section["lambda"], "controller.lambda", section.line_of("lambda"),
                             "gains", positive=True)
        K = self.per_joint(section["K"], "controller.K", section.line_of("K"), "gains",
                           positive=True)
        phi = 0.0
        if "boundary_layer" in section:
            phi = self.number(section["boundary_layer"], "controller.boundary_layer",
                              section.line_of("boundary_layer"), nonnegative=True)
        law = self.choice(section.get("law", "corrected"), "controller.law",
                          section.line_of("law"), LAWS)
        return Controller(lam, K, phi, law)

    def reference(self, section) -> tuple:
        r = self.r
        section = r.mapping(section, "reference", self.line("reference"))
        r.keys(section, "reference", ("q_d",), required=("q_d",))
        line = section.line_of("q_d")
        qd = section["q_d"]
        if not isinstance(qd, list) or len(qd) != self.n:
            got = f"a list of {len(qd)}" if isinstance(qd, list) else _show(qd)
            r.fail("reference.q_d", f"expected a list of {self.n} expressions of t (one per "
                   f"joint), got {got}", line)
        return tuple(self.expression(e, f"reference.q_d[{k}]", line) for k, e in enumerate(qd))

    def initial(self, section) -> Initial:
        r = self.r
        if section is None:
            return Initial({a: (0.0,) * self.n for a in self.agents})
        section = r.mapping(section, "initial", self.line("initial"))
        r.keys(section, "initial", ("offset", "velocity", "history"))
        offset = {a: (0.0,) * self.n for a in self.agents}
        if section.get("offset") is not None:
            off = r.mapping(section["offset"], "initial.offset", section.line_of("offset"))
            for a, value in off.items():
                key = f"initial.offset.{a}"
                agent = self.agent(a, key, off.line_of(a))
                offset[agent] = self.per_joint(value, key, off.line_of(a), "offsets [rad]")
        velocity = self.choice(section.get("velocity", "zero"), "initial.velocity",
                               section.line_of("velocity"), ("zero", "reference"))
        history = self.choice(section.get("history", "constant"), "initial.history",
                              section.line_of("history"), ("constant", "reference"))
        return Initial(offset, velocity, history)

    def disturbances(self, section):
        r = self.r
        measurements, torques, saturations = [], [], []
        if section is None:
            return (), (), ()
        items = r.sequence(section, "disturbances", self.line("disturbances"))
        seen = set()
        for k, item in enumerate(items):
            key = f"disturbances[{k}]"
            line = items.line_of(k)
            item = r.mapping(item, key, line)
            if "kind" not in item:
                r.fail(key + ".kind", "missing (measurement, torque or saturation)", line)
            kind = self.choice(item["kind"], key + ".kind", item.line_of("kind"),
                               ("measurement", "torque", "saturation"))
            if "agent" not in item:
                r.fail(key + ".agent", "missing", line)
            names = item["agent"] if isinstance(item["agent"], list) else [item["agent"]]
            agents = [self.agent(a, key + ".agent", item.line_of("agent")) for a in names]
            if kind == "measurement":
                r.keys(item, key, ("agent", "kind", "on", "gain", "noise"), required=("on",))
                on = self.choice(item["on"], key + ".on", item.line_of("on"),
                                 ("position", "velocity"))
                gain = sp.Integer(0)
                if "gain" in item:
                    gain = self.expression(item["gain"], key + ".gain", item.line_of("gain"))
                std, seed = 0.0, 0
                if item.get("noise") is not None:
                    noise = r.mapping(item["noise"], key + ".noise", item.line_of("noise"))
                    r.keys(noise, key + ".noise", ("std", "seed"), required=("std",))
                    std = self.number(noise["std"], key + ".noise.std", noise.line_of("std"),
                                      nonnegative=True)
                    seed = noise.get("seed", 0)
                    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
                        r.fail(key + ".noise.seed", f"expected a non-negative integer, got "
                               f"{_show(seed)}", noise.line_of("seed"))
                if "gain" not in item and "noise" not in item:
                    r.fail(key, "a measurement error needs a gain or noise", line)
                for a in agents:
                    if (a, on) in seen:
                        r.fail(key, f"agent {a} already has a measurement error on its {on}",
                               line)
                    seen.add((a, on))
                    measurements.append(Measurement(a, on, gain, std, seed))
            elif kind == "torque":
                r.keys(item, key, ("agent", "kind", "expr"), required=("expr",))
                expr = item["expr"]
                if not isinstance(expr, list) or len(expr) != self.n:
                    got = f"a list of {len(expr)}" if isinstance(expr, list) else _show(expr)
                    r.fail(key + ".expr", f"expected a list of {self.n} expressions of t "
                           f"[N m] (one per joint), got {got}", item.line_of("expr"))
                exprs = tuple(self.expression(e, f"{key}.expr[{j}]", item.line_of("expr"))
                              for j, e in enumerate(expr))
                torques.extend(Torque(a, exprs) for a in agents)
            else:
                r.keys(item, key, ("agent", "kind", "limit"), required=("limit",))
                limit = self.per_joint(item["limit"], key + ".limit", item.line_of("limit"),
                                       "limits [N m]", positive=True)
                saturations.extend(Saturation(a, limit) for a in agents)
        return tuple(measurements), tuple(torques), tuple(saturations)

    def settings(self, section, network, t_end, dt, record_dt, constant_tau) -> Settings:
        r = self.r
        values = {}
        line_of = {}
        if section is not None:
            section = r.mapping(section, "simulation", self.line("simulation"))
            r.keys(section, "simulation", ("t_end", "dt", "record_dt", "tau", "blowup"))
            for k in ("t_end", "dt", "record_dt", "blowup"):
                if k in section:
                    values[k] = self.number(section[k], f"simulation.{k}", section.line_of(k),
                                            positive=True)
                    line_of[k] = section.line_of(k)
        for k, v in (("t_end", t_end), ("dt", dt), ("record_dt", record_dt)):
            if v is not None:
                if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
                    raise SpecError(f"must be a positive number, got {v!r}", key=f"--{k.replace('_', '-')}")
                values[k] = float(v)
                line_of[k] = None
        s = Settings(values.get("t_end", DEFAULT_T_END), values.get("dt", DEFAULT_DT),
                     values.get("record_dt"), None, values.get("blowup", DEFAULT_BLOWUP))
        if s.dt > s.t_end:
            r.fail("simulation.dt", f"the step ({s.dt:g} s) exceeds t_end ({s.t_end:g} s)",
                   line_of.get("dt"))
        if abs(s.n_steps * s.dt - s.t_end) > 1e-9 * s.t_end:
            r.fail("simulation.t_end", f"t_end ({s.t_end:g} s) is not a whole number of steps "
                   f"dt ({s.dt:g} s)", line_of.get("t_end"))
        if s.n_steps > MAX_STEPS:
            r.fail("simulation.dt", f"{s.n_steps} steps: more than {MAX_STEPS}; use a larger dt",
                   line_of.get("dt"))
        if s.record_dt is not None and s.record_dt < s.dt:
            r.fail("simulation.record_dt", f"record_dt ({s.record_dt:g} s) is shorter than the "
                   f"step dt ({s.dt:g} s)", line_of.get("record_dt"))
        varying = [e for e in network.edges if e.delay.varying]
        v_line = self.line("simulation")
        tau = None
        if section is not None and "tau" in section:
            key, line = "simulation.tau", section.line_of("tau")
            tau = self.expression(section["tau"], key, line)
            if not varying and not constant_tau:
                r.fail(key, "no edge of the network has a time-varying delay (delay: {max, "
                       "rate}); tau(t) would not be used", line)
            if varying and not constant_tau:
                self.check_delay(tau, varying, s, key, line)
        elif varying and not constant_tau:
            r.fail("simulation.tau", f"missing: edge {varying[0].label} has a time-varying delay "
                   f"({varying[0].delay.label()}); give tau(t), an expression of t within "
                   "those bounds, e.g. simulation: {tau: \"0.2 + 0.1*sin(t)\"}",
                   v_line)
        return Settings(s.t_end, s.dt, s.record_dt, tau, s.blowup)

    def check_delay(self, tau, edges, s: Settings, key, line):
        """tau(t) within each time-varying edge's declared bounds, on a fine grid of [0, t_end]."""
        times = np.linspace(0.0, s.t_end, max(2001, min(s.n_steps + 1, 200_001)))
        values = np.broadcast_to(np.asarray(sp.lambdify(TIME, tau, "numpy")(times), float),
                                 times.shape)
        rates = np.broadcast_to(np.asarray(sp.lambdify(TIME, sp.diff(tau, TIME), "numpy")(times),
                                           float), times.shape)
        if not np.all(np.isfinite(values)):
            self.r.fail(key, "tau(t) is not finite on [0, t_end]", line)
        for e in edges:
            d = e.delay.numeric()
            tol = 1e-12 * max(1.0, d.max)
            k = int(np.argmax(values))
            if values[k] > d.max + tol:
                self.r.fail(key, f"tau({times[k]:.6g}) = {values[k]:.6g} exceeds the bound of edge "
                            f"{e.label} ({d.label()})", line)
            k = int(np.argmin(values))
            if values[k] < d.min - tol:
                self.r.fail(key, f"tau({times[k]:.6g}) = {values[k]:.6g} is below the bound of "
                            f"edge {e.label} ({d.label()})", line)
            if d.rate is not None:
                k = int(np.argmax(np.abs(rates)))
                if abs(rates[k]) > d.rate + tol:
                    self.r.fail(key, f"|tau'({times[k]:.6g})| = {abs(rates[k]):.6g} exceeds the "
                                f"rate bound of edge {e.label} ({d.label()})", line)
