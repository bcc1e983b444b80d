"""The closed loop of URDF arms compiled by numba: the fast path of `delaystab.sim.rigid_body`.

The right-hand side is the link-table arms' own (`delaystab.sim.closed_loop.closed_loop_rhs`:
the same delays, channels, measurements, pinning, switching, both laws, clipping at ``umax``)
with its ``arm_terms`` replaced by `delaystab.robots.tree_dynamics.rigid_arm_terms` (M by the
CRBA, C q' + G by the RNEA, on the parameters of the Pinocchio model each agent has), and the
arm moves by q'' = M^-1 (u + tau_ext - C q' - G) (Cholesky). The step loop is
`delaystab.sim.integrator.integrate_chunk`'s RK4 with the limit recording of
`delaystab.robots.limits.LimitRecorder` done in the loop (`record_step`, at every step's
first stage): when a torque sits at its clip, the right-hand side is evaluated once more
without clipping, to record the torque commanded. The whole step runs in machine code:
no Python per step.

`delaystab.sim.rigid_body`'s numpy loop on Pinocchio's own RNEA and ABA is the reference:
tests/robots checks that both give the same trajectories to 1e-12 rad. The MuJoCo loop
(`delaystab.sim.mujoco_loop`) uses `control_step`: the same controllers, one call per step.
"""

from __future__ import annotations

import math
import sys

import numpy as np

from ..robots import tree_dynamics
from ..symbolic import smc
from . import channel, closed_loop, compiled, integrator
from .channel import held_time, link_uniform, splitmix   # parts of the loop
from .closed_loop import closed_loop_rhs, closed_loop_thread_local, gaussian, measure, solve
from .integrator import locate, lookup_pair, table_linear

#: the parameter tuple's indices (`closed_loop.closed_loop_rhs`): model, arm_par, umax, torque
MODEL, ARM_PAR, UMAX, TORQUE = 26, 27, 28, 22
#: the limits recorded (`delaystab.robots.limits.KINDS` order)
SATURATION, POSITION, VELOCITY = 0, 1, 2


def unsupported(arms) -> str | None:
    """Why the `RigidModel`s ``arms`` cannot run compiled (`tree_dynamics.unsupported`), or
    None."""
    for arm in arms:
        why = tree_dynamics.unsupported(arm.model)
        if why:
            return why
    return None


def torque_limits(prep, setup, net, arms):
    """(the parameter tuple with umax clipped at the URDF effort limits where the arm
    saturates, the limit each joint's commanded torque is checked against (p, n) [N m], per
    agent whether it is clipped)."""
    clipped = np.array([a.body.saturate for a in setup.robot.arms(net.agents)])
    effort = np.array([m.effort for m in arms])
    umax = np.array(prep.params[UMAX], dtype=float)
    umax = np.where(clipped[:, None], np.minimum(umax, effort), umax)
    params = prep.params[:UMAX] + (umax,) + prep.params[UMAX + 1:]
    limit = np.where(clipped[:, None], umax, np.minimum(effort, umax))
    return params, limit, clipped


def with_trees(params, arms):
    """The parameter tuple with each agent's `tree_dynamics.parameters` as its arm_par."""
    par = np.array([tree_dynamics.parameters(arm.model) for arm in arms])
    return params[:ARM_PAR] + (par,) + params[ARM_PAR + 1:]


def unclipped(params):
    """The parameter tuple without torque limits (the torques as commanded)."""
    return params[:UMAX] + (np.full_like(params[UMAX], np.inf),) + params[UMAX + 1:]


# numba code ------------------------------------------------------------------------------

def record_step(k, dt, q, dq, cmd, lower, upper, velocity, limit, count, first, last, worst):
    """`LimitRecorder.step` at step k (t = k dt [s]) on flat (p n) q, dq, commanded torques
    and the (p, n) limits, into one scenario's (3, p, n) count, first, last, worst."""
    t = k * dt
    p, n = lower.shape
    for i in range(p):
        for r in range(n):
            c = i * n + r
            for kind in range(3):
                if kind == 0:
                    e = abs(cmd[c]) - limit[i, r]
                elif kind == 1:
                    e = max(lower[i, r] - q[c], q[c] - upper[i, r])
                else:
                    e = abs(dq[c]) - velocity[i, r]
                if e > 0.0:
                    count[kind, i, r] += 1
                    if count[kind, i, r] == 1:
                        first[kind, i, r] = t
                    last[kind, i, r] = t
                    if e > worst[kind, i, r]:
                        worst[kind, i, r] = e


def commanded(b, t, j, avail, x, aux, h, t0, Lh, Y, D, Hy, Hd, local, free, vec, mat, dx2,
              cmd):
    """The torques commanded at step t into cmd: aux's u where no torque sits at its clip,
    else the right-hand side once more without clipping (``free``)."""
    umax = local[28]
    p, n = umax.shape
    at_clip = False
    for i in range(p):
        for r in range(n):
            if abs(aux[i * n + r]) >= umax[i, r]:
                at_clip = True
    if at_clip:
        rhs(b, t, j, avail, True, x, dx2, cmd, h, t0, Lh, Y, D, Hy, Hd, free, vec, mat)
    else:
        for c in range(p * n):
            cmd[c] = aux[c]


def rigid_chunk(k0, k1, n_steps, h, t0, Lh, rec, x, Y, D, Hy, Hd, out_x, out_aux, status,
                blowup, params, free_params, nv_rows, nv_len, nm_count, nm_size, lower, upper,
                velocity, limit, count, first, last, worst):
    """`integrator.integrate_chunk` with `record_step` at every step's first stage (count,
    first, last, worst: (S, 3, p, n))."""
    S = x.shape[0]
    NX = x.shape[1]
    NC = Y.shape[2]
    L = Y.shape[1]
    pn = NC // 2
    for b in prange(S):
        if status[b] >= 0:
            continue
        local = thread_local(params)
        free = thread_local(free_params)
        xb = x[b].copy()
        Yb = Y[b].copy()
        Db = D[b].copy()
        Hyb = Hy.copy()
        Hdb = Hd.copy()
        vec = np.empty((nv_rows, nv_len))
        mat = np.empty((nm_count, nm_size, nm_size))
        k1v = np.empty(NX)
        k2v = np.empty(NX)
        k3v = np.empty(NX)
        k4v = np.empty(NX)
        xs = np.empty(NX)
        aux = np.empty(out_aux.shape[2])
        cmd = np.empty(out_aux.shape[2])
        last_k = k1 + 1 if k1 == n_steps else k1
        for k in range(k0, last_k):
            t = t0 + k * h
            j = 2 * (k + Lh)
            rhs(b, t, j, k - 1, True, xb, k1v, aux, h, t0, Lh, Yb, Db, Hyb, Hdb, local, vec, mat)
            commanded(b, t, j, k - 1, xb, aux, h, t0, Lh, Yb, Db, Hyb, Hdb, local, free, vec,
                      mat, k2v, cmd)
            record_step(k, h, xb[:pn], xb[pn:NC], cmd, lower, upper, velocity, limit,
                        count[b], first[b], last[b], worst[b])
            slot = k % L
            for c in range(NC):
                Db[slot, c] = k1v[c]
            if k % rec == 0:
                r = k // rec
                for c in range(NX):
                    out_x[b, r, c] = xb[c]
                for c in range(aux.shape[0]):
                    out_aux[b, r, c] = aux[c]
            if k == n_steps:
                break
            for c in range(NX):
                xs[c] = xb[c] + 0.5 * h * k1v[c]
            rhs(b, t + 0.5 * h, j + 1, k, False, xs, k2v, aux, h, t0, Lh, Yb, Db, Hyb, Hdb, local,
                vec, mat)
            for c in range(NX):
                xs[c] = xb[c] + 0.5 * h * k2v[c]
            rhs(b, t + 0.5 * h, j + 1, k, False, xs, k3v, aux, h, t0, Lh, Yb, Db, Hyb, Hdb, local,
                vec, mat)
            for c in range(NX):
                xs[c] = xb[c] + h * k3v[c]
            rhs(b, t + h, j + 2, k, False, xs, k4v, aux, h, t0, Lh, Yb, Db, Hyb, Hdb, local, vec,
                mat)
            bad = False
            for c in range(NX):
                v = xb[c] + h / 6.0 * (k1v[c] + 2.0 * k2v[c] + 2.0 * k3v[c] + k4v[c])
                xb[c] = v
                if not abs(v) <= blowup:
                    bad = True
            slot = (k + 1) % L
            for c in range(NC):
                Yb[slot, c] = xb[c]
            if bad:
                status[b] = k + 1
                break
        x[b, :] = xb
        Y[b, :, :] = Yb
        D[b, :, :] = Db


def control_step(b, k, h, t0, Lh, x, Y, D, Hy, Hd, params, free, nv_rows, nv_len, nm_count,
                 nm_size, dx, aux, cmd, joint_torque, lower, upper, velocity, limit, count,
                 first, last, worst):
    """The controllers of scenario b at step k on the state x (history Y, D): dx (its last
    p n entries zeta2), aux = [u, s], the torques applied (u + tau_ext) into joint_torque,
    and `record_step` into the scenario's (3, p, n) count, first, last, worst."""
    vec = np.empty((nv_rows, nv_len))
    mat = np.empty((nm_count, nm_size, nm_size))
    t = t0 + k * h
    j = 2 * (k + Lh)
    rhs(b, t, j, k - 1, True, x, dx, aux, h, t0, Lh, Y, D, Hy, Hd, params, vec, mat)
    scratch = np.empty(dx.shape[0])
    commanded(b, t, j, k - 1, x, aux, h, t0, Lh, Y, D, Hy, Hd, params, free, vec, mat, scratch,
              cmd)
    NC = Y.shape[1]
    pn = NC // 2
    record_step(k, h, x[:pn], x[pn:NC], cmd, lower, upper, velocity, limit, count, first, last,
                worst)
    torque = params[22]
    p, n = torque.shape[1], torque.shape[2]
    for i in range(p):
        for r in range(n):
            joint_torque[i * n + r] = aux[i * n + r] + torque[j, i, r]


# -------------------------------------------------------------------------------------------

def _text() -> str:
    constants = "".join(f"{name} = {getattr(tree_dynamics, name)}\n"
                        for name in ("HEAD", "PER_JOINT", "SCRATCH"))
    return compiled.assemble(
        [constants, tree_dynamics.tree_frames, tree_dynamics.bias, tree_dynamics.framed_bias,
         tree_dynamics._force_to_parent, tree_dynamics.mass_matrix,
         tree_dynamics.framed_mass_matrix, tree_dynamics.rigid_arm_terms, smc.kernel_source(),
         locate, lookup_pair, table_linear, splitmix, gaussian, link_uniform, held_time,
         measure, solve, closed_loop_thread_local, closed_loop_rhs, record_step, commanded,
         rigid_chunk, control_step],
        parallel={"rigid_chunk"},
        aliases={"rhs": "closed_loop_rhs", "thread_local": "closed_loop_thread_local",
                 "arm_terms": "rigid_arm_terms"})


def module():
    """The assembled, numba-compiled module (cached on disk, `delaystab.sim.compiled`)."""
    return compiled.cached("rigid_body_loop", [tree_dynamics, smc, integrator, closed_loop,
                                               channel, compiled, sys.modules[__name__]], _text)


class Batch:
    """A batch of runs of URDF arms ready for the compiled loop: the parameter tuple with
    the arms' trees and torque limits (``params``; ``free``: unclipped), the initial states
    ``x`` (S, NX), the history ring buffers ``Y``, ``D`` and table ``Hy``, ``Hd``, the outputs
    ``out_x``, ``out_aux``, ``status``, and the limit recorder's ``limits`` (lower, upper,
    velocity, limit, each (p, n)) and ``arrays`` (count, first, last, worst, (S, 3, p, n))."""

    def __init__(self, net, setup, arms, *, taus=None, seeds=None):
        prep = closed_loop.prepare(net, setup, taus=taus, seeds=seeds)
        params, limit, self.clipped = torque_limits(prep, setup, net, arms)
        self.params = with_trees(params, arms)
        self.free = unclipped(self.params)
        self.net, self.arms, self.grid, self.work = net, arms, prep.grid, prep.work
        self.blowup = float(prep.blowup)
        p, n = len(net.agents), net.dof
        self.limits = (np.array([m.lower for m in arms]), np.array([m.upper for m in arms]),
                       np.array([m.velocity for m in arms]), limit)
        self.x = np.array(prep.x0, dtype=float, order="C")
        S, NX = self.x.shape
        NC = 2 * p * n
        self.Hy, self.Hd = (np.ascontiguousarray(a, dtype=float) for a in prep.history)
        L = self.grid.history_nodes + 4
        self.Y = np.zeros((S, L, NC))
        self.D = np.zeros((S, L, NC))
        self.Y[:, 0, :] = self.x[:, :NC]
        n_rec = self.grid.n_steps // self.grid.record_every + 1
        self.out_x = np.full((S, n_rec, NX), np.nan)
        self.out_aux = np.full((S, n_rec, NC), np.nan)
        self.status = np.full(S, -1, dtype=np.int64)
        shape = (S, 3, p, n)
        self.arrays = (np.zeros(shape, dtype=np.int64), np.full(shape, np.nan),
                       np.full(shape, np.nan), np.zeros(shape))

    def result(self):
        """(the integrator's `Run`, one `LimitRecord` per scenario)."""
        from ..robots.limits import LimitRecorder
        g = self.grid
        records = []
        for b, stop in enumerate(self.status):
            recorder = LimitRecorder(*self.limits, g.h)
            recorder.adopt(*(a[b] for a in self.arrays),
                           steps=g.n_steps + 1 if stop < 0 else int(stop))
            records.append(recorder.record(self.net.agents, [m.joints for m in self.arms],
                                           self.clipped))
        return (integrator.Run(g.record_times, self.out_x, self.out_aux, self.status),
                tuple(records))


def integrate(net, setup, arms, *, taus=None, seeds=None, progress=None):
    """`delaystab.sim.rigid_body.integrate` compiled (same arguments and results)."""
    run = Batch(net, setup, arms, taus=taus, seeds=seeds)
    g = run.grid
    loop = module().rigid_chunk
    chunks = 1 if progress is None else max(1, min(100, g.n_steps // 200))
    edges = np.linspace(0, g.n_steps, chunks + 1).round().astype(int)
    for c in range(chunks):
        loop(int(edges[c]), int(edges[c + 1]), g.n_steps, g.h, g.t0, g.history_nodes,
             g.record_every, run.x, run.Y, run.D, run.Hy, run.Hd, run.out_x, run.out_aux,
             run.status, run.blowup, run.params, run.free, *run.work, *run.limits, *run.arrays)
        if progress is not None:
            progress((c + 1) / chunks)
    return run.result()


#: numba's ``prange`` outside compiled code (the assembled module imports numba's own)
prange = range
