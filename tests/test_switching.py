"""Switching communication graphs (`delaystab.model.switching`): the file's
``coupling.modes`` / ``coupling.switching`` and ``simulation.switching``, the per-mode
derivation, the switching schedule, and what derive / exact / certify say."""

import json
import tempfile
from pathlib import Path
import subprocess
import sys

import numpy as np
import pytest

import delaystab
from delaystab.model import switching as sw
from delaystab.model.network import Network
from delaystab.symbolic.switching import mode_systems
from delaystab.errors import SpecError
from delaystab.spec.network_file import loads
from delaystab.symbolic.error_dde import derive

from conftest import EXAMPLES, ROOT

HEAD = """name: t
dof: 1
agents: [R1, R2, R3]
delay: {tau: 0.2}
"""
RING = "[{between: [R1, R2], weight: 1}, {between: [R2, R3], weight: 1}, " \
       "{between: [R3, R1], weight: 1}]"
PATH = "[{between: [R1, R2], weight: 2}, {from: R2, to: R3, weight: 1}]"


def switching_file(coupling: str, simulation: str = "") -> str:
    return HEAD + "coupling:\n" + coupling + (f"simulation: {simulation}\n" if simulation else "")


GOOD = switching_file(f"""  scheme: cross-coupled
  modes:
    - {{edges: {RING}}}
    - {{edges: {PATH}, pinning: {{R1: 1.5}}}}
  switching: {{dwell: 0.5}}
""")


def test_a_switching_network_is_its_own_type_holding_ordinary_networks():
    net = loads(GOOD)
    assert isinstance(net, sw.SwitchingNetwork) and net.switching == 0.5 and len(net.modes) == 2
    ring, path = net.modes
    assert [e.label for e in ring.edges] == ["R1-R2", "R2-R3", "R3-R1"]
    assert [e.label for e in path.edges] == ["R1-R2", "R2->R3"]
    assert path.pinning[0][0] == "R1" and not ring.pinning
    assert not hasattr(net, "edges") and not hasattr(net, "pinning")   # no "first mode" stand-in
    assert all(isinstance(m, Network) and m.scheme == "cross-coupled" for m in net.modes)
    assert all(m.agents == net.agents and m.delay == net.delay for m in net.modes)
    assert path.edges[1].key == "coupling.modes[1].edges[1]"
    plain = loads(HEAD + f"coupling: {{edges: {RING}}}\n")
    assert isinstance(plain, Network) and not hasattr(plain, "modes")
    assert sw.graphs(net) == net.modes and sw.graphs(plain) == (plain,)
    arbitrary = loads(GOOD.replace("{dwell: 0.5}", "arbitrary"))
    assert arbitrary.switching == "arbitrary"


def test_mode_derivation_equals_the_plain_file_of_that_mode():
    net = loads(GOOD)
    modes = mode_systems(net)
    for k, graph in enumerate((RING, PATH)):
        pin = "  pinning: {R1: 1.5}\n" if k == 1 else ""
        plain = derive(loads(HEAD + f"coupling:\n  edges: {graph}\n" + pin))
        assert modes[k].A == plain.A and modes[k].terms == plain.terms
        assert modes[k].forcing == plain.forcing
    with pytest.raises(SpecError, match="derive_modes") as err:   # no silent "mode 0"
        derive(net)
    assert err.value.key == "coupling.modes"


@pytest.mark.parametrize("coupling, key, words", [
    (f"  modes: [{{edges: {RING}}}, {{edges: {PATH}}}]\n  edges: {RING}\n  switching: arbitrary\n",
     "coupling.edges", "not coupling.edges too"),
    ("  modes: []\n  switching: arbitrary\n", "coupling.modes", "at least 2 modes, got 0"),
    (f"  modes: [{{edges: {RING}}}]\n  switching: arbitrary\n", "coupling.modes",
     "at least 2 modes, got 1"),
    (f"  modes: [{{edges: {RING}}}, {{edges: {PATH}}}]\n", "coupling.switching", "missing"),
    (f"  modes: [{{edges: {RING}}}, {{edges: {PATH}}}]\n  switching: {{dwell: -1}}\n",
     "coupling.switching.dwell", "must be positive"),
    (f"  modes: [{{edges: {RING}}}, {{edges: {PATH}}}]\n  switching: often\n",
     "coupling.switching", "expected 'arbitrary'"),
    (f"  modes: [{{edges: {RING}}}, {{edges: [{{between: [R1, R9], weight: 1}}]}}]\n"
     "  switching: arbitrary\n", "coupling.modes[1].edges[0].between", "unknown agent 'R9'"),
    (f"  modes: [{{edges: {RING}}}, {{pinning: {{R1: 1}}}}]\n  switching: arbitrary\n",
     "coupling.modes[1].edges", "missing"),
    (f"  modes: [{{edges: {RING}}}, {{edges: {PATH}, pinning: {{R7: 1}}}}]\n"
     "  switching: arbitrary\n", "coupling.modes[1].pinning.R7", "unknown agent"),
    ("  switching: arbitrary\n  edges: " + RING + "\n", "coupling.switching", "switching graphs only"),
])
def test_bad_modes_are_one_located_error(coupling, key, words):
    with pytest.raises(SpecError) as err:
        loads(switching_file(coupling), file="f.yaml")
    assert err.value.key == key and words in str(err.value), str(err.value)
    assert "\n" not in str(err.value)


def test_a_mode_without_a_spanning_tree_is_a_warning_naming_it():
    text = switching_file(f"""  modes:
    - {{edges: {RING}}}
    - {{edges: [{{between: [R1, R2], weight: 1}}]}}
  switching: arbitrary
""")
    warnings = loads(text, file="f.yaml").warnings
    assert len(warnings) == 1 and "coupling.modes[1].edges" in warnings[0]
    assert "only this mode alone is judged" in warnings[0]


@pytest.mark.parametrize("simulation, key, words", [
    ("{switching: {signal: sometimes}}", "simulation.switching.signal", "expected one of"),
    ("{switching: {signal: periodic}}", "simulation.switching.period", "missing"),
    ("{switching: {signal: periodic, period: 1, sequence: [0, 2]}}",
     "simulation.switching.sequence[1]", "mode index 0..1"),
    ("{switching: {signal: periodic, period: 0.6}}", "simulation.switching",
     "shorter than the network's dwell time"),
    ("{switching: {signal: random, dwell: 0.1}}", "simulation.switching.dwell",
     "shorter than the network's dwell time"),
    ("{switching: {signal: random, seed: -1}}", "simulation.switching.seed",
     "non-negative integer"),
])
def test_bad_switching_signals(simulation, key, words):
    with pytest.raises(SpecError) as err:
        loads(GOOD + f"simulation: {simulation}\n", file="f.yaml")
    assert err.value.key == key and words in str(err.value), str(err.value)


def test_a_signal_needs_a_switching_network():
    with pytest.raises(SpecError, match="does not switch"):
        loads(HEAD + f"coupling: {{edges: {RING}}}\nsimulation: {{switching: "
              "{signal: periodic, period: 1}}\n")


def test_periodic_schedule():
    sig = sw.SwitchingSignal("periodic", period=0.9, sequence=(1, 1, 0))
    mode = sw.schedule(sig, 2, 2.0, 0.01)
    assert mode.shape == (201,) and mode.dtype == np.int64
    assert (mode[:60] == 1).all() and (mode[60:90] == 0).all() and (mode[90:150] == 1).all()
    starts, modes = sw.switch_times(sig, 2, 2.0, 0.01)
    assert np.allclose(starts, [0, 0.6, 0.9, 1.5, 1.8]) and modes.tolist() == [1, 0, 1, 0, 1]
    assert (sw.schedule(None, 2, 1.0, 0.1) == 0).all()


@pytest.mark.parametrize("dwell, dt", [(0.3, 1e-3), (0.25, 0.01), (0.0123, 1e-3)])
def test_random_schedule_holds_every_mode_at_least_the_dwell_time(dwell, dt):
    sig = sw.SwitchingSignal("random", dwell=dwell, seed=11)
    mode = sw.schedule(sig, 3, 30.0, dt)
    holds = sw.holds(mode, dt)[:-1]              # the last is cut by t_end
    assert len(holds) > 10
    assert holds.min() >= dwell - 1e-12 and holds.max() <= 2 * dwell + dt + 1e-12
    assert np.all(np.diff(mode)[np.diff(mode) != 0] != 0)     # a switch changes the mode
    assert set(np.unique(mode)) == {0, 1, 2}
    assert np.array_equal(mode, sw.schedule(sig, 3, 30.0, dt))            # seeded
    other = sw.schedule(sw.SwitchingSignal("random", dwell=dwell, seed=12), 3, 30.0, dt)
    assert not np.array_equal(mode, other)


def test_file_signal_defaults_to_the_networks_dwell():
    net = loads(GOOD + "simulation: {t_end: 3, switching: {signal: random, seed: 4}}\n")
    assert net.setup.simulation.switching == sw.SwitchingSignal("random", dwell=0.5, seed=4)
    for mode in net.modes:          # the modes share the setup, without the signal
        assert mode.setup.simulation.t_end == 3 and mode.setup.simulation.switching is None


def test_with_values_and_at_factor_reach_every_mode():
    from delaystab.spec.network_file import at_factor, largest_delay, parameters, with_values
    text = ("parameters: [a]\n" + HEAD + "coupling:\n  modes:\n"
            f"    - {{edges: {RING}}}\n    - {{edges: [{{between: [R1, R2], weight: a, "
            "tau: 0.4}, {between: [R2, R3], weight: 1}]}\n  switching: arbitrary\n")
    net = loads(text)
    assert parameters(net) == ["a"]
    valued = with_values(net, {"a": 3})
    assert valued.modes[1].edges[0].weight[0, 0] == 3 and isinstance(valued, sw.SwitchingNetwork)
    with pytest.raises(SpecError) as err:
        with_values(net, {"a": -1})
    assert err.value.key == "coupling.modes[1].edges[0].weight"
    assert largest_delay(valued) == 0.4
    assert float(at_factor(valued, 0.5).modes[1].edges[0].delay.max) == 0.2


def test_certify_refuses_a_switching_network():
    net = delaystab.load(EXAMPLES / "switching_ring_path.yaml")
    with pytest.raises(SpecError, match="common Lyapunov-Krasovskii functional") as err:
        sw.refuse_certificate(net)
    assert err.value.key == "coupling.modes" and err.value.file == net.file
    with pytest.raises(SpecError, match="one mode's certificate"):
        sw.refuse_certificate(net, "design")
    sw.refuse_certificate(delaystab.load(EXAMPLES / "self_delayed_ring.yaml"))   # no-op


def cli(*args):
    return subprocess.run([sys.executable, "-m", "delaystab", *map(str, args)],
                          capture_output=True, text=True, cwd=ROOT)


def test_cli_derive_exact_certify_on_a_switching_file():
    path = EXAMPLES / "switching_unstable.yaml"
    derived = cli("derive", path, "--json")
    assert derived.returncode == 0, derived.stderr
    data = json.loads(derived.stdout)
    assert data["kind"] == "switching" and len(data["modes"]) == 2
    assert data["modes"][1]["delays"][0]["B"][0][0] == pytest.approx(-0.775)
    text = cli("derive", path).stdout
    assert "== mode 0" in text and "== mode 1" in text
    exact = cli("exact", path, "--json", "--no-check")
    assert exact.returncode == 0, exact.stderr
    data = json.loads(exact.stdout)
    assert data["ok"] and data["switching_decided"] is False
    margins = [m["delay_margin"] for m in data["modes"]]
    assert margins == pytest.approx([np.pi / 2 / 0.1, np.pi / 2 / 1.55], rel=1e-8)
    text = cli("exact", path, "--no-check").stdout
    assert "say nothing about switching" in text
    # the common functional is certified up to 0.773 s only: not the nominal 1 s (exit 1),
    # as it must be, since a periodic signal destabilises it (tests/sim/test_switching_sim.py)
    certified = cli("certify", path, "--json")
    assert certified.returncode == 1, certified.stderr
    data = json.loads(certified.stdout)
    assert not data["ok"] and data["modes"] == 2
    assert all(r["tau_certified"] is None or r["tau_certified"] < 1.0 for r in data["rows"])
    refused = cli("certify", path, "--decay", "0.1")
    assert refused.returncode == 2 and "common functional" in refused.stderr
    assert len(refused.stderr.strip().splitlines()) == 1
    refused = cli("design", path, "--target", "margin=1")
    assert refused.returncode == 2 and "one mode's certificate" in refused.stderr
    assert "coupling.modes" in refused.stderr and len(refused.stderr.strip().splitlines()) == 1
    out = Path(tempfile.mkdtemp()) / "r.html"
    done = cli("report", path, "-o", out, "--quick")
    assert done.returncode == 1, done.stderr          # written; the verdict: not certified
    page = out.read_text()
    assert "Certificates for arbitrary switching" in page and "Mode 1" in page
    assert "Not certified for arbitrary switching" in page


def test_certify_and_verify_a_switching_file(tmp_path):
    path, cert = EXAMPLES / "switching_ring_path.yaml", tmp_path / "c.json"
    done = cli("certify", path, "--method", "wirtinger", "--out", cert)
    assert done.returncode == 0, done.stderr
    assert "for every switching signal" in done.stdout
    assert cli("verify", cert, path).returncode == 0
    # a file with one mode only (the ring) is another model
    import yaml
    data = yaml.safe_load(path.read_text())
    ring = {k: v for k, v in data.items() if k != "simulation"}
    ring["coupling"] = {"scheme": data["coupling"]["scheme"],
                        "edges": data["coupling"]["modes"][0]["edges"]}
    other = tmp_path / "ring.yaml"
    other.write_text(yaml.safe_dump(ring))
    assert cli("verify", cert, other).returncode == 1
    # the library's certify is the command's: the common functional over the modes
    result = delaystab.certify(path, method="wirtinger")
    assert result.ok and "for every switching signal" in result.to_text()
    with pytest.raises(SpecError, match="no other kind of claim"):
        delaystab.certify(path, decay=0.5)
    from delaystab.lmi.table import certify as one_table
    with pytest.raises(SpecError, match="one mode's certificate"):     # one system's table
        one_table(delaystab.load(path))


def test_validate_a_switching_network():
    """validate on a switching file: each mode alone agrees with its exact rate; the file's
    signal grows where no common functional exists (1 s), and decays where one is certified
    (the same file at 0.3 s: a tau = 0.465 < 3/2 for every switching signal)."""
    from delaystab.spec.network_file import at_factor
    from delaystab.validation.switching import validate_switching
    net = delaystab.load(EXAMPLES / "switching_unstable.yaml")
    v = validate_switching(net)
    assert v.ok and v.certified is None
    runs = {(c.what, c.linear): c for c in v.checks}
    assert runs[("switching", True)].rate > 0.005 and runs[("switching", False)].rate > 0.005
    assert all(runs[(f"mode {k} alone", lin)].agrees for k in (0, 1) for lin in (True, False))
    short = validate_switching(at_factor(net, 0.3))
    assert short.ok and short.certified is not None and short.certified >= 0.3
    assert all(c.agrees for c in short.checks)
    assert all(c.rate < 0 for c in short.checks if c.what == "switching")
    text = cli("validate", EXAMPLES / "switching_unstable.yaml", "--json")
    assert text.returncode == 0 and json.loads(text.stdout)["modes"] == 2


def test_validate_a_switching_file_with_a_moving_reference():
    """A cross-coupled, pinned switching network tracking q_d = 0.5 sin t, certified for
    every delay in [0, 10] s: the moving reference's forcing never decays, so the runs freeze
    it (the rule of the non-switching validate, `validation_setup.homogeneous_setup`); every
    run then agrees (each mode alone with its abscissa, the switching runs decay), exit 0,
    and the output says what was done."""
    from conftest import DATA
    text = cli("validate", DATA / "switching" / "moving_reference.yaml", "--json")
    assert text.returncode == 0, text.stdout + text.stderr
    data = json.loads(text.stdout)
    assert data["ok"] and data["certified"] >= 10 - 1e-6
    assert all(c["agrees"] is True for c in data["checks"])
    assert "frozen at q_d(0)" in data["run_setup"]
    assert "runs: the reference frozen" in cli(
        "validate", DATA / "switching" / "moving_reference.yaml").stdout


def test_a_certificate_claimed_for_an_unstable_switching_pair_fails(monkeypatch):
    """The unstable pair (no common functional at 1 s, its signal grows): validate makes no
    claim on its switching run; told (falsely) that a certificate holds, the growing run
    must contradict it, so validation cannot pass by construction."""
    from delaystab.lmi import switching as lmi_switching
    from delaystab.validation.switching import validate_switching
    net = delaystab.load(EXAMPLES / "switching_unstable.yaml")
    real = lmi_switching.certify_switching(mode_systems(net), name=net.name)
    assert not real.ok

    class Forged:
        nominal_tau, consensus_dimension, ok = real.nominal_tau, real.consensus_dimension, True
        best = type("Row", (), {"tau_certified": 1.0, "label": "forged"})()
    monkeypatch.setattr(lmi_switching, "certify_switching", lambda *a, **k: Forged())
    v = validate_switching(net)
    assert not v.ok
    assert [c.agrees for c in v.checks if c.what == "switching"] == [False, False]
