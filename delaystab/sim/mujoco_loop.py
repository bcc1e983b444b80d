"""The networked SMC arms in closed loop with MuJoCo as the plant (``simulate --engine
mujoco``): a second, independent physics engine for URDF arms.

The controllers are those of `delaystab.sim.rigid_body_compiled` (the same law, delays,
channels, measurements and clipping, compiled: `rigid_body_compiled.control_step`, whose model
of the arm is the Pinocchio model's); the arms are one MuJoCo model holding all p arms, built
from the same URDFs (`delaystab.robots.mujoco_model.team`), moved by one MuJoCo RK4 step per
time step with the joint torques u + tau_ext held over the step (a digital controller at
the run's step dt). At every step t_k the loop reads the arms' state from MuJoCo, evaluates
the controllers (the neighbours' delayed samples come from the dense cubic-Hermite history
of the states read, as in `delaystab.sim.integrator`, with the accelerations MuJoCo computes
as the nodes' derivatives), applies the torques, steps the engine (``mj_forward`` then
``mj_RungeKutta``: what ``mj_step`` does with the RK4 integrator, the forward pass's
accelerations kept), and integrates the controllers' states I' = zeta2 by the rectangle rule.

Against the Pinocchio run (RK4 of the whole loop, torques evaluated at every stage) the
holds are first-order: the difference of the trajectories is O(dt) (tests/robots checks
that it halves when dt does, with MuJoCo's ``ideal`` model). Without ``ideal`` MuJoCo keeps
the URDF's joint damping, friction and stops, which the analyses do not model.
"""

from __future__ import annotations

import numpy as np

from ..errors import SpecError
from ..robots import mujoco_model
from . import rigid_body_compiled


def engines(net, setup, *, ideal: bool = False):
    """The `delaystab.robots.mujoco_model.MujocoTeam` of ``net``'s arms (one model)."""
    arms = setup.robot.arms(net.agents)
    if len({arm.gravity for arm in arms}) > 1:
        raise SpecError("--engine mujoco: the arms must share one gravity (one MuJoCo model)",
                        file=net.file, key="robot.gravity")
    return mujoco_model.team([arm.body for arm in arms], arms[0].gravity,
                             setup.simulation.dt, ideal=ideal, file=net.file)


class MujocoPlant:
    """The arms as MuJoCo moves them (``team``: `engines`): the ``plant`` of
    `delaystab.sim.rigid_body.integrate`."""

    def __init__(self, team):
        self.team = team

    def integrate(self, net, setup, arms, *, taus=None, seeds=None, progress=None):
        """`delaystab.sim.rigid_body.integrate` with MuJoCo moving the arms."""
        why = rigid_body_compiled.unsupported(arms)
        if why:
            raise SpecError(f"--engine mujoco: the controllers cannot run on this arm ({why})",
                            file=net.file, key="robot")
        run = rigid_body_compiled.Batch(net, setup, arms, taus=taus, seeds=seeds)
        S = run.x.shape[0]
        total = S * (run.grid.n_steps + 1)
        for b in range(S):
            def report(k, b=b):
                if progress is not None:
                    progress((b * (run.grid.n_steps + 1) + k) / total)
            run.status[b] = self._one(run, b, report)
        if progress is not None:
            progress(1.0)
        return run.result()

    def _one(self, run, b, report) -> int:
        """Scenario b of ``run`` (a `rigid_body_compiled.Batch`); returns -1, or the step at
        which the state left |x| <= blowup."""
        mj = mujoco_model.mujoco()
        step = rigid_body_compiled.module().control_step
        model = self.team.model
        qpos, dof = np.concatenate(self.team.qpos), np.concatenate(self.team.dof)
        g = run.grid
        h, Lh, rec = g.h, g.history_nodes, g.record_every
        NX = run.x.shape[1]
        NC = run.Y.shape[2]
        pn = NC // 2
        L = run.Y.shape[1]
        Y, D = run.Y[b], run.D[b]
        count, first, last, worst = (a[b] for a in run.arrays)
        d = mj.MjData(model)
        xb = run.x[b].copy()
        d.qpos[qpos] = xb[:pn]
        d.qvel[dof] = xb[pn:NC]
        dx, aux, cmd, torque = np.empty(NX), np.empty(NC), np.empty(NC), np.empty(pn)
        applied = np.zeros(model.nv)
        every = max(1, g.n_steps // 100)
        for k in range(g.n_steps + 1):
            step(b, k, h, g.t0, Lh, xb, Y, D, run.Hy, run.Hd, run.params, run.free, *run.work,
                 dx, aux, cmd, torque, *run.limits, count, first, last, worst)
            applied[dof] = torque
            d.qfrc_applied[:] = applied
            mj.mj_forward(model, d)
            slot = k % L
            D[slot, :pn] = xb[pn:NC]
            D[slot, pn:] = d.qacc[dof]
            if k % rec == 0:
                run.out_x[b, k // rec] = xb
                run.out_aux[b, k // rec] = aux
            if k == g.n_steps:
                break
            mj.mj_RungeKutta(model, d, 4)
            xb[:pn] = d.qpos[qpos]
            xb[pn:NC] = d.qvel[dof]
            xb[NC:] += h * dx[NC:]
            Y[(k + 1) % L] = xb[:NC]
            if not np.all(np.abs(xb) <= run.blowup):
                return k + 1
            if k % every == 0:
                report(k)
        return -1
