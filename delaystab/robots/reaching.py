"""The reaching condition of the sliding-mode law on a real arm: an ESTIMATE of the gain K
it needs over the arm's joint box, for the file's model error. Never a proof.

The seed's reaching argument (eqs. 13-15: V_i = s_i^T K_i^-1 s_i / 2, V_i' = -s_i^T sign(s_i)
< 0) assumes the controller knows the arm exactly. With a model error the corrected law
u = M^(q^)(a - K sigma) + h^(q^, q^') (hats: the controller's model at the measured state;
h = C q' + G) moves the arm M(q) q'' + h(q, q') = u + d by

    s' = q'' - a = -E K sigma + (E - I) a + M^-1 (h^ - h + d),      E = M(q)^-1 M^(q^),

so s_j s_j' <= -eta |s_j| (eq. 15 with a margin eta; sigma = sign(s), or tanh outside the
boundary layer) holds at a state when, for every joint j,

    c (E_jj K_j - sum_{l != j} |E_jl| K_l) >= |w_j| + sum_l |(E - I)_jl| a_l
                                              + sum_l |(M^-1)_jl| d_l + eta      (*)

with c = 1 and w = M^-1 (h^ - h). The estimate is the smallest factor c that meets (*), i.e.
the factor by which the file's K must be raised (c <= 1: it suffices):

- the model error: each body's inertia (mass, first and second moments) in the controller's
  model is (1 + e_k) times the arm's, |e_k| <= ``mass_error``. M and h are linear in the
  inertias, so E and w are affine in e; the right side of (*) is convex in e and the left
  concave, so their ratio is quasiconvex and its maximum over the box of e is at a vertex:
  every vertex is evaluated (2^bodies of them, from the bodies' separate M_k and h_k).
- the measurement error: q^ = (1 + g_p) q, q^' = (1 + g_v) q' at the four corners
  g = +-``measurement`` (or the file's largest measurement gain; noise is not included);
- the commanded acceleration |a_l| <= ``acceleration`` (default max_t |q_d_l''| + lambda_l
  x the speed bound), the torque disturbance |d_l| <= max_t of the file's |tau_ext,l|;
- the state: q in the URDF's (or MJCF's) joint box (+-pi where unbounded), q' in the box of
  the velocity limits (``velocity``, or pi rad/s where none), sampled by a scrambled Sobol
  sequence (seed 0) of ``samples`` points (the docs' figures use 4096).

Between the samples the factor is bounded by a local-Lipschitz margin: L is the largest
slope |c(x) - c(y)| / |x - y| between each sample and its 8 nearest neighbours (coordinates
scaled to the unit box), r the covering radius (the largest distance from 4 x ``samples``
uniform probe points, at most 65536, to the nearest sample), and the estimate is max c + L r.
Both L and r are themselves sampled: the result is an estimate, and says so.

Dynamics by Pinocchio (`delaystab.robots.pinocchio_model`); units rad, rad/s, rad/s^2, N m.
"""

from __future__ import annotations

import dataclasses
import itertools
import math
from dataclasses import dataclass

import numpy as np
import sympy as sp

from ..errors import SpecError
from ..model.rigid_body import ReachingBox
from ..status import Status
from . import pinocchio_model

#: neighbours per sample of the slope estimate, probes per sample of the covering radius
NEIGHBOURS, PROBES, MAX_PROBES = 8, 4, 65536
#: the grid over [0, t_end] on which max |q_d''|, |tau_ext| and |gain| are taken
TIME_POINTS = 2001


class ReachingStatus(Status):
    """The file's K against the estimate (an estimate: never a certificate)."""
    MET = ("met (estimate)", 0)             # K times the estimate's factor <= K
    NOT_MET = ("not met (estimate)", 1)     # K must be raised by the factor
    UNREACHABLE = ("cannot be met (estimate)", 1)   # no K: E not diagonally dominant


@dataclass(frozen=True)
class AgentReaching:
    """One agent's estimate: ``factor`` (max c + L r), ``sampled`` (max c over the samples),
    ``lipschitz`` L [per unit of the scaled box], ``radius`` r, ``K`` the file's gains and
    ``required`` = factor x K [rad/s^2]; the worst sample: ``q`` [rad], ``dq`` [rad/s],
    ``joint``, ``masses`` (the controller's factors 1 + e_k per body) and ``measurement``
    (g_p, g_v)."""

    agent: str
    factor: float
    sampled: float
    lipschitz: float
    radius: float
    K: tuple
    required: tuple
    q: tuple
    dq: tuple
    joint: str
    masses: tuple
    measurement: tuple
    mass_error: float
    acceleration: tuple
    velocity: tuple


@dataclass(frozen=True, eq=False)
class ReachingEstimate:
    """The reaching estimate of every agent (`estimate`)."""

    name: str
    agents: tuple
    samples: int
    eta: float

    @property
    def factor(self) -> float:
        """The largest factor over the agents (inf: cannot be met)."""
        return max(a.factor for a in self.agents)

    @property
    def status(self) -> ReachingStatus:
        if not math.isfinite(self.factor):
            return ReachingStatus.UNREACHABLE
        return ReachingStatus.MET if self.factor <= 1.0 else ReachingStatus.NOT_MET

    @property
    def ok(self) -> bool:
        return self.status.ok

    def to_json(self) -> dict:
        def number(x):
            return x if math.isfinite(x) else None
        return {"status": str(self.status), "ok": self.ok, "estimate": True,
                "proof": False, "samples": self.samples, "eta": self.eta,
                "factor": number(self.factor),
                "agents": [{"agent": a.agent, "factor": number(a.factor),
                            "sampled_factor": number(a.sampled),
                            "lipschitz": number(a.lipschitz), "covering_radius": a.radius,
                            "K": list(a.K), "K_required": [number(k) for k in a.required],
                            "worst": {"q": list(a.q), "dq": list(a.dq), "joint": a.joint,
                                      "mass_factors": list(a.masses),
                                      "measurement": list(a.measurement)},
                            "mass_error": a.mass_error,
                            "acceleration_bound": list(a.acceleration),
                            "velocity_bound": list(a.velocity)} for a in self.agents]}

    def lines(self) -> list[str]:
        """The estimate in words (indented lines)."""
        out = [f"  reaching condition (seed eq. 15), an ESTIMATE, not a proof: {self.status}; "
               f"{self.samples} Sobol samples of each arm's joint and speed box, plus a "
               "local-Lipschitz margin L r"]
        for a in self.agents:
            fmt = ", ".join
            if not math.isfinite(a.factor):
                out.append(f"  {a.agent}: no K meets it: the model error ({a.mass_error:g}) "
                           f"makes M^-1 M^ lose diagonal dominance at joint {a.joint}, q = "
                           f"[{fmt(f'{x:.3g}' for x in a.q)}] rad")
                continue
            out.append(f"  {a.agent}: K must be at least {a.factor:.3g} x the file's K = "
                       f"[{fmt(f'{k:.4g}' for k in a.required)}] (sampled max {a.sampled:.3g}"
                       f" + L r = {a.lipschitz:.3g} x {a.radius:.3g}); worst at joint "
                       f"{a.joint}, q = [{fmt(f'{x:.3g}' for x in a.q)}] rad, q' = "
                       f"[{fmt(f'{x:.3g}' for x in a.dq)}] rad/s")
        return out

    def to_text(self) -> str:
        return f"{self.name}: reaching estimate\n" + "\n".join(self.lines())


def _max_abs(expr, t_end: float) -> float:
    """max |expr(t)| on `TIME_POINTS` points of [0, t_end]."""
    from ..model.expression import TIME
    f = sp.lambdify(TIME, expr, "numpy")
    t = np.linspace(0.0, t_end, TIME_POINTS)
    values = np.broadcast_to(np.asarray(f(t), dtype=float), t.shape)
    return float(np.max(np.abs(values)))


def _bounds(net, agent, body, n):
    """(acceleration box [rad/s^2], disturbance box [N m], (g_p, g_v), speed box [rad/s])
    of ``agent`` (module docstring)."""
    from ..model.expression import TIME
    setup = net.setup
    box = body.reaching
    t_end = setup.simulation.t_end
    vel = np.array([lim.velocity for lim in body.limits] or [math.inf] * n, dtype=float)
    vel = np.full(n, box.velocity) if box.velocity is not None else np.where(
        np.isfinite(vel), vel, math.pi)
    lam = np.array(setup.controller.lam, dtype=float)
    if box.acceleration is not None:
        acc = np.full(n, box.acceleration)
    else:
        acc = np.array([_max_abs(sp.diff(e, TIME, 2), t_end)
                        for e in setup.reference.expressions(n)]) + lam * vel
    dist = np.zeros(n)
    for torque in setup.disturbances.torques:
        if torque.agent == agent:
            dist += [_max_abs(e, t_end) for e in torque.expr]
    gains = {"position": 0.0, "velocity": 0.0}
    for m in setup.disturbances.measurements:
        if m.agent == agent:
            gains[m.on] = max(gains[m.on], _max_abs(m.gain, t_end))
    if box.measurement is not None:
        gains = {k: box.measurement for k in gains}
    return acc, dist, (gains["position"], gains["velocity"]), vel


def _parts(rigid):
    """(model, data) per body of ``rigid``'s Pinocchio model with every other body's
    inertia set to 0 (M and h are sums of these)."""
    pin = pinocchio_model.pinocchio()
    out = []
    for k in range(1, rigid.model.njoints):
        model = pin.Model(rigid.model)
        for other in range(model.njoints):
            if other != k:
                model.inertias[other] = pin.Inertia.Zero()
        out.append((model, model.createData()))
    return out


def factors(rigid, K, q, dq, *, mass_error, measurement, acceleration, disturbance, eta,
            parts=None):
    """The factor c of (*) at one state (q [rad], dq [rad/s]): (c, joint index, the mass
    factors 1 + e of the worst vertex, the worst (g_p, g_v)); inf when some vertex leaves
    the left side of (*) <= 0 (no K meets it)."""
    pin = pinocchio_model.pinocchio()
    parts = _parts(rigid) if parts is None else parts
    K = np.asarray(K, dtype=float)
    n = len(K)
    M = rigid.mass_matrix(q)
    Minv = np.linalg.inv(M)
    h = rigid.bias(q, dq)
    L = len(parts)
    V = (np.array(list(itertools.product((-mass_error, mass_error), repeat=L)))
         if mass_error > 0 else np.zeros((1, L)))
    fixed = np.abs(Minv) @ np.asarray(disturbance, float) + eta
    best = (-math.inf, 0, None, None)
    corners = sorted({(gp, gv) for gp in (-measurement[0], measurement[0])
                      for gv in (-measurement[1], measurement[1])})
    for gp, gv in corners:
        qh, vh = (1 + gp) * np.asarray(q, float), (1 + gv) * np.asarray(dq, float)
        Mk, hk = [], []
        for model, data in parts:
            Mp = np.array(pin.crba(model, data, qh))
            Mk.append(np.triu(Mp) + np.triu(Mp, 1).T)
            hk.append(np.array(pin.nonLinearEffects(model, data, qh, vh)))
        Mk, hk = Minv @ np.array(Mk), np.array(hk) @ Minv.T       # (L, n, n), (L, n)
        E = Mk.sum(0) + np.einsum("vk,kij->vij", V, Mk)             # (vertices, n, n)
        w = (hk.sum(0) - Minv @ h) + V @ hk                          # (vertices, n)
        diag = np.einsum("vjj->vj", E)
        left = diag * K - (np.abs(E) @ K - np.abs(diag) * K)
        right = (np.abs(w) + np.abs(E - np.eye(n)) @ np.asarray(acceleration, float)
                 + fixed)
        with np.errstate(divide="ignore", invalid="ignore"):
            c = np.where(left > 0, right / np.where(left > 0, left, 1.0), math.inf)
        v, j = np.unravel_index(int(np.argmax(c)), c.shape)
        if c[v, j] > best[0]:
            best = (float(c[v, j]), int(j), tuple(1 + V[v]), (gp, gv))
    return best


def _agent(net, agent, rigid, body, samples, bounds):
    from scipy.spatial import cKDTree
    from scipy.stats import qmc
    n = rigid.dof
    K = np.array(net.setup.controller.K, dtype=float)
    acc, dist, meas, vel = bounds
    lo = np.concatenate([np.where(np.isfinite(rigid.lower), rigid.lower, -math.pi), -vel])
    hi = np.concatenate([np.where(np.isfinite(rigid.upper), rigid.upper, math.pi), vel])
    u = qmc.Sobol(2 * n, scramble=True, seed=0).random_base2(int(math.log2(samples)))
    x = lo + u * (hi - lo)
    parts = _parts(rigid)
    box = body.reaching
    values, worst = np.empty(len(x)), None
    for s, xs in enumerate(x):
        c, j, masses, g = factors(rigid, K, xs[:n], xs[n:], mass_error=box.mass_error,
                                  measurement=meas, acceleration=acc, disturbance=dist,
                                  eta=box.eta, parts=parts)
        values[s] = c
        if worst is None or c > worst[0]:
            worst = (c, j, masses, g, xs)
    c, j, masses, g, xs = worst
    lipschitz = radius = 0.0
    if math.isfinite(c):
        tree = cKDTree(u)
        dist_nb, idx = tree.query(u, k=min(NEIGHBOURS + 1, len(u)))
        slopes = np.abs(values[idx[:, 1:]] - values[:, None]) / np.maximum(dist_nb[:, 1:],
                                                                              1e-300)
        lipschitz = float(slopes.max()) if slopes.size else 0.0
        probes = np.random.default_rng(1).random((min(PROBES * len(u), MAX_PROBES), 2 * n))
        radius = float(tree.query(probes)[0].max())
    factor = c + lipschitz * radius
    return AgentReaching(agent, factor, c, lipschitz, radius, tuple(K.tolist()),
                         tuple((factor * K).tolist()), tuple(xs[:n].tolist()),
                         tuple(xs[n:].tolist()), rigid.joints[j], masses, g, box.mass_error,
                         tuple(acc.tolist()), tuple(vel.tolist()))


#: the estimates `of_file` computed, by what they depend on (a validate runs simulate often)
_DONE: dict = {}


def of_file(net, setup=None) -> ReachingEstimate | None:
    """`estimate` of ``net`` run with ``setup`` (default its own) when its file asks for it
    (a ``robot.reaching`` section on some arm), else None; computed once per process for the
    same arms, controller, reference, disturbances and t_end."""
    setup = net.setup if setup is None else setup
    arms = setup.robot.arms(net.agents)
    if setup.controller.law != "corrected" or all(
            arm.body.reaching == ReachingBox() for arm in arms):
        return None
    key = (net.name, tuple(net.agents), arms, setup.controller, setup.reference,
           setup.disturbances, setup.simulation.t_end)
    if key not in _DONE:
        if len(_DONE) > 16:
            _DONE.clear()
        _DONE[key] = estimate(dataclasses.replace(net, setup=setup) if setup is not net.setup
                              else net)
    return _DONE[key]


def estimate(net, *, samples: int | None = None) -> ReachingEstimate:
    """The reaching estimate of the loaded network ``net`` (URDF or MJCF arms, the
    corrected law): per agent, the factor its K needs (module docstring); ``samples``
    overrides the file's ``robot.reaching.samples`` (a power of two)."""
    setup = net.setup
    if setup is None or setup.robot is None or not setup.robot.rigid:
        raise SpecError("the reaching estimate needs URDF or MJCF arms (robot: {urdf: ...}, "
                        "{mjcf: ...} or {model: ur5})", file=net.file, key="robot")
    if setup.controller.law != "corrected":
        raise SpecError("the reaching estimate is for the corrected law (law: corrected): "
                        "the seed-literal law does not give s' = -K sign(s) even without "
                        "model error", file=net.file, key="controller.law")
    if samples is not None and (samples < 2 or samples & (samples - 1)):
        raise SpecError(f"expected a power of two, got {samples}", key="--samples")
    models, done, rows = {}, {}, []
    arms = setup.robot.arms(net.agents)
    counts = [samples or arm.body.reaching.samples for arm in arms]
    for agent, arm, count in zip(net.agents, arms, counts):
        key = (arm.body, arm.gravity)
        if key not in models:
            models[key] = pinocchio_model.build(arm.body, arm.gravity, file=net.file)
        bounds = _bounds(net, agent, arm.body, models[key].dof)
        same = key + (count,) + tuple(tuple(np.ravel(b).tolist()) for b in bounds)
        if same not in done:          # agents with one arm and one box: computed once
            done[same] = _agent(net, agent, models[key], arm.body, count, bounds)
        rows.append(dataclasses.replace(done[same], agent=agent))
    eta = max(arm.body.reaching.eta for arm in arms)
    return ReachingEstimate(net.name, tuple(rows), max(counts), eta)
