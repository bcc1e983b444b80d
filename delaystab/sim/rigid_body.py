"""The networked SMC arms in closed loop on URDF arms, their dynamics by Pinocchio.

The same loop as `delaystab.sim.closed_loop` (seed eqs. 6-13; read its docstring for the
steps), set up by the same `closed_loop.prepare` (delays per link, time-varying tau(t),
dropouts and sampled links through `delaystab.sim.channel.held_time`, measurement errors,
torque disturbances, pinning, directed edges, both coupling schemes, switching graphs) and
integrated by the same scheme (classical RK4 on the fixed step, the delayed values read from
the dense cubic-Hermite history of `delaystab.sim.integrator`, its `locate` included).
`integrate` runs it compiled (`delaystab.sim.rigid_body_compiled`: the same loop in numba,
M and C q' + G by `delaystab.robots.tree_dynamics` on the Pinocchio model's parameters);
this module's loop, in plain Python with numpy over the agents, is the reference it is
tested against (``reference=True``, and the path of arms with joints the compiled loop
does not know), its terms straight from Pinocchio (`delaystab.robots.pinocchio_model`):

- the equivalent control plus switching term of the corrected law, u = M (a - K sigma) +
  C q' + G, is Pinocchio's inverse dynamics (RNEA) at the measured state and the commanded
  acceleration a - K sigma; the seed-literal law (eq. 12) u = M a + C q' + G - M^-1 K sigma
  adds the CRBA's M;
- u is clipped at each joint's URDF effort limit (``saturate: true``, the default; a
  saturation disturbance's lower limit too);
- the arm moves by q'' = M^-1 (u + tau_ext - C q' - G) at its true state: Pinocchio's
  forward dynamics (ABA).

At every step the commanded torque and the true state go to a
`delaystab.robots.limits.LimitRecorder` (saturation, position and velocity limits).
"""

from __future__ import annotations

import math

import numpy as np

from ..robots import pinocchio_model
from ..robots.limits import LimitRecorder
from ..symbolic import smc
from . import closed_loop, integrator, rigid_body_compiled
from .channel import held_time
from .closed_loop import gaussian
from .integrator import locate, table_linear

def models(net, setup) -> list:
    """Each agent's `delaystab.robots.pinocchio_model.RigidModel` (one per distinct arm);
    raises the `SpecError` of a missing extra or a URDF that Pinocchio refuses."""
    built = {}
    out = []
    for arm in setup.robot.arms(net.agents):
        key = (arm.body, arm.gravity)
        if key not in built:
            built[key] = pinocchio_model.build(arm.body, arm.gravity, file=net.file)
        out.append(built[key])
    return out


def _kernel():
    """``sliding_variable`` and ``acceleration_command`` printed from `delaystab.symbolic.smc`
    (the formulas the compiled loops use), as Python functions that take numpy arrays."""
    space = {"math": math}
    exec(smc.kernel_source(), space)
    return space["sliding_variable"], space["acceleration_command"]


def integrate(net, setup, arms, *, taus=None, seeds=None, progress=None, plant=None,
              reference=False):
    """Run the closed loop of ``net`` with ``setup`` on the `RigidModel`s ``arms`` (one per
    agent, `models`: the controllers' model, and the arms' dynamics unless ``plant`` is given)
    for a batch of scenarios (``taus``, ``seeds`` as for `closed_loop.prepare`). ``plant``:
    None, RK4 on the arms' forward dynamics: compiled (`delaystab.sim.rigid_body_compiled`)
    unless ``reference`` or an arm has a joint it does not know, else this module's loop on
    Pinocchio's RNEA and ABA (`_Loop.run`); else an object whose ``integrate`` takes these
    arguments and moves the arms (`delaystab.sim.mujoco_loop.MujocoPlant`). Returns (the
    integrator's `Run`, one `delaystab.robots.limits.LimitRecord` per scenario)."""
    if plant is not None:
        return plant.integrate(net, setup, arms, taus=taus, seeds=seeds, progress=progress)
    if not reference and rigid_body_compiled.unsupported(arms) is None:
        return rigid_body_compiled.integrate(net, setup, arms, taus=taus, seeds=seeds,
                                             progress=progress)
    prep = closed_loop.prepare(net, setup, taus=taus, seeds=seeds)
    p, n = len(net.agents), net.dof
    params, limit, clipped = rigid_body_compiled.torque_limits(prep, setup, net, arms)
    x0 = prep.x0
    S, NX = x0.shape
    grid = prep.grid
    n_rec = grid.n_steps // grid.record_every + 1
    out_x = np.full((S, n_rec, NX), np.nan)
    out_aux = np.full((S, n_rec, 2 * p * n), np.nan)
    status = np.full(S, -1, dtype=np.int64)
    records = []
    total = S * (grid.n_steps + 1)
    for b in range(S):
        recorder = LimitRecorder(np.array([m.lower for m in arms]),
                                 np.array([m.upper for m in arms]),
                                 np.array([m.velocity for m in arms]), limit, grid.h)
        loop = _Loop(b, params, arms, prep.history, grid)

        def report(k, b=b):
            if progress is not None:
                progress((b * (grid.n_steps + 1) + k) / total)
        status[b] = loop.run(x0[b], out_x[b], out_aux[b], recorder, prep.blowup, report)
        records.append(recorder.record(net.agents, [m.joints for m in arms], clipped))
    if progress is not None:
        progress(1.0)
    return integrator.Run(grid.record_times, out_x, out_aux, status), tuple(records)


class _Loop:
    """One scenario's integration (`integrator.integrate_chunk`'s steps, in numpy)."""

    def __init__(self, b, params, arms, history, grid):
        (self.p, self.n, self.scheme, self.law, self.phi, edge_i, edge_j, W, edge_class,
         class_rep, _, self.varying, self.tau_const, self.tau_table, self.dtau_table,
         self.pinned, self.Kpin, self.lam, self.K, self.qd, self.dqd, self.ddqd, self.torque,
         self.gain, self.noise_std, self.noise_seed, _, _, self.umax, self.error,
         self.comm_period, self.comm_sampled, self.comm_prob, self.comm_seed, self.comm_bound,
         edge_directed, edge_mode, self.step_mode) = params
        self.b, self.arms, self.grid = b, arms, grid
        self.Hy, self.Hd = (np.ascontiguousarray(a, dtype=float) for a in history)
        self.class_rep = [int(e) for e in class_rep]
        self.sliding_variable, self.acceleration_command = _kernel()
        # the edges each agent reads in each mode, in the compiled loop's order (agent, edge):
        # (reader i, sender o, edge e, delay class c) as arrays, and the weights (pairs, n, n)
        self.pairs = {}
        for mode in range(int(edge_mode.max(initial=0)) + 1):
            pairs = []
            for i in range(self.p):
                for e in range(len(edge_i)):
                    if edge_mode[e] != mode:
                        continue
                    if edge_i[e] == i and not edge_directed[e]:
                        pairs.append((i, int(edge_j[e]), e, int(edge_class[e])))
                    elif edge_j[e] == i:
                        pairs.append((i, int(edge_i[e]), e, int(edge_class[e])))
            cols = np.array(pairs, dtype=np.int64).reshape(-1, 4).T
            self.pairs[mode] = (*cols, np.ascontiguousarray(W[cols[2]]).reshape(-1, self.n,
                                                                                 self.n))
        self.any_varying = bool(np.any(self.varying))
        self.pin = pinocchio_model.pinocchio()
        self.measured = [bool(self.error[:, c].any()) for c in range(2)]

    def lookup(self, td, avail, right, Y, D):
        """Every channel at time td (`integrator.lookup_pair`'s arithmetic, on whole rows)."""
        g = self.grid
        source, i0, i1, th, u = locate(td, avail, right, g.h, g.t0, g.history_nodes,
                                       Y.shape[0])
        t2 = th * th
        t3 = t2 * th
        w0 = 2.0 * t3 - 3.0 * t2 + 1.0
        w1 = (t3 - 2.0 * t2 + th) * g.h
        w2 = 3.0 * t2 - 2.0 * t3
        w3 = (t3 - t2) * g.h
        if source == 0:
            return w0 * self.Hy[i0] + w1 * self.Hd[i0] + w2 * self.Hy[i1] + w3 * self.Hd[i1]
        if source == 1:
            return w0 * Y[i0] + w1 * D[i0] + w2 * Y[i1] + w3 * D[i1]
        return Y[0] + u * g.h * D[0]

    def measure(self, channel, t, values):
        """The agents' readings (p, n) of their positions (channel 0) or velocities (1)
        at time t (`closed_loop.measure`)."""
        if not self.measured[channel]:
            return values
        g = self.grid
        tmin = g.t0 - g.history_nodes * g.h
        out = values.copy()
        for i in np.flatnonzero(self.error[:, channel]):
            gain = 1.0 + table_linear(t, tmin, g.h, self.gain[:, i, channel])
            std = self.noise_std[i, channel]
            out[i] = gain * values[i]
            if std > 0.0:
                sample = int(math.floor((t - g.t0) / g.h + 1e-7))
                with np.errstate(over="ignore"):     # SplitMix64 wraps around on purpose
                    out[i] += std * np.array([gaussian(self.noise_seed[self.b, i, channel], i,
                                                       channel, m, sample)
                                              for m in range(self.n)])
        return out

    def rhs(self, t, j, avail, right, x, Y, D):
        """(f(t, x), aux = [u, s], the commanded torques (p, n) before clipping)."""
        u, s, commanded, z2, tau = self.control(t, j, avail, right, x, Y, D)
        p, n = self.p, self.n
        pn = p * n
        q = x[:pn].reshape(p, n)
        dq = x[pn:2 * pn].reshape(p, n)
        ddq = np.empty((p, n))
        aba = self.pin.aba
        for i, arm in enumerate(self.arms):  # the arm's motion at its true state (ABA)
            ddq[i] = aba(arm.model, arm.data, q[i], dq[i], tau[i])
        dx = np.concatenate([dq.ravel(), ddq.ravel(), z2.ravel()])
        return dx, np.concatenate([u.ravel(), s.ravel()]), commanded

    def control(self, t, j, avail, right, x, Y, D):
        """The controllers at time t on the state x (the history in Y, D): (u, s, the
        commanded torques before clipping, zeta2, the joint torques u + tau_ext), each
        (p, n) [N m, -, N m, rad, N m]."""
        p, n, b = self.p, self.n, self.b
        pn = p * n
        mode = self.step_mode[avail + 1] if right else self.step_mode[avail]
        q = x[:pn].reshape(p, n)
        dq = x[pn:2 * pn].reshape(p, n)
        C = len(self.class_rep)
        RP = np.empty((C, p, n))
        RV = np.empty((C, p, n))
        for c, e in enumerate(self.class_rep):
            tau = self.tau_table[j, e] if self.varying[e] else self.tau_const[b, e]
            if self.comm_period[c] > 0.0:
                with np.errstate(over="ignore"):     # SplitMix64 wraps around on purpose
                    td = held_time(t - tau, self.comm_period[c], self.comm_sampled[c],
                                   self.comm_prob[c], self.comm_seed[c], e,
                                   self.comm_bound[c])
            else:
                td = t - tau
            row = x[:2 * pn] if td == t else self.lookup(td, avail, right, Y, D)
            RP[c] = self.measure(0, td, row[:pn].reshape(p, n))
            RV[c] = self.measure(1, td, row[pn:2 * pn].reshape(p, n))
        pm = self.measure(0, t, q)
        vm = self.measure(1, t, dq)
        z1 = pm - self.qd[j]
        dz1 = vm - self.dqd[j]
        z2 = np.zeros((p, n))
        dz2 = np.zeros((p, n))
        I, O, E, Cl, Wp = self.pairs[mode]
        if len(I):
            if self.any_varying:
                varying = self.varying[E]
                rate = np.where(varying, 1.0 - self.dtau_table[j, E], 1.0)[:, None]
                tau = np.where(varying, self.tau_table[j, E], self.tau_const[b, E])
            else:
                rate, tau = 1.0, self.tau_const[b, E]
            op, ov = RP[Cl, O], RV[Cl, O]
            if self.scheme == 1:             # self-delayed: its own reading of the instant
                own = (tau != 0.0)[:, None]
                sp = np.where(own, RP[Cl, I], pm[I])
                sv = np.where(own, RV[Cl, I], vm[I])
                own_rate = np.where(own, rate, 1.0)
            else:
                sp, sv, own_rate = pm[I], vm[I], 1.0
            np.add.at(z2, I, np.einsum("krc,kc->kr", Wp, sp - op))
            np.add.at(dz2, I, np.einsum("krc,kc->kr", Wp, own_rate * sv - rate * ov))
        for i in np.flatnonzero(self.pinned[mode]):
            z2[i] += self.Kpin[mode, i] @ z1[i]
            dz2[i] += self.Kpin[mode, i] @ dz1[i]
        s = self.sliding_variable(z1, dz1, z2, x[2 * pn:].reshape(p, n), self.lam)
        sig = np.tanh(s / self.phi) if self.phi > 0.0 else np.sign(s)
        a = self.acceleration_command(self.law, self.ddqd[j], z2, dz2, dz1, self.lam)
        commanded = np.empty((p, n))
        rnea = self.pin.rnea
        if self.law == 0:                    # u = M (a - K sigma) + C q' + G  (RNEA)
            f = a - self.K * sig
            for i, arm in enumerate(self.arms):
                commanded[i] = rnea(arm.model, arm.data, pm[i], vm[i], f[i])
        else:                                # u = M a + C q' + G - M^-1 K sigma  (eq. 12)
            for i, arm in enumerate(self.arms):
                commanded[i] = (rnea(arm.model, arm.data, pm[i], vm[i], a[i])
                                - np.linalg.solve(arm.mass_matrix(pm[i]), self.K * sig[i]))
        u = np.clip(commanded, -self.umax, self.umax)
        return u, s, commanded, z2, u + self.torque[j]

    def run(self, x0, out_x, out_aux, recorder, blowup, report) -> int:
        """Steps 0 .. n_steps of RK4 from x0, recording into out_x, out_aux; returns -1, or
        the step at which the state left |x| <= blowup."""
        g = self.grid
        h, Lh, rec = g.h, g.history_nodes, g.record_every
        pn = self.p * self.n
        NC = 2 * pn
        L = Lh + 4
        Y = np.zeros((L, NC))
        D = np.zeros((L, NC))
        xb = np.array(x0, dtype=float)
        Y[0] = xb[:NC]
        every = max(1, g.n_steps // 100)
        for k in range(g.n_steps + 1):
            t = g.t0 + k * h
            j = 2 * (k + Lh)
            k1, aux, commanded = self.rhs(t, j, k - 1, True, xb, Y, D)
            recorder.step(k, xb[:pn].reshape(self.p, self.n),
                          xb[pn:NC].reshape(self.p, self.n), commanded)
            D[k % L] = k1[:NC]
            if k % rec == 0:
                out_x[k // rec] = xb
                out_aux[k // rec] = aux
            if k == g.n_steps:
                break
            k2 = self.rhs(t + 0.5 * h, j + 1, k, False, xb + 0.5 * h * k1, Y, D)[0]
            k3 = self.rhs(t + 0.5 * h, j + 1, k, False, xb + 0.5 * h * k2, Y, D)[0]
            k4 = self.rhs(t + h, j + 2, k, False, xb + h * k3, Y, D)[0]
            xb = xb + h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
            Y[(k + 1) % L] = xb[:NC]
            if not np.all(np.abs(xb) <= blowup):
                return k + 1
            if k % every == 0:
                report(k)
        return -1
