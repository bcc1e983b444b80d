"""Time-domain runs of a linear DDE, on the same integrator as the arms' closed loop.

    x'(t) = A x(t) + sum_k B_k x(t - tau_k(t)) + sum_m F_m q_d(t - tau_m)

For a network this is the sliding-phase error dynamics zeta = q - q_d that
`delaystab.derive` finds (seed eqs. 24-28, with the sign of d corrected), so a run of it can be
laid over a run of the full nonlinear loop (`delaystab.sim.closed_loop`): both use the same
RK4 steps and dense history (`delaystab.sim.integrator`). A batch runs several sets of
delays at once.
"""

from __future__ import annotations

import sys
from dataclasses import dataclass

import numpy as np

from ..model.dde import LinearDDE
from . import compiled, integrator
from .integrator import Grid, lookup, table_hermite


# numba code ------------------------------------------------------------------------------

def linear_thread_local(P):
    """A copy of the parameter tuple for one scenario (see integrate_chunk)."""
    A, B, varying, tau_const, tau_table, F, forcing_term, qd, dqd, step_mode = P
    return (A.copy(), B.copy(), varying.copy(), tau_const.copy(), tau_table.copy(), F.copy(),
            forcing_term.copy(), qd.copy(), dqd.copy(), step_mode.copy())


def linear_rhs(b, t, j, avail, right, x, dx, aux, h, t0, Lh, Y, D, Hy, Hd, P, vec, mat):
    """x' = A x + sum_k B_k x(t - tau_k) + sum_m F_m q_d(t - tau_m); vec rows: 0 the delayed
    state, 1 the delayed reference. A, B, F have a leading axis of modes (switching graphs,
    `delaystab.model.switching`): the mode of the step (avail + 1 in its first stage, avail in the
    others: step k either way) is step_mode[k]."""
    A, B, varying, tau_const, tau_table, F, forcing_term, qd, dqd, step_mode = P
    N = x.shape[0]
    K = B.shape[1]
    tmin = t0 - Lh * h
    mode = step_mode[avail + 1] if right else step_mode[avail]
    for r in range(N):
        acc = 0.0
        for c in range(N):
            acc += A[mode, r, c] * x[c]
        dx[r] = acc
    xd = vec[0]
    for k in range(K):
        tau = tau_table[j, k] if varying[k] else tau_const[b, k]
        if tau == 0.0:
            for c in range(N):
                xd[c] = x[c]
        else:
            lookup(t - tau, avail, right, 0, N, h, t0, Lh, Y, D, Hy, Hd, xd)
        for r in range(N):
            acc = 0.0
            for c in range(N):
                acc += B[mode, k, r, c] * xd[c]
            dx[r] += acc
    nq = qd.shape[1]
    qv = vec[1]
    for m in range(F.shape[1]):
        k = forcing_term[m]
        tau = 0.0
        if k >= 0:
            tau = tau_table[j, k] if varying[k] else tau_const[b, k]
        if tau == 0.0:
            for c in range(nq):
                qv[c] = qd[j, c]
        else:
            table_hermite(t - tau, tmin, h, qd, dqd, qv[:nq])
        for r in range(N):
            acc = 0.0
            for c in range(nq):
                acc += F[mode, m, r, c] * qv[c]
            dx[r] += acc
    for r in range(N):
        aux[r] = dx[r]


# -------------------------------------------------------------------------------------------

def compiled_loop():
    """The compiled ``integrate_chunk`` for linear DDEs: the C loop
    (`delaystab.sim.c_backend.linear_loop`) or the numba one (`numba_loop`), as
    ``$DELAYSTAB_BACKEND`` says (``c`` or ``numba``); unset, C when a compiler is found and
    the compilation succeeds, else numba (`delaystab.sim.c_backend.unavailable` says why)."""
    from . import c_backend
    return c_backend.select("linear DDE", c_backend.linear_loop, numba_loop)


def numba_loop():
    """The numba-compiled ``integrate_chunk`` for linear DDEs (built and cached once)."""
    def build():
        return compiled.assemble(
            [integrator.hermite, integrator.locate, integrator.lookup_pair, integrator.lookup,
             integrator.table_hermite, linear_thread_local, linear_rhs,
             integrator.integrate_chunk], parallel={"integrate_chunk"},
            aliases={"rhs": "linear_rhs", "thread_local": "linear_thread_local"})
    return compiled.cached("linear_dde", [integrator, compiled, sys.modules[__name__]],
                           build).integrate_chunk


@dataclass(frozen=True)
class LinearRun:
    """A batch of runs of a linear DDE.

    t: (R,) [s]; x: (S, R, N) the states; dx: (S, R, N) their derivatives; taus: (S, K) the delays of the terms [s] (NaN for a
    time-varying term); status: (S,) -1 completed, else the step where it blew up.
    """

    t: np.ndarray
    x: np.ndarray
    dx: np.ndarray
    taus: np.ndarray
    status: np.ndarray
    state_labels: tuple[str, ...]
    grid: Grid


def union_terms(modes) -> list:
    """The distinct delays (numeric `delaystab.model.delay` objects) of the terms of several
    `LinearDDE`s (the modes of a switching network): the first's in its order, then the
    others' new ones."""
    out = []
    for dde in modes:
        for t in dde.terms:
            if t.delay not in out:
                out.append(t.delay)
    return out


def integrate(dde: LinearDDE, *, x0, history, grid_h: float, t_end: float, t0: float = 0.0,
              taus=None, tau_t=None, qd=None, record_every: int = 1, blowup=integrator.BLOWUP,
              progress=None, modes=None, step_mode=None) -> LinearRun:
    """Integrate ``dde`` for a batch of delays.

    Parameters
    ----------
    x0: (N,) state at t0.
    history: callable ``history(times) -> (values, derivatives)``, each (len(times), N): the
        state before t0 (e.g. x = 1: ``lambda t: (np.ones((len(t), N)), np.zeros(...))``).
    grid_h, t_end: step and end time [s].
    taus: (S, K) constant delays of the terms per scenario [s] (K: the terms of `union_terms`
        of the modes), which replace a time-varying term's tau(t) too; default the
        system's own (one scenario), where a time-varying term reads ``tau_t``.
    tau_t: callable ``tau_t(times) -> values`` of tau(t) [s] for the time-varying terms.
    qd: callable ``qd(times) -> (values, derivatives)``, each (len(times), n): the reference
        in the forcing (needed when ``dde.forcing`` is not empty).
    modes, step_mode: a switching system (`delaystab.model.switching`): the `LinearDDE` of every
        mode (default: ``dde`` alone) and the mode of every step, (n_steps + 1,) int64
        (`delaystab.model.switching.schedule`; default mode 0 throughout). The terms of all modes
        are matched by delay (a delay a mode lacks has B = 0 there).
    """
    modes = tuple(modes) if modes else (dde,)
    delays = union_terms(modes)
    K = len(delays)
    N = dde.n_states
    varying = np.array([d.varying for d in delays], dtype=np.bool_)
    if taus is None:
        taus = np.array([[np.nan if d.varying else d.max for d in delays]])
    else:                  # the scenarios' constant delays replace tau(t) too
        varying[:] = False
    taus = np.array(taus, dtype=float)
    taus = taus.reshape(-1, K) if K else taus.reshape(max(1, len(taus)), 0)
    n_steps = int(round((t_end - t0) / grid_h))
    # the longest delay sets the history; a time-varying one is bounded by its max
    longest = max([float(np.nanmax(taus)) if taus.size and not np.all(np.isnan(taus)) else 0.0]
                  + [d.max for d in delays if d.varying])
    grid = Grid(t0, grid_h, n_steps, integrator.history_nodes_for(longest, grid_h), record_every)
    times = grid.table_times
    J = len(times)
    tau_table = np.zeros((J, K))
    if varying.any():
        values = np.asarray(tau_t(times), dtype=float)
        tau_table[:, varying] = values[:, None]
    term_of = {d: k for k, d in enumerate(delays)}
    keys = []                           # the forcing terms: the index of their delay, -1 none
    for mode in modes:
        for f in mode.forcing:
            key = -1 if f.delay is None or f.tau == 0 else term_of[f.delay]
            if key not in keys:
                keys.append(key)
    nq = next((f.F.shape[1] for m in modes for f in m.forcing), 1)
    A = np.zeros((len(modes), N, N))
    B = np.zeros((len(modes), K, N, N))
    F = np.zeros((len(modes), len(keys), N, nq))
    for i, mode in enumerate(modes):
        A[i] = mode.A
        for t in mode.terms:
            B[i, term_of[t.delay]] += t.B             # terms of one delay: summed
        for f in mode.forcing:
            F[i, keys.index(-1 if f.delay is None or f.tau == 0 else term_of[f.delay])] = f.F
    if keys:
        q_values, q_derivs = qd(times)
    else:
        q_values = q_derivs = np.zeros((J, nq))
    step_mode = (np.zeros(n_steps + 1, dtype=np.int64) if step_mode is None
                 else np.ascontiguousarray(step_mode, dtype=np.int64))
    if step_mode.shape != (n_steps + 1,) or step_mode.min() < 0 or step_mode.max() >= len(modes):
        raise ValueError(f"step_mode must be (n_steps + 1,) = ({n_steps + 1},) mode indices")
    node_times = t0 - grid.history_nodes * grid_h + np.arange(grid.history_nodes + 1) * grid_h
    Hy, Hd = history(node_times)
    x0 = np.broadcast_to(np.asarray(x0, dtype=float), (taus.shape[0], N))
    params = (A, B, varying, np.ascontiguousarray(np.nan_to_num(taus)), tau_table, F,
              np.array(keys, dtype=np.int64), np.ascontiguousarray(q_values),
              np.ascontiguousarray(q_derivs), step_mode)
    out = integrator.run(compiled_loop(), x0, (Hy, Hd), params, grid, n_channels=N, n_aux=N,
                         work=(2, max(N, nq), 1, 1), blowup=blowup, progress=progress)
    taus_out = taus.copy()
    taus_out[:, varying] = np.nan
    return LinearRun(out.t, out.x, out.aux, taus_out, out.status, dde.state_labels, grid)
