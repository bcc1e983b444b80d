"""`simulate`: a network file (or a raw DDE) in the time domain, one run or a batch.

A network with a ``robot`` section runs the full nonlinear closed loop
(`delaystab.sim.closed_loop`; URDF arms: `delaystab.sim.rigid_body`, on Pinocchio's
dynamics, their torques clipped at the URDF's effort limits); ``linear=True``, or a network without robots, runs its
sliding-phase error DDE (`delaystab.derive`) on the same integrator, with the same
reference, initial offsets and history, so the two can be laid over each other. A raw
linear DDE runs from the constant history x = 1 (the usual test initial function).

A network's run is described by its typed setup (`delaystab.model.setup.Setup`, read and
checked by `delaystab.spec.network_file.load`); another run is a `dataclasses.replace` of it given as
``simulate(network, setup)``. Times are in seconds, angles in rad, torques in N m.

Size: about 400 lines: one entry point whose options (delays along the ray, uniform delays,
sweeps, seeds, raw systems, linear runs, link-table and URDF arms) are checked here once.
"""

from __future__ import annotations

import dataclasses
import time
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
import sympy as sp

from ..model.delay import Delay
from ..model.exact_numbers import exact_value
from ..errors import SpecError
from ..model.expression import TIME
from ..model.raw_system import RawSystem
from . import signals
from .result import SimulationResult
from ..model.setup import Settings, Setup
from ..model.switching import SwitchingNetwork, graphs

if TYPE_CHECKING:
    from ..model.network import Network

#: what moves URDF arms (``engine``): Pinocchio's forward dynamics, or MuJoCo
ENGINES = ("pinocchio", "mujoco")

# `delaystab.spec.network_file` and the numba loops (closed_loop, compiled, linear_dde) are imported on
# first use: `delaystab.model.network` imports this package (for `Setup`), and loading a file must
# not import numba.


def simulate(source, setup: Setup | None = None, *, tau: float | None = None, sweep=None,
             uniform_tau: float | None = None, seeds=None, linear: bool = False,
             t_end: float | None = None, dt: float | None = None, record_dt: float | None = None,
             values: dict | None = None, progress=None, state=None,
             system=None, engine: str = "pinocchio", ideal: bool = False) -> SimulationResult:
    """Simulate a network file, a `Network` or a `RawSystem`.

    Parameters
    ----------
    setup: the run's `delaystab.model.setup.Setup` (robot, controller, reference, initial
        state, disturbances, settings); default None: the network's own (``source.setup``).
        Vary a run with ``dataclasses.replace(network.setup, ...)``.
    tau: the largest delay [s], all link delays scaled together (`delaystab.model.delay_ray`: each
        delay c_k of the file, a time-varying one's upper bound, becomes the constant
        tau c_k / max_k c_k; what exact, certify, validate and sweep mean by tau). On a file
        with one delay value, every link's delay is tau.
    sweep: largest delays [s] as ``tau``, one scenario each (a batch).
    uniform_tau: one constant delay [s] for every link instead (the file's delays replaced).
    seeds: noise seeds, one scenario each (Monte-Carlo runs of measurement noise).
    linear: integrate the linear error DDE instead of the arms.
    t_end, dt, record_dt: override the file's ``simulation`` values [s].
    values: values of the file's parameters (``{"a": 2}``, like ``--set``).
    progress: called with the fraction done.
    state: a raw system's initial state, held constant over the history (default all ones).
    engine: what moves URDF arms: ``pinocchio`` (RK4 on Pinocchio's forward dynamics, the
        reference) or ``mujoco`` (MuJoCo's own step, `delaystab.sim.mujoco_loop`).
    ideal: with ``mujoco``: without the URDF's joint damping, friction and stops.
    system: the `LinearDDE` of ``source`` (its ``numeric()``, at the file's delays) when
        already derived: a linear run integrates it, at the run's delays along the ray,
        instead of deriving the file again (not for a switching network or ``uniform_tau``,
        whose terms merge; default None: derived here).

    Raises `SpecError` for bad input (options, a setup that does not fit the network).
    """
    from ..spec import network_file as specs
    from . import closed_loop, compiled
    if isinstance(source, (str, Path)):
        source = specs.load(source)
    source = specs.with_values(source, values or {})
    missing = specs.parameters(source)
    if missing:
        raise SpecError(f"parameters {', '.join(missing)} need values to simulate (use --set "
                        f"{missing[0]}=VALUE)", file=source.file)
    if state is not None and not isinstance(source, RawSystem):
        raise SpecError("state is a raw system's initial state; a network starts from its "
                        "setup's initial section", key="state")
    given = [k for k, v in (("--tau", tau), ("--sweep-tau", sweep),
                            ("--uniform-tau", uniform_tau)) if v is not None]
    if len(given) > 1:
        raise SpecError(f"give one of --tau, --sweep-tau and --uniform-tau, not "
                        f"{' and '.join(given)}", key=given[1])
    taus = None
    if tau is not None:
        taus = np.array([_delay(tau, "--tau")])
    if uniform_tau is not None:
        taus = np.array([_delay(uniform_tau, "--uniform-tau")])
    if sweep is not None:
        taus = np.array([_delay(v, "--sweep-tau") for v in np.atleast_1d(sweep)])
        if taus.size == 0:
            raise SpecError("the sweep is empty", key="--sweep-tau")
    if seeds is not None:
        seeds = np.atleast_1d(np.asarray(seeds, dtype=np.int64))
        if taus is not None and len(taus) == 1:
            taus = np.repeat(taus, len(seeds))
    # the scenarios' delays: (S, distinct delays of the file) along the ray, or uniform
    uniform = uniform_tau is not None
    batch = None if taus is None else _scenario_delays(source, taus, uniform, given[0])
    if isinstance(source, RawSystem):
        if setup is not None:
            raise SpecError("a raw linear DDE has no simulation setup", file=source.file)
        return _raw(source, taus, t_end, dt, record_dt, progress, state, batch, system)
    setup = _for_run(source, source.setup if setup is None else setup, t_end, dt, record_dt,
                     constant_tau=taus is not None)
    if isinstance(source, SwitchingNetwork) and setup.disturbances.dropouts:
        raise SpecError("dropouts on a switching network are not simulated (a link's losses "
                        "would differ from one mode's copy of it to the other's)",
                        file=source.file, key="disturbances", line=setup.line("disturbances"))
    if engine not in ENGINES:
        raise SpecError(f"unknown engine {engine!r} (expected one of: {', '.join(ENGINES)})",
                        key="--engine")
    if (engine != "pinocchio" or ideal) and (linear or not setup.has_robots
                                             or not setup.robot.rigid):
        raise SpecError(f"--engine {engine}{' --ideal' if ideal else ''} moves URDF arms (robot: "
                        "{urdf: FILE} or {model: NAME}); this run has none", file=source.file,
                        key="--engine")
    if ideal and engine != "mujoco":
        raise SpecError("--ideal is an option of --engine mujoco", key="--ideal")
    if linear or not setup.has_robots:
        if setup.disturbances.communication:
            raise SpecError("dropout/sampled communication is simulated with the arms only "
                            "(not with linear=True, the linear error DDE)", file=source.file,
                            key="disturbances", line=setup.line("disturbances"))
        return _linear(source, setup, taus, progress, batch, system)
    start = time.perf_counter()
    edge_taus = None if batch is None else batch.of(
        [float(e.delay.nominal) for g in graphs(source) for e in g.edges])
    limits = dynamics = reaching = None
    if setup.robot.rigid:               # URDF arms: Pinocchio's dynamics (`rigid_body`)
        from . import rigid_body
        arms = rigid_body.models(source, setup)                # the models, timed apart
        plant, dynamics = None, "pinocchio"
        if engine == "mujoco":
            from . import mujoco_loop
            plant = mujoco_loop.MujocoPlant(mujoco_loop.engines(source, setup, ideal=ideal))
            dynamics = "mujoco (ideal)" if ideal else "mujoco"
        cached, built = True, time.perf_counter()
        run, limits = rigid_body.integrate(source, setup, arms, taus=edge_taus, seeds=seeds,
                                           progress=progress, plant=plant)
    else:
        cached = compiled.has_machine_code(closed_loop.compiled_loop(source.dof))
        built = time.perf_counter()
        run = closed_loop.integrate(source, setup, taus=edge_taus, seeds=seeds,
                                    progress=progress)
    done = time.perf_counter()
    if setup.robot.rigid:               # the reaching estimate, when the file asks for it
        from ..robots import reaching as reaching_estimate
        reaching = reaching_estimate.of_file(source, setup)
    p, n = len(source.agents), source.dof
    S, R = run.x.shape[:2]
    x = run.x.reshape(S, R, 3, p, n)
    aux = run.aux.reshape(S, R, 2, p, n)
    qd, dqd = signals.tabulate(setup.reference.expressions(n), run.t, derivatives=1)
    return SimulationResult(
        name=source.name, kind="closed-loop", agents=source.agents, dof=n, t=run.t,
        q=x[:, :, 0], dq=x[:, :, 1], u=aux[:, :, 0], s=aux[:, :, 1], q_d=qd, dq_d=dqd,
        tau=taus, blowup_step=run.status, dt=setup.simulation.dt, law=setup.controller.law,
        blowup_bound=setup.simulation.blowup,
        seconds={"compile": built - start, "integrate": done - built, "compiled": not cached},
        switching=_switching_record(source, setup.simulation), limits=limits, dynamics=dynamics,
        reaching=reaching, **_tau_record(batch))


def _for_run(net: Network, setup: Setup, t_end, dt, record_dt, constant_tau: bool) -> Setup:
    """The setup with the run's times (command-line values [s] take precedence), checked
    against the network and the run (``constant_tau``: every delay is replaced by a
    constant, so no tau(t) is needed)."""
    problem = setup.problem(net.agents, net.dof)
    if problem:
        raise SpecError(problem[1], file=net.file, key=problem[0])
    given = {}
    for k, v in (("t_end", t_end), ("dt", dt), ("record_dt", record_dt)):
        if v is not None:
            if not (isinstance(v, (int, float)) and np.isfinite(v) and v > 0):
                raise SpecError(f"must be a positive number, got {v!r}",
                                key=f"--{k.replace('_', '-')}")
            given[k] = float(v)
    st = dataclasses.replace(setup.simulation, **given)
    problem = st.problem()
    if problem:
        key = f"simulation.{problem[0]}"
        raise SpecError(problem[1], file=net.file, key=key,
                        line=None if problem[0] in given else setup.line(key))
    varying = [e for g in graphs(net) for e in g.edges if e.delay.varying]
    if varying and not constant_tau:
        if st.tau is None:
            raise SpecError(f"missing: edge {varying[0].label} has a time-varying delay "
                            f"({varying[0].delay.label()}); give tau(t), an expression of t "
                            "within those bounds, e.g. simulation: {tau: \"0.2 + 0.1*sin(t)\"}",
                            file=net.file, key="simulation.tau",
                            line=setup.line("simulation"))
        problem = st.tau_problem(varying)
        if problem:
            raise SpecError(problem, file=net.file, key="simulation.tau",
                            line=setup.line("simulation.tau"))
    return dataclasses.replace(setup, simulation=st)


def _step_mode(net: Network, st: Settings) -> np.ndarray | None:
    """The mode of every step of a switching network's run (`delaystab.model.switching.schedule`
    of ``simulation.switching``; None: no modes; mode 0 throughout without a signal)."""
    if not isinstance(net, SwitchingNetwork):
        return None
    from ..model.switching import schedule
    return schedule(st.switching, len(net.modes), st.t_end, st.dt)


def _switching_record(net: Network, st: Settings) -> dict | None:
    """What a result says of a switching run: the signal and the instants [s] at which the
    graph switched, with the mode in force from each (`delaystab.model.switching.switch_times`)."""
    if not isinstance(net, SwitchingNetwork):
        return None
    from ..model.switching import SwitchingSignal, switch_times
    if st.switching is None:
        return {"signal": "none (mode 0 throughout)", "times": [0.0], "modes": [0]}
    times, modes = switch_times(st.switching, len(net.modes), st.t_end, st.dt)
    signal: SwitchingSignal = st.switching
    return {"signal": signal.describe(), "times": times.tolist(), "modes": modes.tolist()}


def _delay(value, key) -> float:
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise SpecError(f"expected a delay in seconds, got {value!r}", key=key) from None
    if not np.isfinite(v) or v < 0:
        raise SpecError(f"a delay must be a finite non-negative number, got {value!r}", key=key)
    return v


@dataclasses.dataclass(frozen=True)
class _Delays:
    """The scenarios' delays: ``taus`` (S,) as given [s] and, along the ray, their factors
    (S,) over the file's distinct delays ``nominal`` [s] (`delaystab.model.delay_ray`); ``uniform``:
    every link at ``taus``."""

    taus: np.ndarray
    uniform: bool
    factors: np.ndarray | None
    nominal: tuple[float, ...]
    words: str

    def of(self, nominal) -> np.ndarray:
        """(S, len(nominal)) the scenarios' constant delays [s] of delays whose file values
        (a time-varying one's upper bound) are ``nominal`` [s]."""
        nominal = np.asarray(nominal, dtype=float).reshape(-1)
        if self.uniform:
            return np.repeat(self.taus.reshape(-1, 1), len(nominal), axis=1)
        return self.factors.reshape(-1, 1) * nominal.reshape(1, -1)

    @property
    def top(self) -> float:
        """The largest ray factor (uniform: 1)."""
        return 1.0 if self.uniform else float(np.max(self.factors))

    def at_top(self, spec):
        """``spec`` with constant delays at the largest factor (uniform: at the largest
        tau), from which the batch's terms are derived: each scenario's delays are then
        those delays times its factor over the top one (uniform: its tau)."""
        from ..spec.network_file import at_factor, at_tau
        if self.uniform:
            return (_with_constant_delay(spec, float(np.max(self.taus)))
                    if not isinstance(spec, RawSystem) else at_factor(spec, 1))
        return at_tau(spec, float(np.max(self.taus))) if self.top > 0 else at_factor(spec, 0)

    def terms(self, delays) -> np.ndarray:
        """(S, K) the scenarios' delays [s] of the K terms of the spec `at_top` gave, whose
        delays are ``delays`` [s]."""
        delays = np.asarray(delays, dtype=float).reshape(-1)
        if self.uniform:
            return np.repeat(self.taus.reshape(-1, 1), len(delays), axis=1)
        if not self.top > 0:
            return np.zeros((len(self.taus), len(delays)))
        return (self.factors / self.top).reshape(-1, 1) * delays.reshape(1, -1)


def _reuses(system, source, batch) -> bool:
    """Whether a linear run of ``source`` integrates the given ``system`` (its LinearDDE at the
    file's delays) instead of deriving: the scenarios' delays lie on the ray of the file's
    (one factor each, so the terms keep their matrices; a uniform delay merges them), and
    there is one graph."""
    return (system is not None and not isinstance(source, SwitchingNetwork)
            and (batch is None or not batch.uniform))


def _scenario_delays(source, taus: np.ndarray, uniform: bool, key: str) -> _Delays:
    from ..model import delay_ray
    nominal = delay_ray.nominal_delays(source)
    if uniform:
        return _Delays(taus, True, None, nominal, delay_ray.UNIFORM)
    return _Delays(taus, False, delay_ray.factors(source, taus, key), nominal,
                   delay_ray.ray_words(source))


def _tau_record(batch: _Delays | None) -> dict:
    """What a result says of its delays: what tau is, and each scenario's link delays [s]."""
    if batch is None:
        return {}
    links = batch.taus.reshape(-1, 1) if batch.uniform else batch.of(batch.nominal)
    return {"tau_is": batch.words, "link_delays": links}


def _with_constant_delay(net: Network, tau: float) -> Network:
    d = Delay(exact_value(tau))

    def graph(g):
        return dataclasses.replace(g, edges=tuple(dataclasses.replace(e, delay=d)
                                                  for e in g.edges), delay=d)
    out = graph(net)
    return dataclasses.replace(out, modes=tuple(graph(m) for m in net.modes)) \
        if isinstance(net, SwitchingNetwork) else out


def _linear(net: Network, setup: Setup, taus, progress, batch=None,
            system=None) -> SimulationResult:
    from ..symbolic.error_dde import derive
    from . import compiled, linear_dde

    st = setup.simulation
    name = net.name
    p, n = len(net.agents), net.dof
    reference = setup.reference.expressions(n)
    if _reuses(system, net, batch):   # the file's matrices at the run's delays, no sympy
        modes = (system,)
        term_taus = None if batch is None else batch.of(
            [d.max for d in linear_dde.union_terms(modes)])
    else:
        if batch is not None:     # the batch's largest delays: a zero one would drop the terms
            net = batch.at_top(net)
        modes = tuple(derive(m).numeric() for m in graphs(net))  # `delaystab.model.switching`
        term_taus = None if batch is None else batch.terms(
            [d.max for d in linear_dde.union_terms(modes)])
    dde = modes[0]
    offsets = np.array([setup.initial.offset_of(a, n) for a in net.agents]).ravel()
    qd0 = signals.tabulate(reference, np.array([0.0]))[0][0]

    def qd(times):
        v, d = signals.tabulate(reference, times, derivatives=1)
        return v, d

    def history(times):
        if setup.initial.history == "reference":
            z = np.zeros((len(times), p * n))
            return z, z.copy()
        v, d = qd(times)
        # robots at rest at q_i(0) = q_d(0) + offset_i: zeta_i(theta) = q_i(0) - q_d(theta)
        return (np.tile(qd0, p)[None, :] + offsets[None, :] - np.tile(v, (1, p)),
                -np.tile(d, (1, p)))

    tau_t = None
    if st.tau is not None:
        f = sp.lambdify(TIME, st.tau, "numpy")
        tau_t = lambda times: np.broadcast_to(np.asarray(f(times), float), times.shape)  # noqa: E731
    start = time.perf_counter()
    cached = compiled.has_machine_code(linear_dde.compiled_loop())
    built = time.perf_counter()
    run = linear_dde.integrate(dde, x0=offsets, history=history, grid_h=st.dt, t_end=st.t_end,
                               taus=term_taus, tau_t=tau_t, qd=qd, record_every=st.record_every,
                               blowup=st.blowup, progress=progress, modes=modes,
                               step_mode=_step_mode(net, st))
    done = time.perf_counter()
    S, R = run.x.shape[:2]
    v, d = qd(run.t)
    zeta = run.x.reshape(S, R, p, n)
    dzeta = run.dx.reshape(S, R, p, n)
    nan = np.full_like(zeta, np.nan)
    return SimulationResult(
        name=name, kind="linear-error-dde", agents=net.agents, dof=n, t=run.t,
        q=zeta + v[None, :, None, :], dq=dzeta + d[None, :, None, :], u=nan, s=nan.copy(),
        q_d=v, dq_d=d, tau=taus, blowup_step=run.status, dt=st.dt, blowup_bound=st.blowup,
        seconds={"compile": built - start, "integrate": done - built, "compiled": not cached},
        switching=_switching_record(net, st), **_tau_record(batch))


def _raw(raw: RawSystem, taus, t_end, dt, record_dt, progress, state=None,
         batch=None, system=None) -> SimulationResult:
    from ..symbolic.error_dde import derive
    from . import compiled, linear_dde

    reuse = _reuses(system, raw, batch)
    dde = system if reuse else derive(raw if batch is None else batch.at_top(raw)).numeric()
    if any(t.delay.varying for t in dde.terms) and taus is None:
        raise SpecError("a raw system with a time-varying delay needs a constant delay to "
                        "simulate (use --tau)", file=raw.file)
    for key, v in (("--t-end", t_end), ("--dt", dt), ("--record-dt", record_dt)):
        if v is not None and not (isinstance(v, (int, float)) and np.isfinite(v) and v > 0):
            raise SpecError(f"must be a positive number, got {v!r}", key=key)
    given = {"t_end": t_end, "dt": dt, "record_dt": record_dt}
    st = Settings(**{k: float(v) for k, v in given.items() if v is not None})
    if abs(st.n_steps * st.dt - st.t_end) > 1e-9 * st.t_end or st.dt > st.t_end:
        raise SpecError(f"t_end ({st.t_end:g} s) must be a whole number of steps dt "
                        f"({st.dt:g} s)", key="--t-end")
    if st.record_dt is not None and st.record_dt < st.dt:
        raise SpecError(f"record_dt ({st.record_dt:g} s) is shorter than the step dt "
                        f"({st.dt:g} s)", key="--record-dt")
    N = dde.n_states
    term_taus = None if batch is None else (batch.of if reuse else batch.terms)(
        [t.delay.max for t in dde.terms])
    start = time.perf_counter()
    cached = compiled.has_machine_code(linear_dde.compiled_loop())
    built = time.perf_counter()
    x0 = np.ones(N) if state is None else np.asarray(state, dtype=float).reshape(N)
    run = linear_dde.integrate(
        dde, x0=x0, history=lambda t: (np.tile(x0, (len(t), 1)), np.zeros((len(t), N))),
        grid_h=st.dt, t_end=st.t_end, taus=term_taus, record_every=st.record_every,
        progress=progress)
    done = time.perf_counter()
    S, R = run.x.shape[:2]
    nan = np.full((S, R, 1, N), np.nan)
    return SimulationResult(
        name=raw.name, kind="linear-dde", agents=("x",), dof=N, t=run.t,
        q=run.x.reshape(S, R, 1, N), dq=run.dx.reshape(S, R, 1, N), u=nan, s=nan.copy(),
        q_d=np.zeros((R, N)), dq_d=np.zeros((R, N)), tau=taus, blowup_step=run.status, dt=st.dt,
        blowup_bound=st.blowup,
        seconds={"compile": built - start, "integrate": done - built, "compiled": not cached},
        **_tau_record(batch))
