"""certify's anytime table: the cost model, the choice of the next step, the budget, and
Ctrl-C (SIGINT) returning the rows finished so far with their certificates."""

import json
import os
import signal
import subprocess
import sys
import time

import pytest

from delaystab.lmi import anytime
from delaystab.lmi.anytime import CostModel, Step, _dominated

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def path_network(p: int, dof: int = 3) -> str:
    """A pinned path of p agents with a full SPD weight per edge, self-delayed: no
    structure to split (30 states and more: beyond the crossing set's kernel budget)."""
    import random
    rng = random.Random(7 * p + dof)
    agents = [f"A{i + 1}" for i in range(p)]
    lines = [f"name: pinned path of {p}", f"dof: {dof}", f"agents: [{', '.join(agents)}]",
             "coupling:", "  scheme: self-delayed", "  edges:"]
    for i in range(p - 1):
        m = [[rng.uniform(-0.6, 0.6) for _ in range(dof)] for _ in range(dof)]
        s = [[round(sum(m[r][k] * m[c][k] for k in range(dof)) + (r == c), 2)
              for c in range(dof)] for r in range(dof)]
        s = [[s[min(r, c)][max(r, c)] for c in range(dof)] for r in range(dof)]
        w = "[" + ", ".join("[" + ", ".join(f"{x:g}" for x in row) + "]" for row in s) + "]"
        lines.append(f"    - {{between: [{agents[i]}, {agents[i + 1]}], weight: {w}}}")
    lines += ["  pinning: {A1: 1.0}", "delay:", "  tau: 0.05"]
    return "\n".join(lines) + "\n"


def test_the_cost_model_scales_each_kind_from_its_own_measurement():
    model = CostModel()
    model.observe(None, 100, 8.0, 4)                  # 2 s per solve at 100 coordinates
    assert model.predict(None, 200) == pytest.approx(2.0 * 8 * anytime.SOLVES)   # v^3
    model.observe("agent", 100, 1.0, 2)               # 0.5 s per solve
    assert model.predict("neighbour", 300) == pytest.approx(0.5 * 9 * anytime.SOLVES)  # v^2
    assert model.predict(None, 200) == pytest.approx(16.0 * anytime.SOLVES)    # unchanged


def test_the_strongest_step_is_a_higher_order_and_the_agent_pattern_last():
    steps = [Step("jensen", None, None, 1), Step("wirtinger", None, "neighbour", 1),
             Step("bessel-legendre", 3, "agent", 1), Step("wirtinger", None, None, 1)]
    ordered = sorted(steps, key=lambda s: s.rank, reverse=True)
    assert [s.key for s in ordered] == [("wirtinger", None, None),
                                        ("wirtinger", None, "neighbour"),
                                        ("jensen", None, None), ("bessel-legendre", 3, "agent")]


def test_a_step_is_dominated_by_a_row_of_a_higher_order_and_a_weaker_restriction():
    ran = {("bessel-legendre", 2, None), ("jensen", None, "agent")}
    assert _dominated("wirtinger", None, "neighbour", ran)
    assert _dominated("jensen", None, "agent", ran)
    assert not _dominated("bessel-legendre", 3, "agent", ran)
    assert not _dominated("bessel-legendre", 3, None, ran)


def test_budget_zero_runs_the_cheap_rows_only_and_a_small_budget_names_what_is_left(tmp_path):
    """30 states: the default rows, then (budget 12 s) the escalation runs what fits and
    names the rest with its predicted cost; every row at most the exact margin."""
    import delaystab
    f = tmp_path / "path10.yaml"
    f.write_text(path_network(10))
    quick = delaystab.certify(f, budget=0)
    assert not any("not run," in n for n in quick.notes)
    t0 = time.perf_counter()
    small = delaystab.certify(f, budget=12)
    elapsed = time.perf_counter() - t0
    note = next(n for n in small.notes if n.startswith("not run,"))
    assert "predicted" in note or "~" in note
    assert len(small.rows) >= len(quick.rows)
    margin = small.exact.delay_margin
    for row in small.rows:
        if row.certificate is not None and row.tau_certified is not None:
            assert row.tau_certified <= margin * (1 + 1e-12)
    assert elapsed < 12 + 60          # a started step runs to its end; none is started late


def test_ctrl_c_returns_the_rows_finished_and_writes_their_certificates(tmp_path):
    """SIGINT during certify: exit with the verdict of the rows finished (0 or 1, not 130),
    a note saying so, and --out's certificates re-proven by verify."""
    f, out = tmp_path / "path12.yaml", tmp_path / "cert.json"
    f.write_text(path_network(12))
    env = dict(os.environ, PYTHONPATH=ROOT + os.pathsep + os.environ.get("PYTHONPATH", "")) \
        if os.environ.get("DELAYSTAB_TEST_SOURCE") else dict(os.environ)
    proc = subprocess.Popen([sys.executable, "-m", "delaystab", "certify", str(f), "--out",
                             str(out), "--json", "--budget", "600"], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, env=env)
    time.sleep(9.0)
    proc.send_signal(signal.SIGINT)
    stdout, stderr = proc.communicate(timeout=300)
    assert proc.returncode in (0, 1), stderr
    data = json.loads(stdout)
    assert any("interrupted (Ctrl-C)" in n for n in data["notes"])
    assert out.exists()
    bundle = json.loads(out.read_text())
    if bundle["certificates"]:
        verified = subprocess.run([sys.executable, "-m", "delaystab", "verify", str(out), str(f)],
                                  capture_output=True, text=True, env=env)
        assert verified.returncode == 0, verified.stdout + verified.stderr


def test_the_progress_line_names_the_step_the_best_ratio_and_the_time_left(monkeypatch):
    """Each escalation step reports, before it starts, its label, the best range ratio so
    far and the seconds left of the budget (the searches themselves replaced by instant
    uncertified rows, so the test costs no solve)."""
    import re
    import delaystab
    from delaystab.exact_analysis.analysis import stability_set
    from delaystab.lmi import claims
    from delaystab.lmi.blocks import analysed
    from delaystab.lmi.result import ClaimKind, Row
    from delaystab.lmi.system import cert_system
    dde = delaystab.derive(os.path.join(ROOT, "examples", "literature", "gu_p192.yaml"))
    system = cert_system(dde)
    exact = stability_set(analysed(system), check=False)
    ran = []

    def instant(system, method, order, kind, exact, cap, solver, rtol, sparsity=None):
        ran.append((method, order))
        return Row(method, order, ClaimKind.RANGE, None, 0.01, 1, "stub")
    monkeypatch.setattr(claims, "search_window", instant)
    calls = []
    new, notes = anytime.escalate(dde, system, [], exact, 10.0, "auto",
                                  time.perf_counter() + 500, lambda label, f: calls.append(label))
    assert len(calls) == len(ran) == len(new) > 0
    for label in calls:
        m = re.fullmatch(r"(.+): best (\d\.\d\d) of exact, (\d+) s left", label)
        assert m and m.group(2) == "0.00" and 480 <= int(m.group(3)) <= 500
    assert calls[0].startswith("Bessel-Legendre N=3")     # the strongest step first


def test_rows_at_the_target_already_escalate_nothing_and_add_no_note():
    """A self-delayed ring of four two-DOF arms: the cheap rows certify 0.99997 of the exact
    margin, so the escalation neither runs a step nor repeats, in a note of its own, what the
    table's note already says of the order it skipped."""
    import delaystab
    agents = ["A1", "A2", "A3", "A4"]
    text = ("name: ring\ndof: 2\nagents: [A1, A2, A3, A4]\ncoupling:\n  scheme: self-delayed\n"
            "  edges:\n" + "".join(f"    - {{between: [{agents[i]}, {agents[(i + 1) % 4]}], "
                                   "weight: 1.0}\n" for i in range(4))
            + "delay:\n  tau: 0.05\n\nrobot:\n  model: planar-rods\n"
            "  links: [{mass: 1.0, length: 0.3}, {mass: 0.5, length: 0.25}]\n"
            "controller: {lambda: 3.0, K: 8.0, boundary_layer: 0.02}\n"
            "reference:\n  q_d: [\"0.4*sin(0.5*t)\", \"0.2*sin(0.5*t)\"]\n")
    result = delaystab.certify(delaystab.loads(text), budget=0)
    rows = [r for r in result.rows if r.method != "crossing-set"]
    from delaystab.lmi.result import home_window
    assert anytime.ratio(rows, home_window(result.exact)) >= anytime.TARGET
    assert anytime.escalate(result.system, result.system, rows, result.exact, 10.0, "auto",
                            time.perf_counter() + 100) == ([], [])
