"""The result of a simulation: arrays per scenario, summaries, and their files.

Arrays are ordered (scenario, time, agent, joint), agents in the order of the file's
``agents``. A run of a linear DDE fills q = q_d + zeta and q' = q_d' + zeta' from the error
state and leaves u and s NaN; a raw DDE's state x is one "agent" named ``x``.
"""

from __future__ import annotations

import csv
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..jsonio import jsonable
from ..status import SimulationStatus
from ..presentation.wording import count

KINDS = ("closed-loop", "linear-error-dde", "linear-dde")


@dataclass(frozen=True, eq=False)
class SimulationResult:
    """A batch of S time-domain runs (S = 1 without a sweep).

    Attributes
    ----------
    name, kind: the file's title; ``closed-loop`` (the full nonlinear arms),
        ``linear-error-dde`` (a network's sliding-phase error DDE) or ``linear-dde`` (a raw
        system).
    agents, dof: names in state order; joints per agent.
    t: (R,) recording times [s].
    q, dq: (S, R, p, n) joint positions [rad] and velocities [rad/s].
    u, s: (S, R, p, n) applied control torques [N m] (after saturation, without external
        torques) and sliding variables; NaN for linear runs.
    q_d, dq_d: (R, n) the reference and its derivative.
    tau: (S,) each scenario's tau [s], or None when the file's own delays were used; what it
        is says ``tau_is``: the largest delay, all link delays scaled together
        (`delaystab.model.delay_ray`), or every link's delay (``uniform_tau``).
    blowup_step: (S,) -1 when the run reached t_end, else the step at which it blew up.
    dt: the step [s]; law: the control law (closed loop); seconds: wall-clock times.
    switching: a switching network's run (`delaystab.model.switching`): the signal in words and
        the instants [s] at which the graph switched, with the mode from each on; else None.
    tau_is: what ``tau`` is, in words (`delaystab.model.delay_ray.RAY` or ``UNIFORM``); None
        without a tau.
    link_delays: (S, K) each scenario's distinct link delays [s] (along the ray: the file's
        distinct delays times the scenario's factor), or None without a tau.
    limits: URDF arms (`delaystab.sim.rigid_body`): per scenario, a
        `delaystab.robots.limits.LimitRecord` of the torque saturation and the joint-limit
        violations (JSON ``limits``); None for the link-table arms and linear runs.
    dynamics: URDF arms: what moved them, ``pinocchio``, ``mujoco`` or ``mujoco (ideal)``
        (JSON ``dynamics``); None otherwise.
    reaching: URDF/MJCF arms whose file has a ``robot.reaching`` section: the reaching
        condition's estimate (`delaystab.robots.reaching.ReachingEstimate`, JSON
        ``reaching``; an estimate, never a proof); else None.
    """

    name: str
    kind: str
    agents: tuple[str, ...]
    dof: int
    t: np.ndarray
    q: np.ndarray
    dq: np.ndarray
    u: np.ndarray
    s: np.ndarray
    q_d: np.ndarray
    dq_d: np.ndarray
    tau: np.ndarray | None
    blowup_step: np.ndarray
    dt: float
    law: str | None = None
    seconds: dict = field(default_factory=dict)
    switching: dict | None = None
    tau_is: str | None = None
    link_delays: np.ndarray | None = None
    limits: tuple | None = None
    dynamics: str | None = None
    blowup_bound: float = 1e6
    reaching: object | None = None

    def __repr__(self) -> str:
        runs = count(self.n_scenarios, "run")
        blew = int(np.count_nonzero(self.blew_up))
        return (f"SimulationResult({self.name!r}, {self.kind}, {count(len(self.agents), 'agent')} x "
                f"{count(self.dof, 'joint')}, {runs}, t = {self.t[0]:g} .. {self.t[-1]:g} s, "
                f"{len(self.t)} records" + (f", {blew} blew up" if blew else "") + ")")

    @property
    def n_scenarios(self) -> int:
        return self.q.shape[0]

    @property
    def zeta(self) -> np.ndarray:
        """(S, R, p, n) tracking errors q_i - q_d (eq. 7)."""
        return self.q - self.q_d[None, :, None, :]

    @property
    def blew_up(self) -> np.ndarray:
        """(S,) whether each run was stopped by a blow-up."""
        return self.blowup_step >= 0

    @property
    def status(self) -> SimulationStatus:
        """COMPLETED when every run reached t_end, BLEW_UP when one left the state bound."""
        return SimulationStatus.of(not bool(self.blew_up.any()))

    @property
    def ok(self) -> bool:
        """``status.ok`` (exit 0)."""
        return self.status.ok

    def blowup_time(self, scenario: int = 0) -> float | None:
        """The time [s] at which scenario's state left the bound, or None."""
        k = int(self.blowup_step[scenario])
        return None if k < 0 else k * self.dt

    def blowup_notes(self) -> list[str]:
        """One line per run that blew up: when, and what the outputs after it are."""
        out = []
        for b in np.flatnonzero(self.blowup_step >= 0):
            where = "" if self.tau is None else f"tau = {self.tau[b]:g} s: "
            out.append(f"{where}the run blew up at t = {self.blowup_time(b):.6g} s (a state "
                       f"left |x| <= {self.blowup_bound:g} or became NaN); outputs after that "
                       "are NaN. A smaller --dt helps if the integration, not the system, is "
                       "unstable")
        return out

    @staticmethod
    def check_path(path) -> Path:
        """``path`` if `save` can write it (.npz or .csv), else `SpecError` (``--out``)."""
        path = Path(path)
        if path.suffix not in (".npz", ".csv"):
            from ..errors import SpecError
            raise SpecError(f"the output must end in .npz or .csv, got {str(path)!r}",
                            key="--out")
        return path

    def disagreement(self, scenario: int | None = None) -> np.ndarray:
        """(S, R), or (R,) for one scenario: max over agents of |q_i - mean_j q_j|
        (Euclidean over joints) [rad]; zero when the robots are synchronised."""
        q = self.q if scenario is None else self.q[scenario]
        dev = q - q.mean(axis=-2, keepdims=True)
        return np.linalg.norm(dev, axis=-1).max(axis=-1)

    def mean_error(self) -> np.ndarray:
        """(S, n) the mean tracking error over agents at the last recorded time [rad]. Once
        the robots agree and the reference stops moving it is the common offset that the
        consensus mode leaves, which depends on the history before t = 0; with a moving
        reference it also holds the delay's tracking lag."""
        return self.zeta[:, -1].mean(axis=1)

    def summary(self, scenario: int = 0) -> dict:
        """Numbers of one scenario: final and peak errors, disagreement, torques."""
        z = self.q[scenario] - self.q_d[:, None, :]
        finite = np.isfinite(z).all(axis=(1, 2))
        last = int(np.flatnonzero(finite)[-1]) if finite.any() else 0
        tail = self.t >= self.t[last] - max(1.0, 0.1 * (self.t[last] - self.t[0]))
        tail &= finite
        dis = self.disagreement(scenario)
        out = {
            "t_end": float(self.t[last]),
            "blew_up_at": self.blowup_time(scenario),
            "max_tracking_error": float(np.nanmax(np.abs(z))),
            "final_tracking_error": {a: np.abs(z[last, i]).tolist()
                                     for i, a in enumerate(self.agents)},
            "tail_tracking_error": float(np.nanmax(np.abs(z[tail]))) if tail.any() else None,
            "final_disagreement": float(dis[last]),
            "tail_disagreement": float(np.nanmax(dis[tail])) if tail.any() else None,
            "mean_error": z[last].mean(axis=0).tolist(),
        }
        if self.kind == "closed-loop":
            out["max_torque"] = {a: float(np.nanmax(np.abs(self.u[scenario, :, i])))
                                 for i, a in enumerate(self.agents)}
            out["final_sliding_variable"] = float(np.nanmax(np.abs(self.s[scenario, last])))
        return out

    def plot(self, ax=None, *, panel: str | None = None, joint: int = 0, scenario: int = 0,
             figure=None):
        """Draw the run (`delaystab.sim.plots`), over t [s].

        Without ``ax``: the figure ``delaystab simulate --plot`` writes (`plots.overview`),
        returned as a `delaystab.presentation.plotting.Plot`: per joint, the robots'
        positions [rad] against q_d, their velocities [rad/s] and their torques [N m] (a
        linear run: zeta = q - q_d [rad]); below, the disagreement max_i |q_i - mean_j q_j|
        [rad] (several agents) and the tracking error max_i |q_i - q_d| [rad], each on a
        log scale when it decays; a switching run's switch instants marked. A sweep of
        delays: the disagreement of every run coloured by tau [s], with its colour bar. It
        goes on ``figure`` when given, else where `delaystab.presentation.plotting` says
        (pyplot's current figure when pyplot is in use, else a new figure without pyplot,
        which a notebook shows).

        With ``ax`` (a matplotlib Axes): one ``panel`` there, returning ``ax``:
        ``positions``, ``velocities`` or ``torques`` of joint ``joint`` (0-based),
        ``disagreement`` (a sweep: every run's) or ``tracking``; default ``disagreement``
        for a sweep, else ``tracking``. ``scenario``: which run of a sweep (0-based).
        """
        from . import plots
        if ax is None:
            return plots.overview(self, scenario, figure=figure)
        panel = panel or ("disagreement" if self.n_scenarios > 1 else "tracking")
        if panel in ("positions", "velocities", "torques"):
            return getattr(plots, panel)(self, joint, ax, scenario)
        if panel == "disagreement":
            return plots.disagreement(self, ax) if self.n_scenarios > 1 else \
                plots.spread(self, ax, scenario)
        if panel == "tracking":
            return plots.tracking(self, ax, scenario)
        raise ValueError("panel is one of positions, velocities, torques, disagreement, "
                         f"tracking; got {panel!r}")

    def to_json(self) -> dict:
        """A summary as plain JSON data (not the arrays: `save` writes those), through
        `delaystab.jsonio` (a blown-up run's NaN numbers are null)."""
        return jsonable({
            "ok": self.ok, "status": str(self.status), "name": self.name, "kind": self.kind, "law": self.law,
            "agents": list(self.agents), "dof": self.dof, "dt": self.dt,
            "records": len(self.t), "scenarios": self.n_scenarios,
            "tau": None if self.tau is None else self.tau.tolist(),
            "tau_is": self.tau_is,
            "link_delays": None if self.link_delays is None else self.link_delays.tolist(),
            "run_status": ["blew up" if k >= 0 else "reached t_end" for k in self.blowup_step],
            "runs": [self.summary(k) for k in range(self.n_scenarios)],
            "seconds": dict(self.seconds),
            **({} if self.switching is None else {"switching": self.switching}),
            **({} if self.limits is None else
               {"dynamics": self.dynamics, "limits": [r.to_json() for r in self.limits]}),
            **({} if self.reaching is None else {"reaching": self.reaching.to_json()}),
        })

    def to_text(self) -> str:
        """What ``delaystab simulate`` prints: the run, the errors per agent (one run) or one
        line per delay (a sweep) [rad, N m, s], and the time taken."""
        result = self
        lines = []
        what = {"closed-loop": f"closed loop of the arms, {result.law} law",
                "linear-error-dde": "linear error DDE (sliding phase)",
                "linear-dde": "raw linear DDE, history x = 1"}[result.kind]
        if result.dynamics:
            what += f", rigid arms (URDF or MJCF) moved by {result.dynamics}"
        lines.append(f"{result.name}: {what}")
        lines.append(f"  {count(len(result.agents), 'agent')} x {count(result.dof, 'joint')}, t = {result.t[0]:g} .. "
                     f"{result.t[-1]:g} s, dt = {result.dt:g} s, {len(result.t)} records")
        if result.switching is not None:
            sw = result.switching
            lines.append(f"  switching graphs: {sw['signal']}; {len(sw['times']) - 1} switches, "
                         "modes in force: " + " ".join(str(m) for m in sw["modes"][:12])
                         + (" ..." if len(sw["modes"]) > 12 else ""))
        if result.n_scenarios == 1:
            sm = result.summary(0)
            if result.tau is not None:
                lines.append(f"  tau = {result.tau[0]:g} s: {result.tau_is}"
                             + self._links_text(0))
            label = "x" if result.kind == "linear-dde" else "zeta = q - q_d"
            lines.append(f"  {'agent':<8} {'max |' + label + '|':>22}  final |{label}| per joint")
            z = result.q[0] - result.q_d[:, None, :]
            for i, a in enumerate(result.agents):
                final = " ".join(f"{v:.4g}" for v in sm["final_tracking_error"][a])
                lines.append(f"  {a:<8} {np.nanmax(np.abs(z[:, i])):>22.4g}  {final}")
            if "max_torque" in sm:
                torques = ", ".join(f"{a} {v:.4g}" for a, v in sm["max_torque"].items())
                lines.append(f"  max |u| [N m]: {torques}")
                lines.append(f"  final max |s|: {sm['final_sliding_variable']:.3g}")
            if len(result.agents) > 1:
                lines.append("  final disagreement max_i |q_i - mean q|: "
                             f"{sm['final_disagreement']:.4g} rad")
                offset = " ".join(f"{v:.4g}" for v in sm["mean_error"])
                lines.append(f"  mean zeta over agents at t_end: {offset}")
        else:
            lines.append(f"  sweep over {result.n_scenarios} values of tau: {result.tau_is}")
            lines.append(f"  {'tau [s]':>9} {'status':>10} {'tail max |zeta|':>16} "
                         f"{'tail disagreement':>18}")
            for b in range(result.n_scenarios):
                sm = result.summary(b)
                status = "to t_end" if result.blowup_step[b] < 0 else f"t={sm['blew_up_at']:.3g}"
                tail_z = sm["tail_tracking_error"]
                tail_d = sm["tail_disagreement"]
                lines.append(f"  {result.tau[b]:>9.4g} {status:>10} "
                             f"{tail_z if tail_z is None else format(tail_z, '.4g'):>16} "
                             f"{tail_d if tail_d is None else format(tail_d, '.4g'):>18}")
        if result.limits is not None:
            if result.n_scenarios == 1:
                lines += result.limits[0].lines()
            else:
                hit = [f"{result.tau[b]:.4g} s" if result.tau is not None else f"run {b + 1}"
                       for b, r in enumerate(result.limits) if r.saturated]
                lines.append("  limits: torques saturate in " + ", ".join(hit)
                             if hit else "  limits: no run's torques saturate")
        if result.reaching is not None:
            lines += result.reaching.lines()
        sec = result.seconds
        simulated = (result.t[-1] - result.t[0]) * result.n_scenarios
        rtf = simulated / sec["integrate"] if sec.get("integrate") else float("inf")
        if sec.get("compiled"):
            lines.append(f"  integration {sec.get('integrate', 0):.3g} s, including numba's "
                         "compilation of the loop (its first run; later runs load it from the "
                         "cache)")
        else:
            lines.append(f"  compilation {sec.get('compile', 0):.3g} s, integration "
                         f"{sec.get('integrate', 0):.3g} s (real-time factor {rtf:.3g})")
        return "\n".join(lines)

    def _links_text(self, scenario: int) -> str:
        """" (link delays 0.0833, 0.25, 0.5 s)" when the scenario's links differ, else ""."""
        if self.link_delays is None or len(set(self.link_delays[scenario].tolist())) < 2:
            return ""
        return (" (link delays " + ", ".join(f"{v:.4g}" for v in self.link_delays[scenario])
                + " s)")

    # ------------------------------------------------------------------ files
    def arrays(self) -> dict:
        """The arrays of ``run.npz``: t (R,), q, dq, u, s (R, p, n) and q_d (R, n); with a
        sweep a leading scenario axis and tau (S,)."""
        sweep = self.tau is not None and len(self.tau) > 1
        pick = (lambda a: a) if sweep else (lambda a: a[0])
        out = {"t": self.t, "q": pick(self.q), "dq": pick(self.dq), "u": pick(self.u),
               "s": pick(self.s), "q_d": self.q_d, "agents": np.array(self.agents),
               "blowup_step": self.blowup_step}
        if self.tau is not None:
            out["tau"] = self.tau
        return out

    def save(self, path) -> Path:
        """Write ``.npz`` (`arrays`) or ``.csv`` (one row per time, and per scenario with a
        sweep: columns tau, t, q_d*, then agent.q*, agent.dq*, agent.u*, agent.s*)."""
        path = self.check_path(path)
        if path.suffix == ".npz":
            np.savez(path, **self.arrays())
        else:
            self._save_csv(path)
        return path

    def _save_csv(self, path: Path) -> None:
        n = self.dof
        sweep = self.tau is not None
        header = (["tau"] if sweep else []) + ["t"] + [f"q_d{k + 1}" for k in range(n)]
        for name in ("q", "dq", "u", "s"):
            header += [f"{a}.{name}{k + 1}" for a in self.agents for k in range(n)]
        with path.open("w", newline="") as fh:
            w = csv.writer(fh)
            w.writerow(header)
            for b in range(self.n_scenarios):
                block = [self.t[:, None], self.q_d]
                for arr in (self.q, self.dq, self.u, self.s):
                    block.append(arr[b].reshape(len(self.t), -1))
                rows = np.concatenate(block, axis=1)
                for row in rows:
                    cells = [f"{v:.10g}" for v in row]
                    w.writerow(([f"{self.tau[b]:.10g}"] if sweep else []) + cells)
