"""Several commensurate delays: tightness and cost of the partitioned Bessel–Legendre
criterion (`delaystab.kernel.bessel_legendre`, orders 1-3) against the coupled one
(`delaystab.kernel.multiple_delay`, orders 1-2) (issue 12, item 3).

Systems (2-3 commensurate delays, 1-6 states), the exact stability set from
`delaystab.crossings.stability_intervals`:
- scalar:  x' = -2 x + x(t - h) - 2 x(t - 2h), exact margin 3 pi / 2 (stability relies on the
           interplay of the two delays);
- G4:      Peet's Example D (shared/benchmarks/literature.md), delays tau/2, tau, unstable at 0;
- chain3:  3 states, delays h, 2h, 3h, stable at 0;
- osc4:    two coupled oscillators (4 states), delays h and 3h (a missing middle delay);
- net6:    3 delayed-feedback oscillators in a ring (6 states), self feedback at h, neighbour
           coupling at 2h and 3h: unstable at h = 0, stable on a window.

For each system, criterion and kind of claim (point: the largest single h proven; range:
the table's covering of the exact interval by pieces, `delaystab.lmi.claims.search_window`), the certified
value, its ratio to the exact upper end, the solves, the wall time and the process CPU time
(the machine may be shared: CPU time is the fairer cost). Every certificate is checked
against the exact set by the search itself (a violation raises). A row over the budget is
stopped and printed as such.

Run:  python benchmarks/several_delays.py [--systems scalar G4 chain3 osc4 net6]
          [--criteria BL1 BL2 BL3 C1 C2] [--kinds point range] [--rtol 1e-4]
          [--budget 300] [--json out.json]
(solves "75/9p": 75 solves for a range covered by 9 pieces; "cover": the certified range's
length over the exact interval's.)

Measured 2026-12-16 (rtol 1e-4, a 2-core machine shared with other jobs: wall >> cpu),
ratio of the certified upper end to the exact one, cpu seconds [solves]:

  point    BL1            BL2            BL3             C1             C2             C3
  scalar   0.3076 0.2     0.4895 0.2     0.5503 0.4      0.8385 0.1     0.9845 0.2     0.9990 0.3
  G4       0.9507 0.2     0.9991 0.5     0.9999 0.7      0.9655 0.2     0.9996 0.4     0.9999 0.9
  chain3   0.8405 1.3     0.9714 10.6    0.9985 26.1     0.9950 1.3     0.9999 4.0     0.9999 12.3
  osc4     0.8822 1.2     0.9636 2.7     0.9661 10.6     0.8938 3.4     0.9947 23.8    > 120 s wall
  net6     0.8777 18.0    > 120 s wall   > 120 s wall    0.9019 36.5    0.9941 185.5 [12]  > 120 s wall

Range claims, measured again after ranges came to be covered by widened point solutions
(`delaystab.lmi.covering`; same day, rtol 1e-4, the machine loaded by other jobs: compare the
solves more than the seconds), certified interval, ratio of its upper end to the exact one,
solves / pieces, cpu seconds:

  scalar  BL2 [0, 4.61371]            0.4895  44/15p   0.9   C1 [0, 7.90227] 0.8385 30/5p 0.5
          C2  [0, 9.27859]            0.9845  16/1p    0.4
  G4      BL2 [0.20245, 1.37103]      0.9991  78/18p   5.2   C1 [0.20326, 1.32488] 0.9655 77/25p 2.2
          C2  [0.20245, 1.37171]      0.9996  70/19p   4.7   (before: C2 [0.20245, 1.3717], 44 two-point solves, 4.1 s)
  chain3  BL2 [0, 3.52548]            0.9714  34/8p   44.2   C1 [0, 3.61129] 0.9951 19/3p 4.5
          C2  [0, 3.62875]            0.9999   9/1p   18.4
  osc4    BL2 [0.52717, 4.78799]      0.9636  88/47p  62.5   C1 [0.5344, 4.4412] 0.8938 102/50p 92.1
          C2  over the 300 s budget (before: BL2, C1 and C2 all over 300 s)
  net6    C1  [1.0065, 4.4198]        0.8989  73/42p   390   (before: over 1400 s wall, 756 s cpu)
          point C1 4.43421 0.9019, 18 solves, 101 s cpu on the loaded machine (36.5 s above)

What this says: at 6 states and 3 delays a point certificate reaches 0.90 of exact within a
minute of solver time (coupled N=1), a range certificate reaches 0.90 too but needs 6-7
minutes: one solve of the 42-row programme takes 3-5 s in Clarabel (its KKT system is
effectively dense, about 2,300 square), and one set of decision matrices holds on only a few
per cent of the delay (42 pieces; keeping less of a point solution's slack at the ends does
not widen them: KEEP 0.1, 0.02, 0.005 gave 25, 30, 25 pieces on G4; a likely cause, not
measured, is that the functional's best matrices change with the delay, its Legendre
moments scaling with h). The order-2 programme (60 rows) costs about
15 s a solve, so it is not in the default table at this size (`SEVERAL_MAX_ROWS`).
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

import delaystab  # noqa: E402
from delaystab import LinearDDE  # noqa: E402
from delaystab.crossings import stability_intervals  # noqa: E402
from delaystab.kernel import multiple_delay  # noqa: E402
from delaystab.lmi import certificate, claims, result, search  # noqa: E402
from delaystab.lmi.system import cert_system  # noqa: E402

CRITERIA = {"BL1": ("bessel-legendre", 1), "BL2": ("bessel-legendre", 2),
            "BL3": ("bessel-legendre", 3), "C1": ("coupled-bessel-legendre", 1),
            "C2": ("coupled-bessel-legendre", 2), "C3": ("coupled-bessel-legendre", 3)}


def scalar():
    return LinearDDE.from_matrices(np.array([[-2.0]]), [(np.array([[1.0]]), 1.0),
                                                         (np.array([[-2.0]]), 2.0)])


def g4():
    return delaystab.derive(ROOT / "examples" / "benchmarks" / "peet_example_d.yaml").numeric()


def chain3():
    A = np.array([[-1.0, 0.5, 0.0], [0.0, -1.0, 0.5], [0.2, 0.0, -1.0]])
    B1 = np.array([[-1.0, 0.0, 0.0], [0.0, 0.6, 0.0], [0.0, 0.0, -0.8]])
    B2 = np.array([[0.0, 0.0, 0.6], [-1.2, 0.0, 0.0], [0.0, 0.8, 0.0]])
    B3 = np.array([[0.8, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, 0.6]])
    return LinearDDE.from_matrices(A, [(B1, 1.0), (B2, 2.0), (B3, 3.0)])


def osc4():
    A0 = np.array([[0.0, 1.0], [-2.0, 0.1]])
    A = np.kron(np.eye(2), A0) + np.array([[0, 0, 0, 0], [0, 0, 0.1, 0], [0, 0, 0, 0], [0.1, 0, 0, 0]])
    B1 = np.kron(np.eye(2), np.array([[0.0, 0.0], [1.0, 0.0]]))
    B3 = np.kron(np.array([[0.0, 1.0], [1.0, 0.0]]), np.array([[0.0, 0.0], [0.15, 0.0]]))
    return LinearDDE.from_matrices(A, [(B1, 1.0), (B3, 3.0)])


def net6(eps2=0.2, eps3=-0.1):
    """Three copies of G2's oscillator (x'' - 0.1 x' + 2 x = x(t - h): unstable without
    delay) in a ring, each also fed its neighbours' positions at 2h and 3h."""
    A0 = np.array([[0.0, 1.0], [-2.0, 0.1]])
    C = np.array([[0.0, 0.0], [1.0, 0.0]])
    ring = np.roll(np.eye(3), 1, axis=1)
    A = np.kron(np.eye(3), A0)
    return LinearDDE.from_matrices(A, [(np.kron(np.eye(3), C), 1.0),
                                       (eps2 * np.kron(ring, C), 2.0),
                                       (eps3 * np.kron(ring.T, C), 3.0)])


SYSTEMS = {"scalar": scalar, "G4": g4, "chain3": chain3, "osc4": osc4, "net6": net6}


class OverBudget(Exception):
    pass


def register():
    """The coupled criterion under the name it will be registered with (certificate.py's
    CRITERIA is not edited here)."""
    certificate.CRITERIA.setdefault(
        "coupled-bessel-legendre",
        lambda system, ops, order=2, **_: multiple_delay.program(system, ops, order))


def run(dde, key, kind, rtol, budget):
    method, order = CRITERIA[key]
    system = cert_system(dde)
    exact = stability_intervals(dde, check=False)
    cap = max(10.0, 10.0 * float(system.tau_max)) / float(system.tau_max)
    deadline = time.perf_counter() + budget
    original = search.Certifier.attempt

    def attempt(self, points):
        if time.perf_counter() > deadline:
            raise OverBudget
        return original(self, points)
    search.Certifier.attempt = attempt
    t0, c0 = time.perf_counter(), time.process_time()
    try:
        if kind == "point":
            row = point(system, method, order, exact, cap, rtol)
        else:
            row = claims.search_window(system, method, order, kind, exact, cap, "auto", rtol)
        status = "ok"
    except OverBudget:
        row, status = None, f"over budget ({budget:g} s)"
    finally:
        search.Certifier.attempt = original
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    tau = float(system.tau_max)
    out = {"criterion": key, "kind": kind, "status": status, "wall": wall, "cpu": cpu,
           "solves": None if row is None else row.solves}
    home = next(((lo, hi) for lo, hi in exact.intervals if lo <= 1 and (hi is None or 1 < hi)),
                exact.intervals[0] if exact.intervals else None)
    out["exact"] = None if home is None else [home[0] * tau, None if home[1] is None else home[1] * tau]
    c = None if row is None else row.certificate
    if c is not None:
        lo, hi = c.interval
        out["certified"] = [lo, hi]
        out["ratio"] = None if home is None or home[1] is None else hi / (home[1] * tau)
        if kind == "range":
            out["pieces"] = len(c.pieces)
            if home is not None and home[1] is not None:
                out["coverage"] = (hi - lo) / ((home[1] - home[0]) * tau)
    elif row is not None:
        out["status"] = "not certified"
    return out


def point(system, method, order, exact, cap, rtol):
    """The upper end of the table's point search (`delaystab.lmi.claims.search_window` also searches for the
    lowest point certificate of a system unstable without delay; not timed here), plus one
    attempt 0.1% beyond the exact end, which must fail (the search itself never looks
    there, so it could not see a criterion that proves too much)."""
    sound = [(lo, hi) for lo, hi in exact.intervals]
    home = next(((lo, hi) for lo, hi in sound if lo <= 1 and (hi is None or 1 < hi)), sound[0])
    top = cap if home[1] is None else home[1] * (1 - 1e-9)
    cert = search.Certifier(system, certificate.builder(method), 1, "auto", {"order": order})
    best = search.largest(lambda r: cert.attempt([search.rational(r)]), top, rtol=rtol,
                          open_top=home[1] is not None)
    c = None
    if home[1] is not None:
        # the search is capped at the exact end: one attempt just beyond it must fail
        beyond = search.rational(home[1] * 1.001, down=False)
        if cert.attempt([beyond]).verified:
            raise RuntimeError(f"soundness violation: {method} N={order} proved factor "
                               f"{float(beyond)} beyond the exact {home[1]}")
    if best is not None:
        r = best.points[0]
        search.check_sound(method, float(r), float(r), sound)
        c = certificate.Certificate(system, method, order, "point", (r, r), (), True)
    return result.Row(method, order, result.ClaimKind.POINT, c, 0.0, cert.solves)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--systems", nargs="+", default=list(SYSTEMS))
    ap.add_argument("--criteria", nargs="+", default=["BL1", "BL2", "BL3", "C1", "C2"])
    ap.add_argument("--kinds", nargs="+", default=["point", "range"])
    ap.add_argument("--rtol", type=float, default=1e-4)
    ap.add_argument("--budget", type=float, default=300.0, help="seconds (wall) per row")
    ap.add_argument("--json", type=Path)
    args = ap.parse_args(argv)
    register()
    results = []
    print(f"{'system':7} {'n':>2} {'delays':14} {'crit':4} {'kind':5} {'certified':>22} "
          f"{'exact':>22} {'ratio':>7} {'cover':>6} {'solves':>6} {'wall s':>7} {'cpu s':>7}")
    for name in args.systems:
        dde = SYSTEMS[name]()
        delays = ",".join(f"{t:g}" for t in dde.taus)
        for key in args.criteria:
            for kind in args.kinds:
                r = run(dde, key, kind, args.rtol, args.budget)
                r.update(system=name, states=dde.n_states, delays=list(dde.taus))
                results.append(r)
                ex = r["exact"]
                ex_s = "-" if ex is None else (f"[{ex[0]:.5g}, {ex[1]:.6g})" if ex[1] is not None
                                               else f"[{ex[0]:.5g}, inf)")
                if "certified" in r:
                    lo, hi = r["certified"]
                    cert_s = f"{hi:.6g}" if kind == "point" else f"[{lo:.5g}, {hi:.6g}]"
                else:
                    cert_s = r["status"]
                ratio = "-" if r.get("ratio") is None else f"{r['ratio']:.4f}"
                cover = "-" if r.get("coverage") is None else f"{r['coverage']:.3f}"
                solves = "-" if r["solves"] is None else str(r["solves"])
                if r.get("pieces"):
                    solves += f"/{r['pieces']}p"
                print(f"{name:7} {dde.n_states:>2} {delays:14} {key:4} {kind:5} {cert_s:>22} "
                      f"{ex_s:>22} {ratio:>7} {cover:>6} {solves:>6} {r['wall']:7.1f} "
                      f"{r['cpu']:7.1f}", flush=True)
    if args.json:
        args.json.write_text(json.dumps(results, indent=1))


if __name__ == "__main__":
    main()
