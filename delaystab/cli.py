"""The command line: parse arguments, call the library, print. Nothing else.

Exit codes: 0 success (or a positive verdict), 1 a negative verdict, 2 bad input (one line
on standard error: ``FILE: key.path: what is wrong``), 3 an internal or solver failure.

Size: over 400 lines because every command's text formatting still lives here; issue 13
moves it into the result objects' ``to_text()`` and splits this module into ``cli/``, one
module per command.
"""

from __future__ import annotations

import argparse
import json
import math
import sys

import numpy as np

from . import __version__
from .errors import DelaystabError, SpecError

EXIT_OK, EXIT_NEGATIVE, EXIT_INPUT, EXIT_FAILURE = 0, 1, 2, 3


class _Parser(argparse.ArgumentParser):
    """argparse that reports usage errors as one line and exit code 2."""

    def error(self, message):
        self.exit(EXIT_INPUT, f"{self.prog}: {message} (see {self.prog} --help)\n")


def _values(assignments: list[str]) -> dict:
    from .expression import parse_assignment      # sympy: imported by the commands, not --help

    values = {}
    for item in assignments or []:
        for part in item.split(","):
            if part.strip():
                name, value = parse_assignment(part)
                values[name] = value
    return values


def _clean(value):
    """JSON-safe: inf/nan become null."""
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, dict):
        return {k: _clean(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_clean(v) for v in value]
    if isinstance(value, np.generic):
        return _clean(value.item())
    return value


def _print_json(data: dict) -> None:
    """One JSON object: a key per line, each value compact (matrices stay readable)."""
    items = [f"  {json.dumps(k)}: {json.dumps(_clean(v), allow_nan=False)}" for k, v in data.items()]
    print("{\n" + ",\n".join(items) + "\n}")


def _cmd_derive(args) -> int:
    from .symbolic.error_dde import derive
    from .spec import load

    spec = load(args.file)
    for w in spec.warnings:
        print(f"warning: {w}", file=sys.stderr)
    dde = derive(spec, _values(args.set))
    if args.json:
        num = dde.numeric()
        out = {"kind": dde.kind, **num.to_json(), "symbols": list(dde.parameters),
               "values": {k: float(v) for k, v in dde.values.items()}}
        if dde.kind == "network":
            out["scheme"] = dde.spec.scheme
            out["components"] = [list(c) for c in dde.spec.components()]
        out["reduced"] = None
        if num.has_consensus_mode and num.decouples:
            red = num.reduced()
            out["reduced"] = {"states": red.n_states, "A": red.A.tolist(),
                              "delays": [{**t.delay.to_json(), "B": t.B.tolist()}
                                         for t in red.terms]}
        out["notes"] = dde.notes()
        _print_json(out)
    elif args.latex:
        print(dde.to_latex())
    else:
        print(dde.to_text())
    return EXIT_OK


def _load_numeric(args):
    """File -> (ErrorDDE, LinearDDE), printing the spec's warnings."""
    from .spec import load
    from .symbolic.error_dde import derive

    spec = load(args.file)
    for w in spec.warnings:
        print(f"warning: {w}", file=sys.stderr)
    dde = derive(spec, _values(args.set))
    return spec, dde, dde.numeric()


def _fmt(x, digits=10) -> str:
    if x is None:
        return "inf"
    return f"{x:.{digits}g}"


def _roots_text(sp) -> list[str]:
    out = []
    for r, m in zip(sp.roots, sp.multiplicities):
        if r.imag < 0:
            continue
        sign = f" +- {abs(r.imag):.8g}j" if r.imag else ""
        mult = f"   (multiplicity {m})" if m > 1 else ""
        out.append(f"    {r.real: .8g}{sign}{mult}")
    return out


def _cmd_exact(args) -> int:
    from .exact_analysis import exact
    from .errors import SpecError

    spec, symbolic, dde = _load_numeric(args)
    if not dde.terms:
        raise SpecError("the system has no delayed term: nothing to analyse along the delay",
                        file=args.file)
    if args.tau is not None and args.tau < 0:
        raise SpecError(f"a delay cannot be negative, got {args.tau}", key="--tau")
    if args.tau_max is not None and args.tau_max <= 0:
        raise SpecError(f"must be positive, got {args.tau_max}", key="--tau-max")
    if args.roots < 1:
        raise SpecError(f"must be at least 1, got {args.roots}", key="--roots")
    if args.gain_range:
        if not args.plot:
            raise SpecError("draws a chart: give --plot PATH too", key="--gain-range")
        name = _gain_range(args.gain_range)[0]
        if name != "gain" and name not in symbolic.parameters:
            raise SpecError(f"the file has no parameter {name!r} (its parameters: "
                            f"{', '.join(symbolic.parameters) or 'none'}; or give LO:HI to scale "
                            "all coupling weights)", key="--gain-range")
    bar = _progress(args, "exact")
    try:
        result = exact(dde, tau=args.tau, roots=args.roots, tau_max=args.tau_max, pade=args.pade,
                       gains=args.gains, method=args.method, check=not args.no_check,
                       progress=bar)
    finally:
        _closing(bar)
    if args.plot:
        from threadpoolctl import threadpool_limits
        with threadpool_limits(limits=1, user_api="blas"):     # as the analysis itself
            _plot_exact(args, spec, symbolic, dde, result)
    if args.json:
        _print_json(result.to_json())
    else:
        print(_exact_text(result))
    return EXIT_OK if result.nominal_stable else EXIT_NEGATIVE


def _plot_exact(args, spec, symbolic, dde, result):
    import numpy as np

    from .report.figures import stability_chart
    from .spectrum import spectral_abscissa
    from .symbolic.error_dde import derive

    from .exact_analysis import abscissa_curve
    curve = abscissa_curve(dde, result)
    gain_curve = None
    if args.gain_range:
        name, lo, hi, n = _gain_range(args.gain_range)
        gains = np.linspace(lo, hi, n)
        taus = result.nominal_taus
        values = []
        for g in gains:
            if name == "gain":
                sys_g = dde.with_gain(g, undelayed=symbolic.kind == "network")
            else:
                sys_g = derive(spec, {**_values(args.set), name: float(g)}).numeric()
            values.append(spectral_abscissa(sys_g, taus=None if name != "gain" else taus))
        gain_curve = ("coupling gain (factor on the weights)" if name == "gain" else name,
                      gains, np.array(values))
    stability_chart(result, curve, args.plot, gain_curve=gain_curve)


def _gain_range(text: str):
    from .errors import SpecError

    name, sep, rng = text.partition("=")
    if not sep:
        name, rng = "gain", text
    parts = rng.split(":")
    try:
        lo, hi = float(parts[0]), float(parts[1])
        n = int(parts[2]) if len(parts) > 2 else 41
    except (ValueError, IndexError):
        raise SpecError(f"expected [NAME=]LO:HI[:N], got {text!r}", key="--gain-range") from None
    if not (hi > lo) or n < 2:
        raise SpecError(f"expected LO < HI and N >= 2, got {text!r}", key="--gain-range")
    return name.strip(), lo, hi, n


def _exact_text(r) -> str:
    sp, st = r.spectrum, r.stability
    taus = ", ".join(_fmt(t, 6) for t in r.nominal_taus)
    lines = [r.name, f"  {r.states} states, delays [s]: {taus}"
             + ("  (time-varying delays analysed as constant, at their upper bound)"
                if r.time_varying else "")]
    lines += ["", f"Verdict: {r.summary()}."]
    lines += ["", f"At the delays {taus} s: {sp.verdict}"]
    if sp.zero_roots:
        lines.append(f"  zero root of multiplicity {sp.zero_roots} (the consensus mode, for every "
                     f"delay), {'semisimple' if sp.zero_root_semisimple else 'NOT semisimple'}; "
                     "stability means convergence to the consensus subspace")
    lines.append(f"  spectral abscissa {sp.spectral_abscissa:.8g} 1/s"
                 + (" (decay rate of the disagreement)" if sp.zero_roots else ""))
    complete = "" if not np.isfinite(sp.complete_above) else \
        f" (complete to the right of Re s = {sp.complete_above:.4g})"
    lines.append(f"  rightmost roots{complete}:")
    lines += _roots_text(sp)
    if st is not None:
        lines += [""]
        several = len(r.nominal_taus) > 1
        what = "the largest delay (all delays scaled together)" if several else "the delay"
        if st.delay_independent:
            lines.append(f"Stable for every value of {what}: no root crosses the imaginary "
                         "axis (the crossing frequencies were searched over a whole period).")
        else:
            lines.append(f"Delay margin of {what}: {_fmt(st.delay_margin)} s"
                         + (f" (ray factor {_fmt(st.margin_scale)})" if several else ""))
            ints = ", ".join(f"[{_fmt(lo)}, {_fmt(hi)})" if lo == 0 else f"({_fmt(lo)}, {_fmt(hi)})"
                             for lo, hi in st.intervals_tau()) or "none"
            lines.append(f"Stable for {'tau' if not several else 'largest delay'} in: {ints}")
            if not st.complete:
                lines.append("  (incommensurate delays: examined up to tau_max only)")
        shown = [c for c in st.crossings]
        if shown:
            lines.append(f"Crossings up to tau_max = {_fmt(st.scale_max * st.tau_scale, 6)} s "
                         "(and the first beyond):")
            lines.append("    tau [s]          omega [rad/s]    roots  direction")
            for c in shown[:20]:
                d = {1: "into RHP", -1: "out of RHP", 0: "touches"}[c.direction]
                lines.append(f"    {c.tau:<16.10g} {c.omega:<16.10g} {c.roots:<6d} {d}")
            if len(shown) > 20:
                lines.append(f"    ... {len(shown) - 20} more (see --json)")
        if st.checks:
            ok = "agree" if st.consistent else "DISAGREE"
            vals = "; ".join(f"tau {c.scale * st.tau_scale:.4g}: {c.spectral_abscissa:+.3g}"
                             for c in st.checks)
            lines.append(f"Cross-check (spectral abscissa by collocation, {ok}): {vals}")
    if r.pade:
        lines += ["", "Padé approximations of the delay (control.pade), predicted margin:"]
        lines.append("    order  margin [s]       error")
        for p in r.pade:
            err = "" if p.relative_error is None else f"{100 * p.relative_error:+.3g} %"
            if p.delay_margin == 0.0 and p.intervals:
                m = "unstable at 0; stable on " + ", ".join(
                    f"({lo:.6g}, {'inf' if hi is None else f'{hi:.6g}'})" for lo, hi in p.intervals[:2])
            elif p.delay_margin is None:
                m = f"none up to {_fmt(st.scale_max * st.tau_scale, 6)} s"
            else:
                m = _fmt(p.delay_margin, 10)
            lines.append(f"    {p.order:<6d} {m:<16} {err}")
    if r.gains:
        lines += ["", "Exact peak gains (L2 gains):"]
        for g in r.gains:
            lines.append(f"    {g.input} -> {g.output}: {_fmt(g.value, 8)} at omega = {_fmt(g.omega, 6)} rad/s")
    return "\n".join(lines)


def _cmd_proofs(args) -> int:
    import textwrap
    import time

    from . import proofs

    modules = [proofs.load(name) for name in proofs.MODULES]
    if args.ids:
        chosen = [m for m in modules if any(m.ID == k or m.ID.split("-", 1)[0] == k
                                             or m.__name__.rsplit(".", 1)[1] == k for k in args.ids)]
        known = {k for m in chosen for k in (m.ID, m.ID.split("-", 1)[0], m.__name__.rsplit(".", 1)[1])}
        unknown = [k for k in args.ids if k not in known]
        if unknown:
            raise SpecError(f"unknown proof {unknown[0]!r} (known: "
                            f"{', '.join(m.ID for m in modules)})", key="proofs")
        modules = chosen
    results, failed, broken = [], 0, 0
    for module in modules:
        start = time.perf_counter()
        try:
            entry = module.prove().to_json()
        except proofs.ProofFailure as err:
            failed += 1
            entry = {"id": module.ID, "statement": module.STATEMENT,
                     "seed_equations": list(module.SEED_EQUATIONS), "verdict": "failed",
                     "details": str(err)}
        except Exception as err:                      # a bug in a proof, not a failed step
            broken += 1
            entry = {"id": module.ID, "statement": module.STATEMENT,
                     "seed_equations": list(module.SEED_EQUATIONS), "verdict": "error",
                     "details": f"{type(err).__name__}: {err}"}
        seconds = time.perf_counter() - start
        results.append(entry)
        if not args.json:
            print(f"[{entry['verdict']}] {entry['id']} ({proofs.equations(entry['seed_equations'])}, "
                  f"{seconds:.1f} s)")
            for text in (entry["statement"], entry["details"]):
                print(textwrap.fill(text, width=100, initial_indent="    ",
                                    subsequent_indent="    "))
            print()
    if args.json:
        print(json.dumps(results, indent=2))
    else:
        counts = {v: sum(r["verdict"] == v for r in results) for v in proofs.VERDICTS}
        print(f"{len(results)} statements: " + ", ".join(f"{n} {v}" for v, n in counts.items())
              + (f", {failed} failed" if failed else "") + (f", {broken} errors" if broken else ""))
    if broken:
        return EXIT_FAILURE
    return EXIT_NEGATIVE if failed else EXIT_OK


def _sweep(text: str):
    """``a:b:n`` -> n delays from a to b [s] (inclusive)."""
    parts = text.split(":")
    try:
        a, b, n = float(parts[0]), float(parts[1]), int(parts[2])
        if len(parts) != 3 or n < 1:
            raise ValueError
    except (ValueError, IndexError):
        raise SpecError(f"expected START:STOP:COUNT (e.g. 0:1:200), got {text!r}",
                        key="--sweep-tau") from None
    import numpy as np
    return np.linspace(a, b, n)


class _Progress:
    """A one-line progress bar on standard error: called with the fraction done, or with
    (stage, fraction done)."""

    def __init__(self, label: str):
        self.label = label
        self.shown = False

    def __call__(self, *args) -> None:
        *stage, fraction = args
        text = self.label + (f": {stage[0]}" if stage else "")
        width = 30
        done = int(round(width * min(max(fraction, 0.0), 1.0)))
        sys.stderr.write(f"\r{text[:44]:<44} [{'#' * done}{'.' * (width - done)}] "
                         f"{100 * fraction:5.1f}%")
        sys.stderr.flush()
        self.shown = True

    def close(self) -> None:
        if self.shown:
            sys.stderr.write("\n")
            sys.stderr.flush()


def _progress(args, label: str):
    """A progress bar when standard error is a terminal and --quiet is not given."""
    return _Progress(label) if sys.stderr.isatty() and not args.quiet else None


def _closing(bar) -> None:
    if bar is not None:
        bar.close()


def _print_simulation(result) -> None:
    import numpy as np

    what = {"closed-loop": f"closed loop of the arms, {result.law} law",
            "linear-error-dde": "linear error DDE (sliding phase)",
            "linear-dde": "raw linear DDE, history x = 1"}[result.kind]
    print(f"{result.name}: {what}")
    print(f"  {len(result.agents)} agents x {result.dof} joints, t = {result.t[0]:g} .. "
          f"{result.t[-1]:g} s, dt = {result.dt:g} s, {len(result.t)} records")
    if result.n_scenarios == 1:
        sm = result.summary(0)
        if result.tau is not None:
            print(f"  every delay set to {result.tau[0]:g} s")
        label = "x" if result.kind == "linear-dde" else "zeta = q - q_d"
        print(f"  {'agent':<8} {'max |' + label + '|':>22}  final |{label}| per joint")
        z = result.q[0] - result.q_d[:, None, :]
        for i, a in enumerate(result.agents):
            final = " ".join(f"{v:.4g}" for v in sm["final_tracking_error"][a])
            print(f"  {a:<8} {np.nanmax(np.abs(z[:, i])):>22.4g}  {final}")
        if "max_torque" in sm:
            torques = ", ".join(f"{a} {v:.4g}" for a, v in sm["max_torque"].items())
            print(f"  max |u| [N m]: {torques}")
            print(f"  final max |s|: {sm['final_sliding_variable']:.3g}")
        if len(result.agents) > 1:
            print(f"  final disagreement max_i |q_i - mean q|: {sm['final_disagreement']:.4g} rad")
            offset = " ".join(f"{v:.4g}" for v in sm["mean_error"])
            print(f"  mean zeta over agents at t_end: {offset}")
    else:
        print(f"  sweep over {result.n_scenarios} delays, every edge delayed by tau")
        print(f"  {'tau [s]':>9} {'status':>10} {'tail max |zeta|':>16} {'tail disagreement':>18}")
        for b in range(result.n_scenarios):
            sm = result.summary(b)
            status = "ok" if result.status[b] < 0 else f"t={sm['blew_up_at']:.3g}"
            tail_z = sm["tail_tracking_error"]
            tail_d = sm["tail_disagreement"]
            print(f"  {result.tau[b]:>9.4g} {status:>10} "
                  f"{tail_z if tail_z is None else format(tail_z, '.4g'):>16} "
                  f"{tail_d if tail_d is None else format(tail_d, '.4g'):>18}")
    sec = result.seconds
    simulated = (result.t[-1] - result.t[0]) * result.n_scenarios
    rtf = simulated / sec["integrate"] if sec.get("integrate") else float("inf")
    if sec.get("compiled"):
        print(f"  integration {sec.get('integrate', 0):.3g} s, including numba's compilation of "
              "the kernel (its first run; later runs load it from the cache)")
    else:
        print(f"  kernel {sec.get('kernel', 0):.3g} s, integration {sec.get('integrate', 0):.3g} s "
              f"(real-time factor {rtf:.3g})")


def _cmd_simulate(args) -> int:
    from .sim import simulate
    from .sim.setup import Setup
    from .spec import load

    spec = load(args.file)
    for w in spec.warnings:
        print(f"warning: {w}", file=sys.stderr)
    if args.out and not args.out.endswith((".npz", ".csv")):
        raise SpecError(f"the output must end in .npz or .csv, got {args.out!r}", key="--out")
    sweep = _sweep(args.sweep_tau) if args.sweep_tau else None
    progress = _progress(args, "simulating")
    try:
        result = simulate(spec, tau=args.tau, sweep=sweep, linear=args.linear, t_end=args.t_end,
                          dt=args.dt, record_dt=args.record_dt, values=_values(args.set),
                          progress=progress)
    finally:
        if progress is not None:
            progress.close()
    if args.out:
        result.save(args.out)
    if args.plot:
        from .sim import plots
        plots.overview(result).savefig(args.plot, dpi=110)
    if args.json:
        _print_json(result.to_json())
    else:
        _print_simulation(result)
    failed = [b for b in range(result.n_scenarios) if result.status[b] >= 0]
    bound = getattr(spec, "setup", Setup()).simulation.blowup   # raw DDE: the default
    for b in failed:
        where = "" if result.tau is None else f"tau = {result.tau[b]:g} s: "
        print(f"delaystab: simulate: {where}the run blew up at t = {result.blowup_time(b):.6g} s "
              f"(a state left |x| <= {bound:g} or became NaN); outputs after that "
              "are NaN. A smaller --dt helps if the integration, not the system, is unstable",
              file=sys.stderr)
    return EXIT_FAILURE if failed else EXIT_OK


def _exact_number(text: str):
    """A --rate value: the decimal (or p/q) exactly, as a Fraction."""
    from fractions import Fraction
    try:
        value = Fraction(text.strip())
    except (ValueError, ZeroDivisionError):
        raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None
    return value


_METHODS = {"delay-independent": ("delay-independent", None), "jensen": ("jensen", None),
            "wirtinger": ("wirtinger", None)}


def _cmd_certify(args) -> int:
    from .lmi import certify
    from .errors import SpecError

    spec, symbolic, dde = _load_numeric(args)
    if not dde.terms:
        raise SpecError("the system has no delayed term: nothing to certify", file=args.file)
    if args.order is not None and args.order < 0:
        raise SpecError(f"must be >= 0, got {args.order}", key="--order")
    if args.order is not None and args.method not in (None, "bessel-legendre",
                                                      "coupled-bessel-legendre"):
        raise SpecError("applies to --method bessel-legendre or coupled-bessel-legendre only",
                        key="--order")
    if args.tau_max is not None and args.tau_max <= 0:
        raise SpecError(f"must be positive, got {args.tau_max}", key="--tau-max")
    if args.method is None:
        methods = None
    elif args.method in ("bessel-legendre", "coupled-bessel-legendre"):
        methods = [(args.method, 2 if args.order is None else args.order)]
    else:
        methods = [_METHODS[args.method]]
    kinds = None if args.kind is None else (args.kind,)
    if args.rate is not None and args.rate < 0:
        raise SpecError(f"a rate bound cannot be negative, got {args.rate}", key="--rate")
    if args.decay is not None and args.decay <= 0:
        raise SpecError(f"must be positive, got {args.decay}", key="--decay")
    rate = "file" if args.rate is None else args.rate
    bar = _progress(args, "certify")
    try:
        report = certify(symbolic, methods=methods, kinds=kinds, solver=args.solver,
                         tau_max=args.tau_max, rate=rate, decay=args.decay, l2=args.l2,
                         progress=bar)
    finally:
        _closing(bar)
    if args.out:
        _write_certificates(report, args.out)
    if args.json:
        _print_json(report.to_json())
    else:
        print(_certify_text(report, args))
    return EXIT_OK if report.nominal_certified else EXIT_NEGATIVE


def _write_certificates(report, path) -> None:
    certs = [r.certificate.to_json() for r in report.rows if r.certificate is not None]
    with open(path, "w", encoding="utf-8") as f:
        json.dump({"format": "delaystab-certificates/1", "name": report.name,
                   "certificates": certs}, f, indent=1)


def _certify_text(report, args) -> str:
    sysm = report.system
    lines = [report.name]
    consensus = sysm.reduction == "disagreement"
    lines.append(f"  {sysm.full_states} states, nominal delay {report.nominal_text} s"
                 + (f"; consensus mode: certifying the exact disagreement dynamics "
                    f"({sysm.n} states); the consensus subspace "
                    f"({sysm.consensus_dimension} states) is analysed on its own" if consensus else ""))
    lines.append(f"  {report.exact_text()}")
    lines += ["", f"  {'criterion':<22} {'kind':<18} {'certified h [s]':>16} {'exact [s]':>12} "
              f"{'ratio':>8} {'verified':>9} {'solves':>7} {'seconds':>8}"]
    for r in report.table():
        lines.append(f"  {r['criterion']:<22} {r['kind']:<18} {r['h']:>16} {r['exact']:>12} "
                     f"{r['ratio']:>8} {r['verified']:>9} {r['solves']:>7d} {r['seconds']:>8.2f}")
        if r["from"] is not None:
            lines.append(f"  {'':<22} {'':<18} {'from':>16} {r['from_text']:>12}")
        if r["note"] and r["note"] != "not certified" and not r["capped"]:
            lines.append(f"  {'':<22} {r['note']}")
    lines.append("")
    for note in report.notes:
        lines.append(f"  note: {note}")
    if any(r.capped for r in report.rows):
        lines.append("  >= h: certified up to the search cap tau_max (--tau-max); the exact margin is infinite.")
    lines.append("  kinds: range [0, h] = every constant delay up to h (the delay margin certificate); "
                 "point h = that one delay (the literature's tables); all delays = delay-independent; "
                 "tau(t) in [0, h] = every time-varying delay with the rate bound shown.")
    if any(not r.applies for r in report.rows):
        lines.append("  yes*: verified, but under an assumption the file does not make (see the "
                     "note): not a certificate of the file's delay.")
    lines.append("  Certified delays are printed rounded down, lower ends of [h1, h] rounded up.")
    lines.append(f"Verdict: {report.verdict_text()}")
    if args.out:
        lines.append(f"Certificates written to {args.out} (re-check: delaystab verify {args.out}).")
    return "\n".join(lines)


def _cmd_verify(args) -> int:
    """Exit 0: every certificate proven (and about MODEL when given); 1: one is not; 2: the
    certificate file (or MODEL) is unreadable. The verdict printed is the theorem the trusted
    kernel derives, never a stored text."""
    from .errors import SpecError
    from .kernel import FormatError, certificates, check, first_difference

    try:
        with open(args.file, encoding="utf-8") as f:
            certs = certificates(json.load(f))
        results = [check(c) for c in certs]
    except FileNotFoundError:
        raise SpecError("no such file", file=args.file) from None
    except (json.JSONDecodeError, UnicodeDecodeError) as err:
        raise SpecError(f"not a JSON certificate file ({err})", file=args.file) from None
    except (FormatError, RecursionError) as err:
        raise SpecError(f"malformed certificate: {err}", file=args.file) from None
    bound = [None] * len(results)
    if args.model:
        model = _verify_model(args)
        bound = [first_difference(r.model, model) for r in results]
    ok = bool(results) and all(r.proven for r in results) and not any(bound)
    if args.json:
        print(json.dumps({"proven": ok, "model": args.model, "certificates": [
            dict(r.to_json(), model_mismatch=d) for r, d in zip(results, bound)]}, indent=1))
        return EXIT_OK if ok else EXIT_NEGATIVE
    if not results:
        print("[NOT VERIFIED] the file holds no certificate: nothing is proven")
    for r, diff in zip(results, bound):
        print(f"[{'VERIFIED' if r.proven and not diff else 'NOT VERIFIED'}] {r.theorem['statement']}")
        m = r.theorem["model"]
        print(f"    model: {m['states']} states, delays ({', '.join(m['delays'])}) s, "
              f"sha256 {m['sha256']}")
        if args.model:
            print(f"    the system of {args.model} exactly" if not diff else
                  f"    NOT the system of {args.model}: in the certificate {diff} as in the file")
        else:
            print("    (no MODEL given: not checked against a file; "
                  "delaystab verify CERT MODEL binds it)")
        for what, passed in r.checks:
            if not passed or args.verbose:
                print(f"    {'ok ' if passed else 'FAILED'} {what}")
    return EXIT_OK if ok else EXIT_NEGATIVE


def _verify_model(args):
    """The exact model of a network or raw file, as certify converts it."""
    from .exact_model import model_of
    from .spec import load
    from .symbolic.error_dde import derive

    spec = load(args.model)
    dde = derive(spec, _values(args.set))
    missing = getattr(dde, "free_parameters", None)
    if missing:
        raise SpecError("parameters " + ", ".join(missing) + " need values (--set)", file=args.model)
    try:
        return model_of(dde)
    except ValueError as err:
        raise SpecError(str(err), file=args.model) from None


def _cmd_validate(args) -> int:
    from .validate import validate

    bar = _progress(args, "validate: simulating")
    try:
        v = validate(args.file, values=_values(args.set), progress=bar)
    finally:
        _closing(bar)
    if args.json:
        _print_json(v.to_json())
        return EXIT_OK if v.agrees else EXIT_NEGATIVE
    print(v.name)
    cert = ("none" if v.certified is None else
            f"[{v.certified[0]:.8g}, {v.certified[1]:.8g}] s")
    margin = "inf" if v.margin is None else f"{v.margin:.8g} s"
    print(f"  certified range (Wirtinger): {cert}; exact delay margin: {margin}")
    print(f"  measured: the exponential rate of {v.measure} in runs with a constant reference")
    print(f"\n  {'tau [s]':>10} {'claim':<17} {'abscissa':>10} {'linear DDE':>11} {'full loop':>10} {'agrees':>7}")
    for c in v.checks:
        lin = "-" if c.linear_rate is None else f"{c.linear_rate:.5g}"
        non = "-" if c.nonlinear_rate is None else f"{c.nonlinear_rate:.5g}"
        print(f"  {c.tau:>10.5g} {c.claim:<17} {c.abscissa:>10.5g} {lin:>11} {non:>10} "
              f"{'yes' if c.agrees else 'NO':>7}" + (f"   {c.note}" if c.note else ""))
    for note in v.notes:
        print(f"  note: {note}")
    print(f"Verdict: the simulations {'agree' if v.agrees else 'DO NOT agree'} with the "
          "certificate and the exact spectrum.")
    return EXIT_OK if v.agrees else EXIT_NEGATIVE


def _cmd_report(args) -> int:
    from pathlib import Path

    from .report import build, render, write_pdf

    if not args.out.lower().endswith((".html", ".htm")):
        raise SpecError(f"the report is HTML: give a .html path, got {args.out!r}", key="-o")
    if args.pdf and not args.pdf.lower().endswith(".pdf"):
        raise SpecError(f"give a .pdf path, got {args.pdf!r}", key="--pdf")
    values = _values(args.set)
    shown = " ".join(["delaystab report", args.file, "-o", args.out]
                     + (["--quick"] if args.quick else [])
                     + [f"--set {s}" for s in (args.set or [])]
                     + (["--pdf", args.pdf] if args.pdf else [])
                     + (["--paper", args.paper] if args.pdf and args.paper != "a4" else []))
    bar = _progress(args, "report")

    def progress(stage, fraction):
        if bar is not None:
            bar(stage, fraction)
        elif not args.quiet and stage != "done":
            print(f"report: {stage} ...", file=sys.stderr, flush=True)

    try:
        data = build(args.file, values=values, quick=args.quick, progress=progress,
                     command=shown)
    finally:
        _closing(bar)
    html_text = render(data)
    Path(args.out).write_text(html_text, encoding="utf-8")
    if args.pdf:
        write_pdf(html_text, args.pdf, paper=args.paper)
    if args.json:
        _print_json({"file": args.file, "out": args.out, "pdf": args.pdf,
                     "verdict": data.verdict, "verdict_ok": data.verdict_ok,
                     "seconds": data.seconds, "bytes": len(html_text.encode())})
    else:
        print(data.verdict)
        print(f"wrote {args.out} ({len(html_text.encode()) / 1e3:.0f} kB)"
              + (f" and {args.pdf}" if args.pdf else ""))
    return EXIT_OK if data.verdict_ok else EXIT_NEGATIVE


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog="delaystab",
        description="Formal stability guarantees for networked robots over delayed links.",
        epilog="examples:\n  delaystab certify examples/paper_three_arms.yaml\n"
               "  delaystab report examples/paper_three_arms.yaml -o report.html\n"
               "  delaystab COMMAND --help\n"
               "Exit codes: 0 ok, 1 negative verdict, 2 bad input, 3 internal/solver failure.",
        formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--version", action="version", version=f"delaystab {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    common = argparse.ArgumentParser(add_help=False)
    common.add_argument("-q", "--quiet", action="store_true",
                        help="no progress display (warnings are still printed)")
    common.add_argument("-v", "--verbose", action="store_true",
                        help="more detail: every check (verify), the time taken (all)")

    p = sub.add_parser(
        parents=[common], name="derive", help="derive the error DDE zeta' = A zeta + sum B_k zeta(t - tau_k) + d(t)",
        description="Derive the sliding-phase error dynamics of a network file (seed eqs. "
                    "24-28) or read a raw linear DDE, and print them.",
        epilog="examples:\n  delaystab derive examples/paper_three_arms.yaml\n"
               "  delaystab derive examples/symbolic_ring.yaml --set a=2,h=0.4 --json\n"
               "  delaystab derive examples/paper_three_arms.yaml --latex",
        formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("file", help="a network file (YAML)")
    p.add_argument("--set", action="append", metavar="NAME=VALUE",
                   help="value of a parameter of the file (repeat, or separate with commas)")
    fmt = p.add_mutually_exclusive_group()
    fmt.add_argument("--json", action="store_true", help="print one JSON object (floats)")
    fmt.add_argument("--latex", action="store_true", help="print the equations in LaTeX")
    p.set_defaults(run=_cmd_derive)

    p = sub.add_parser(
        parents=[common], name="exact", help="exact roots, delay margin and stability intervals",
        description="Exact stability analysis of the file's linear DDE: the rightmost "
                    "characteristic roots (spectral collocation, Newton-polished), every "
                    "imaginary-axis crossing of the delay ray, the stability intervals and "
                    "the delay margin, cross-checked; Padé predictions beside them. Exit code "
                    "0 when stable at the nominal delay, 1 when not.",
        epilog="examples:\n  delaystab exact examples/benchmarks/gu_p192.yaml\n"
               "  delaystab exact examples/paper_three_arms.yaml --plot chart.png --gain-range 0.2:4\n"
               "  delaystab exact examples/symbolic_ring.yaml --set a=2,h=0.4 --json",
        formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("file", help="a network file (YAML)")
    p.add_argument("--set", action="append", metavar="NAME=VALUE", help="parameter values")
    p.add_argument("--tau", type=float, help="compute the roots at this (largest) delay [s]")
    p.add_argument("--roots", type=int, default=10, metavar="K", help="rightmost roots (10)")
    p.add_argument("--tau-max", type=float, help="examine delays up to this [s] "
                   "(default: max(10, 10 x nominal))")
    p.add_argument("--plot", metavar="PATH", help="write a stability chart (PNG or SVG)")
    p.add_argument("--gain-range", metavar="[NAME=]LO:HI[:N]",
                   help="add to the chart the abscissa against a parameter of the file, or "
                        "against a factor on all coupling weights (no NAME)")
    p.add_argument("--method", choices=["auto", "sweep", "kronecker"], default="auto",
                   help="how to find the crossings (default auto)")
    p.add_argument("--pade", dest="pade", action="store_true", default=False,
                   help="compare with Padé approximations of order 1-8 (default off, as in "
                        "the library)")
    p.add_argument("--no-pade", dest="pade", action="store_false", help=argparse.SUPPRESS)
    p.add_argument("--gains", action="store_true", help="exact peak (L2) gains")
    p.add_argument("--no-check", action="store_true", help="skip the cross-check")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(run=_cmd_exact)

    p = sub.add_parser(
        parents=[common], name="proofs", help="run the machine-checked derivations of the seed's analysis",
        description="Derive, with sympy, the seed's equations and the theorems delaystab relies "
                    "on, and print a checklist: each statement with its verdict (confirmed, "
                    "corrected or refuted, as derived) and the details or counter-example.",
        epilog="exit codes: 0 every proof holds, 1 a step of a proof failed, 3 a proof could not "
               "run.\nexamples:\n  delaystab proofs\n  delaystab proofs --json\n"
               "  delaystab proofs 3 7b",
        formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("ids", nargs="*", metavar="ID",
                   help="run only these proofs (an id such as 7b or 3-lyapunov-reaching, or a "
                        "script name)")
    p.add_argument("--json", action="store_true",
                   help='print a JSON list of {"id", "statement", "seed_equations", "verdict", '
                        '"details"}')
    p.set_defaults(run=_cmd_proofs)

    p = sub.add_parser(
        parents=[common], name="certify", help="certify delay margins with verified Lyapunov-Krasovskii LMIs",
        description="Search, for each Lyapunov-Krasovskii criterion, the largest delay it "
                    "certifies (every returned matrix proven definite in ball arithmetic, "
                    "no trust in the solver), beside the exact margin, and decide the "
                    "file's nominal delay. Exit code 0 when the nominal delay is certified, "
                    "1 when not, 2 on bad input, 3 on a solver or internal failure.",
        epilog="examples:\n  delaystab certify examples/paper_three_arms.yaml\n"
               "  delaystab certify examples/benchmarks/gu_p192.yaml --method bessel-legendre "
               "--order 3 --kind point\n"
               "  delaystab certify examples/benchmarks/gu_p193.yaml --out cert.json && "
               "delaystab verify cert.json",
        formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("file", help="a network file (YAML)")
    p.add_argument("--set", action="append", metavar="NAME=VALUE", help="parameter values")
    p.add_argument("--method", choices=["delay-independent", "jensen", "wirtinger",
                                        "bessel-legendre", "coupled-bessel-legendre"],
                   help="one criterion (default: the hierarchy up to Bessel-Legendre N=3; "
                        "coupled-bessel-legendre: several commensurate delays, one functional "
                        "over the stacked history)")
    p.add_argument("--order", type=int, metavar="N", help="Bessel-Legendre order (default 2)")
    p.add_argument("--kind", choices=["point", "range", "time-varying"],
                   help="the claim searched (default: range and point, and time-varying when "
                        "the file's delay is)")
    p.add_argument("--rate", type=_exact_number, metavar="MU",
                   help="rate bound |tau'(t)| <= MU for time-varying claims, read exactly "
                        "(default: the file's; none given: any rate). Below the file's bound, "
                        "or for a delay whose rate the file does not bound, the certificates "
                        "are shown as assumptions and do not certify the file's delay")
    p.add_argument("--decay", type=float, metavar="ALPHA",
                   help="also certify a decay rate e^(-ALPHA t): the largest delay with it, "
                        "and the best rate at the nominal delay [1/s]")
    p.add_argument("--l2", action="store_true",
                   help="also certify a bound on the L2 gain from d(t) to zeta at the nominal "
                        "delay, beside the exact peak gain")
    p.add_argument("--solver", choices=["auto", "clarabel", "scs"], default="auto",
                   help="SDP solver (auto: Clarabel for small problems; SCS, warm-started, with "
                        "Clarabel as the fallback for large ones)")
    p.add_argument("--tau-max", type=float, metavar="T",
                   help="largest delay searched when the margin is infinite [s]")
    p.add_argument("--out", metavar="CERT.json", help="write the certificates")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(run=_cmd_certify)

    p = sub.add_parser(
        parents=[common], name="verify", help="re-check certificates without any solver",
        description="Derive the theorem each certificate states from its exact model and what "
                    "it proves (the trusted kernel, delaystab.kernel), rebuild every matrix "
                    "inequality from the decision matrices and prove each definite in ball "
                    "arithmetic; with MODEL, require the certificate's model to be exactly that "
                    "file's system. Exit code 0 when every certificate is proven, 1 when one is "
                    "not, 2 when the file is unreadable.",
        epilog="example:\n  delaystab verify cert.json examples/benchmarks/gu_p192.yaml --verbose",
        formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("file", help="a certificate file written by delaystab certify --out")
    p.add_argument("model", nargs="?", help="the network or raw-system file the certificates "
                   "must be about (re-derived exactly and compared)")
    p.add_argument("--set", action="append", default=[], metavar="NAME=VALUE",
                   help="a parameter value for MODEL")
    p.add_argument("--json", action="store_true")
    p.set_defaults(run=_cmd_verify)

    p = sub.add_parser(
        parents=[common], name="validate", help="check simulations against the certificate and the exact spectrum",
        description="Simulate the file's system at delays inside the certified range and beyond "
                    "the exact margin (or at long delays when it is stable for every delay): the "
                    "linear error DDE and, with robots, the full nonlinear arms, with a constant "
                    "reference; compare the measured exponential rate of the distance to "
                    "consensus (or of the state) with the spectral abscissa. Exit code 0 when "
                    "everything agrees, 1 when not.",
        epilog="example:\n  delaystab validate examples/self_delayed_ring.yaml",
        formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("file", help="a network file (YAML), one delay")
    p.add_argument("--set", action="append", metavar="NAME=VALUE", help="parameter values")
    p.add_argument("--json", action="store_true")
    p.set_defaults(run=_cmd_validate)

    p = sub.add_parser(
        parents=[common], name="simulate", help="simulate the networked SMC arms (or the linear error DDE) in time",
        description="Integrate the full nonlinear closed loop of the file's robots (seed eqs. "
                    "6-13), or its linear sliding-phase error DDE (--linear, or a file without "
                    "a robot section; a raw DDE starts from x = 1), and print a summary.",
        epilog="examples:\n  delaystab simulate examples/paper_three_arms.yaml --plot run.png\n"
               "  delaystab simulate examples/paper_three_arms.yaml --sweep-tau 0:1:200 "
               "--record-dt 0.01 --out sweep.npz\n"
               "  delaystab simulate examples/paper_three_arms.yaml --linear --out zeta.csv\n"
               "exit codes: 0 ok, 2 bad input, 3 a run blew up (see the message)",
        formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("file", help="a network file (YAML)")
    p.add_argument("--tau", type=float, metavar="X", help="one constant delay [s] for every edge")
    p.add_argument("--sweep-tau", metavar="A:B:N", help="a batch of N delays from A to B [s]")
    p.add_argument("--t-end", type=float, metavar="T", help="end time [s] (file: simulation.t_end)")
    p.add_argument("--dt", type=float, metavar="DT", help="step [s] (file: simulation.dt)")
    p.add_argument("--record-dt", type=float, metavar="R",
                   help="interval between recorded samples [s] (default: every step)")
    p.add_argument("--linear", action="store_true", help="integrate the linear error DDE")
    p.add_argument("--set", action="append", metavar="NAME=VALUE",
                   help="value of a parameter of the file")
    p.add_argument("--out", metavar="FILE", help="save the arrays (.npz) or a table (.csv)")
    p.add_argument("--plot", metavar="PNG", help="save a figure of the run(s)")
    p.add_argument("--json", action="store_true", help="print the summary as JSON")
    p.set_defaults(run=_cmd_simulate)

    p = sub.add_parser(
        parents=[common], name="report", help="write one self-contained HTML report: derivation, exact analysis, "
                       "certificates, simulations, proofs",
        description="Run every analysis on the file (derive, exact, certify, simulate and "
                    "validate, proofs) and write one self-contained HTML document: figures "
                    "embedded, styles inline, equations in MathML (no network access needed "
                    "to view it). Exit code 0 when the nominal delay is certified, 1 when not.",
        epilog="examples:\n  delaystab report examples/paper_three_arms.yaml -o report.html\n"
               "  delaystab report examples/benchmarks/gu_p192.yaml -o gu.html --quick\n"
               "  delaystab report examples/paper_three_arms.yaml -o r.html --pdf r.pdf  "
               "(A4; needs Chromium, or pip install 'delaystab[pdf]')\n"
               "  delaystab report examples/paper_three_arms.yaml -o r.html --pdf r.pdf "
               "--paper letter",
        formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("file", help="a network file (YAML)")
    p.add_argument("-o", "--out", required=True, metavar="REPORT.html", help="the HTML file to write")
    p.add_argument("--pdf", metavar="REPORT.pdf",
                   help="also write a PDF (headless Chromium when installed, else WeasyPrint)")
    p.add_argument("--paper", choices=("a4", "letter"), default="a4",
                   help="the PDF's paper size (default: a4)")
    p.add_argument("--quick", action="store_true",
                   help="skip the long simulations (nonlinear arms and validation)")
    p.add_argument("--set", action="append", metavar="NAME=VALUE", help="parameter values")
    p.add_argument("--json", action="store_true",
                   help='print {"file", "out", "pdf", "verdict", "verdict_ok", "seconds", "bytes"}')
    p.set_defaults(run=_cmd_report)
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if not getattr(args, "run", None):
        parser.print_help()
        return EXIT_INPUT
    import time
    t0 = time.perf_counter()
    try:
        rc = args.run(args)
        if getattr(args, "verbose", False):
            print(f"delaystab {args.command}: {time.perf_counter() - t0:.2f} s, exit code {rc}",
                  file=sys.stderr)
        return rc
    except SpecError as err:
        if err.file is None and getattr(args, "file", None) and err.key != "--set":
            err = err.located(file=args.file)
        print(str(err), file=sys.stderr)
        return EXIT_INPUT
    except DelaystabError as err:
        print(f"delaystab: {err}", file=sys.stderr)
        return EXIT_FAILURE
    except BrokenPipeError:               # the reader (e.g. head) closed the pipe: not an error
        import os
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return EXIT_OK
    except KeyboardInterrupt:
        print("delaystab: interrupted", file=sys.stderr)
        return 130
    except Exception as err:              # a bug: one line, exit 3 (DELAYSTAB_DEBUG=1: traceback)
        import os
        if os.environ.get("DELAYSTAB_DEBUG"):
            raise
        print(f"delaystab: internal error: {type(err).__name__}: {err} "
              "(set DELAYSTAB_DEBUG=1 for the traceback)", file=sys.stderr)
        return EXIT_FAILURE
