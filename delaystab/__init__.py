"""delaystab: formal stability guarantees for networked robots over delayed links.

Data flows one way: a network file -> `load` -> `derive` (the sliding-phase error DDE,
symbolic) -> `ErrorDDE.numeric` (a `LinearDDE`) -> analyses.

>>> import delaystab
>>> dde = delaystab.derive("examples/paper_three_arms.yaml")
>>> dde.numeric().consensus_dimension
3

Every name below is imported on first use (PEP 562), so ``import delaystab`` and the command
line's start-up do not pay for sympy, cvxpy, numba, python-control or matplotlib until a
command needs them. No submodule has the name of a public function (the exact analysis lives
in `delaystab.exact_analysis`, validate's in `delaystab.validation`, design's in
`delaystab.gain_design`, sweep's in `delaystab.sweeps`, report's in `delaystab.reporting`),
so importing a submodule never replaces one.
"""

from __future__ import annotations

import importlib

from ._version import __version__
from .errors import CertificationError, DelaystabError, SpecError

#: public name -> the submodule that defines it (imported on first access)
_LAZY = {
    "DelayTerm": "model", "ForcingTerm": "model", "LinearDDE": "model",
    "Delay": "model",
    "Edge": "model", "Network": "model",
    "RawSystem": "model",
    "load": "spec", "loads": "spec", "with_values": "spec",
    "ErrorDDE": "symbolic.error_dde", "derive": "symbolic.error_dde",
}


def __getattr__(name):
    module = _LAZY.get(name)
    if module is None:
        raise AttributeError(f"module 'delaystab' has no attribute {name!r}")
    value = getattr(importlib.import_module(f".{module}", __name__), name)
    globals()[name] = value
    return value


def __dir__():
    return sorted(set(globals()) | set(_LAZY))


def exact(dde, *, tau=None, roots=10, tau_max=None, pade=False, gains=False, method="auto",
          check=True, progress=None, structure=True, loop=None, prove=False):
    """The exact stability analysis of a linear DDE: what ``delaystab exact`` prints.

    Returns an `ExactAnalysis` (`delaystab.exact_analysis.analysis.exact`): the rightmost roots at the
    nominal delay, every imaginary-axis crossing up to ``tau_max``, the stability intervals
    and the delay margin [s] (along the ray of the delays, scaled together), cross-checked
    against the spectral abscissa.

    Parameters
    ----------
    dde: a `LinearDDE` (an `ErrorDDE` is converted with ``numeric()``).
    tau: compute the roots with the largest delay equal to ``tau`` [s] (the others scaled
        along the ray); default None, the system's delays.
    roots: how many rightmost roots (default 10).
    tau_max: examine the largest delay on [0, tau_max] [s] (default None: the larger of 10 s
        and ten times the nominal largest delay).
    pade: also compute Padé orders 1..8 predictions of the margin (default False).
    gains: also compute the exact peak (L2) gains (default False).
    method: crossing method, ``"auto"`` (default) | ``"sweep"`` | ``"kronecker"``.
    check: cross-check the intervals against the spectral abscissa (default True).
    progress: called with (stage, fraction done) as the stages end (default None).
    structure: decompose the system into independent blocks first and analyse each
        distinct block once (default True; `delaystab.model.decomposition`); False: the dense path.
    loop: the whole loop's sliding-phase model whose slowest mode to report (default None:
        derived from an `ErrorDDE` of a network with arms and a controller,
        `delaystab.symbolic.sliding_loop`).
    prove: also prove the stability set (a crossing-set certificate checked by the trusted
        kernel, `delaystab.lmi.crossing_set`): the result's ``proven`` (default False).
    """
    from .exact_analysis import exact as run
    result = run(dde, tau=tau, roots=roots, tau_max=tau_max, pade=pade, gains=gains,
                 method=method, check=check, progress=progress, structure=structure, loop=loop)
    if not prove:
        return result
    from .lmi.crossing_set import with_proof
    return with_proof(dde, result)


def certify(source, *, methods=None, kinds=None, solver="auto", tau_max=None, rtol=1e-6,
            decay=None, rate="file", l2=False, progress=None, exact=None, structure=True,
            thorough=False, sparsity=None, budget=None, method=None, order=None, values=None):
    """Lyapunov–Krasovskii certificates of the delay margin beside the exact margin: what
    ``delaystab certify`` prints (cvxpy is imported on first use).

    Returns a `delaystab.lmi.CertifyResult` (rows of certified delays [s], each with its
    `Certificate` proven in ball arithmetic, and the verdict at the nominal delay); see
    `delaystab.lmi.table.certify`. For a switching network (a file with ``coupling.modes``):
    a `delaystab.lmi.switching.SwitchingResult`, the common functional over its modes for
    arbitrary switching, as the command prints it.

    Parameters
    ----------
    source: an `ErrorDDE`, a `LinearDDE`, a loaded network file (`load`) or its path.
    methods: [(method, order)], e.g. ``[("bessel-legendre", 3)]`` (default None: the
        hierarchy delay-independent, Jensen, Wirtinger, Bessel–Legendre orders 2 and 3, cut
        to the criteria whose matrix inequalities have at most 36 rows unless ``thorough``,
        `delaystab.lmi.default_table`).
    method, order: one criterion instead (``--method``, ``--order``: the criterion's default
        order when None).
    values: the file's parameter values (``--set``), e.g. ``{"a": 2}``.
    kinds: the claims searched: ``"range"``, ``"point"``, ``"time-varying"`` (default None:
        range and point, and time-varying too when the file's delay is time-varying).
    solver: ``"auto"`` (default: Clarabel, SCS for large programs), ``"clarabel"`` or ``"scs"``.
    tau_max: the largest delay [s] searched when the exact margin is infinite (default None:
        the larger of 10 s and ten times the nominal delay).
    rtol: relative tolerance of the searches for the largest certified delay (default 1e-6).
    decay: a decay rate alpha [1/s] to certify as well (default None: added automatically,
        at half the exact rate, only when the system is stable for every delay).
    rate: the bound mu on the delay's rate |tau'(t)| for time-varying claims: a number, None
        (unknown rate) or ``"file"`` (default: the file's, unknown if it gives none).
    l2: also certify a bound on the L2 gain from d(t) to the state at the nominal delay
        (default False).
    progress: called with (the row just finished, fraction done) (default None).
    exact: the result of `exact` on the same system (or its ``.stability``), reused instead
        of computing the exact stability set again (default None).
    structure: solve a system that decomposes into independent blocks block by block (default
        True; the certificates prove the whole system either way, `delaystab.lmi.blocks`).
    thorough: with ``methods`` None, run the whole hierarchy whatever its cost (default
        False: the affordable criteria, and a note naming the others).
    sparsity: ``"agent"``: the decision matrices of the range and point rows restricted to
        one block per agent (``"neighbour"``: and the blocks of neighbouring agents), for a
        network file's full state and one criterion in ``methods``; sound, more
        conservative, scales with the graph (`delaystab.lmi.sparsity`).
    budget: the default table's time budget [s] (default None: 90 s; 0: the cheap rows
        only): heavier criteria and sparsity patterns are tried after the default rows
        while their predicted cost fits, until 0.99 of the exact margin is certified
        (`delaystab.lmi.anytime`).
    """
    from .lmi import certify as run
    return run(source, methods=methods, method=method, order=order, values=values,
               kinds=kinds, solver=solver, tau_max=tau_max,
               rtol=rtol, decay=decay, rate=rate, l2=l2, progress=progress, exact=exact,
               structure=structure, thorough=thorough, sparsity=sparsity, budget=budget)


def verify(certificate, model=None, *, values=None, tau=None):
    """Re-check certificates without any solver (ball arithmetic only): what ``delaystab
    verify`` does, returning what it prints.

    ``certificate`` is the path of a JSON file (one certificate or a bundle written by
    ``certify --out``), JSON data, or a `Certificate`; ``model`` a network file the
    certificates must be about and cover (``values`` its parameters, ``tau`` [s] its delays
    scaled so the largest is ``tau``). Returns a
    `delaystab.certificates.bundle.BundleVerification`: ``ok``/``status``, ``summary()``,
    ``to_text()``, ``to_json()``, and, iterated, one `delaystab.lmi.Verification` (the
    kernel's result: ``.verified``, the theorem, the checks) per certificate. See
    `delaystab.certificates.bundle.verify`.
    """
    from .certificates.bundle import verify as run
    return run(certificate, model, values=values, tau=tau)


def simulate(source, setup=None, *, tau=None, sweep=None, uniform_tau=None, seeds=None,
             linear=False, t_end=None, dt=None, record_dt=None, values=None, progress=None,
             state=None, system=None, engine="pinocchio", ideal=False):
    """Simulate a network file, a `Network` or a `RawSystem` in time: what ``delaystab
    simulate`` runs (the kernels are compiled, with the C compiler or numba, or loaded from
    the cache, on first use; see `delaystab.sim.c_backend`).

    Returns a `delaystab.sim.SimulationResult`: ``t`` [s] (T,), ``q`` [rad], ``dq`` [rad/s],
    ``u`` [N m], ``s`` of shape (scenarios, T, p, n), ``q_d`` (T, n); see
    `delaystab.sim.simulate`.

    Parameters
    ----------
    source: a path, a `Network` or a `RawSystem`.
    setup: the run's `delaystab.model.setup.Setup` (default None: the network's own,
        ``network.setup``); vary a run with ``dataclasses.replace(network.setup, ...)``.
    tau: the largest delay [s], all link delays scaled together (default None): each delay
        c_k of the file (a time-varying one's upper bound) becomes the constant
        tau c_k / max_k c_k, as exact, certify, validate and sweep read tau
        (`delaystab.model.delay_ray`); on a file with one delay value every link's delay is tau.
    sweep: values of tau [s] as above, one scenario each, run as one batch (default None).
    uniform_tau: one constant delay [s] for every link instead, replacing the file's delays
        (default None; ``simulate --uniform-tau``).
    seeds: noise seeds, one scenario each: Monte-Carlo runs of measurement noise (default
        None).
    linear: integrate the linear error DDE instead of the arms (default False).
    t_end, dt, record_dt: override the file's ``simulation`` values [s] (default None: the
        file's).
    values: values of the file's parameters, e.g. ``{"a": 2}`` like ``--set`` (default None).
    progress: called with the fraction done (default None).
    state: a raw system's initial state, held constant over the history (default None: all
        ones).
    system: the source's `LinearDDE` when already derived (``derive(source).numeric()``):
        a linear run integrates it at the run's delays instead of deriving again (default
        None).
    engine: what moves URDF arms: ``"pinocchio"`` (the reference, the robots extra) or
        ``"mujoco"`` (MuJoCo's own step, the mujoco extra; ``simulate --engine mujoco``).
    ideal: with ``engine="mujoco"``: without the URDF's joint damping, friction and stops
        (default False; ``--ideal``).

    Raises `SpecError` for bad input.
    """
    from .sim import simulate as run
    return run(source, setup, tau=tau, sweep=sweep, uniform_tau=uniform_tau, seeds=seeds,
               linear=linear, t_end=t_end, dt=dt, record_dt=record_dt, values=values,
               progress=progress, state=state, system=system, engine=engine, ideal=ideal)


def validate(source, setup=None, *, values=None, progress=None, exact=None, certificate=None,
             certified=None, engine="pinocchio"):
    """Simulations against the analyses: what ``delaystab validate`` runs (the simulator's
    kernels and certify's solvers are loaded on first use).

    Returns a `delaystab.validation.agreement.Validation`: one check per delay tested (the exact
    spectral abscissa [1/s] against the decay rates measured in the linear error DDE and in
    the nonlinear arms, and whether they agree), the certified interval [s] and the exact
    delay margin [s] (``math.inf`` when unbounded); ``.ok`` when every simulation agrees;
    ``to_dataframe()`` the rates per delay. See `delaystab.validation.agreement.validate`.

    Parameters
    ----------
    source: the derived system (an `ErrorDDE`: nothing is derived again), or the path of a
        network file, a `Network` or a `RawSystem`.
    setup: the network's simulation setup to start the runs from (default None: its own).
    values: values of the file's parameters, e.g. ``{"a": 2}`` like ``--set`` (default None;
        not with an `ErrorDDE`, whose values are substituted already).
    progress: called with the fraction done (default None).
    exact: the file's exact stability set when already computed: the result of `exact` (or
        its ``.stability``) (default None: computed).
    certificate: a range `delaystab.lmi.Certificate` whose delays to test as certified
        (default None: certify's best, below).
    certified: the result of `certify` on the file, whose best certificate is tested
        (default None: certify's default table is run when no certificate is given).
    engine: what moves URDF arms in the full-loop runs: ``"pinocchio"`` (default) or
        ``"mujoco"`` (``validate --engine mujoco``).

    Raises `SpecError` for bad input.
    """
    from .validation import validate as run
    return run(source, setup, values=values, progress=progress, exact=exact,
               certificate=certificate, certified=certified, engine=engine)


def design(source, target="margin=1", *, tau=None, tune="weights", max_gain=10.0,
           values=None, max_iter=60, progress=None, method="nonsmooth"):
    """Gains for a delay margin, a decay rate or a tracking gain, with a certificate: what
    ``delaystab design`` runs.

    Returns a `delaystab.gain_design.DesignResult`: the gains and the exact quantities
    before and after, whether every target is certified (``.certified``, ``.ok``), the
    certificates (``.certify_results``), the designed file's text (``.text``: the input
    with the new values written in place of the old, comments and layout kept) and
    ``.diff()`` against the input; ``to_dataframe()`` the before/after table. See
    `delaystab.gain_design.design`.

    Parameters
    ----------
    source: the path of a network file.
    target: ``"margin=H"`` (every constant delay in [0, H] [s]), ``"decay=ALPHA"`` (decay
        like e^{-ALPHA t} [1/s] at the delay ``tau``), ``"tracking=E"`` (the L2 gain from
        q_d to zeta at ``tau`` at most E), or several, comma-separated, each with a weight
        ``W*`` (default ``"margin=1"``).
    tau: the delay [s] of a decay or tracking target (default None: the file's largest).
    tune: ``"weights"`` (default) | ``"pinning"`` | ``"lambda"`` | ``"all"``.
    max_gain: the bound on every gain's largest eigenvalue (default 10).
    values: values of the file's parameters, like ``--set`` (default None).
    max_iter: iterations of the optimiser per round (default 60).
    progress: called with (stage, fraction done) (default None).
    method: ``"nonsmooth"`` (default: the exact quantities optimised) or ``"lmi"`` (LMI
        synthesis, one margin or decay target).

    Raises `SpecError` for bad input.
    """
    from .gain_design import design as run
    return run(source, target, tau=tau, tune=tune, max_gain=max_gain, values=values,
               max_iter=max_iter, progress=progress, method=method)


def sweep(source, vary=(), sample=(), *, samples=0, seed=0, analyses=("exact",),
          values=None, out=None, scheduler=None, workers=None, chunk=None, progress=None,
          command=None, inform=None):
    """One analysis (or several) over a grid of values and random draws, on Dask: what
    ``delaystab sweep`` runs (Dask and xarray are imported on first use).

    Returns an `xarray.Dataset`: one dimension per varied name and ``sample`` for the
    draws, one variable per quantity of the analyses (with units; ``delay_margin`` [s] inf
    where unbounded), ``error`` per point, and attributes that make it reproducible (its
    ``to_dataframe()`` is xarray's, one row per point). See `delaystab.sweeps.sweep`.

    Parameters
    ----------
    source: the path of a network file.
    vary: ``"NAME=START:STOP:COUNT"`` strings, one grid dimension each (NAME: ``tau``,
        ``weights``, a parameter or a path into the file such as ``robot.links[0].mass``)
        (default none).
    sample: ``"NAME=normal(MEAN,STD)"``, ``uniform(LOW,HIGH)`` or ``lognormal(MU,SIGMA)``
        strings, drawn together ``samples`` times (default none).
    samples: how many draws (default 0).
    seed: the draws' seed (default 0).
    analyses: any of ``"exact"`` (default), ``"certify"``, ``"validate"``, ``"simulate"``.
    values: the file's parameters held fixed, like ``--set`` (default None).
    out: a ``.nc`` or ``.zarr`` path the points stream to, resumable (default None).
    scheduler: None (default: the first points timed in this process, then the rest here or
        on a local Dask cluster, whichever the estimate says is faster), ``"local"``,
        ``"tcp://..."`` or ``"serial"``.
    workers: processes of the local cluster (default None: one per core).
    chunk: points per task (default None: about 8 tasks per worker).
    progress: called with (text, fraction done) (default None).
    command: the command line recorded in the attributes (default None: this call).
    inform: called with a line of text: the estimate before the work and where the points
        run (default None: silent).

    Raises `SpecError` for bad input.
    """
    from .sweeps import sweep as run
    return run(source, vary, sample, samples=samples, seed=seed, analyses=analyses,
               values=values, out=out, scheduler=scheduler, workers=workers, chunk=chunk,
               progress=progress, command=command, inform=inform)


def report(source, out=None, *, pdf=None, paper="a4", quick=False, thorough=False,
           values=None, sweeps=(), designs=(), progress=None, command=None):
    """Every analysis of a network file in one self-contained HTML document: what
    ``delaystab report`` writes.

    Returns a `delaystab.reporting.ReportData`: the verdict (``.verdict``, ``.verdict_ok``),
    every section's content, the figures, the provenance, and the page itself (``.html``,
    which Jupyter shows with ``IPython.display.HTML(r.html)``). See
    `delaystab.reporting.report`.

    Parameters
    ----------
    source: the path of a network file.
    out: the HTML file to write (default None: only returned).
    pdf: also write a PDF there, with headless Chromium or WeasyPrint (default None).
    paper: the PDF's paper, ``"a4"`` (default) or ``"letter"``.
    quick: skip the long simulations, the validation and the seed's proofs (default False).
    thorough: certify with the whole LMI hierarchy (default False).
    values: values of the file's parameters, like ``--set`` (default None).
    sweeps: stored sweeps of this file (``.nc``/``.zarr``) to include (default none).
    designs: ``delaystab design --json`` outputs whose designed file this is (default none).
    progress: called with (stage, fraction done) (default None).
    command: the command shown as reproducing the report (default None: ``delaystab
        report FILE -o report.html``).

    Raises `SpecError` for bad input.
    """
    from .reporting import report as run
    return run(source, out, pdf=pdf, paper=paper, quick=quick, thorough=thorough,
               values=values, sweeps=sweeps, designs=designs, progress=progress,
               command=command)


__all__ = [
    "__version__", "load", "loads", "with_values", "derive", "exact", "certify", "verify",
    "simulate", "validate", "design", "sweep", "report",
    "ErrorDDE", "LinearDDE", "DelayTerm", "ForcingTerm", "Delay", "Network", "Edge",
    "RawSystem", "SpecError", "CertificationError", "DelaystabError",
]
