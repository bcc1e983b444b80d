import json

import numpy as np
import pytest

from delaystab.cli import main
from delaystab.validate import Check, Validation, measured_rate

from conftest import EXAMPLES


def test_measured_rate_of_synthetic_signals():
    t = np.linspace(0, 40, 4001)
    assert measured_rate(t, np.exp(-0.3 * t) * (1.5 + np.cos(2 * t)), growing=False) == pytest.approx(-0.3, abs=0.01)
    assert measured_rate(t, 1e-3 * np.exp(0.2 * t), growing=True) == pytest.approx(0.2, abs=1e-6)
    assert measured_rate(t[:5], np.ones(5), growing=False) is None


@pytest.mark.parametrize("name", ["benchmarks/gu_p192.yaml", "benchmarks/gu_p193.yaml"])
def test_validate_raw_systems(name, capsys):
    assert main(["validate", str(EXAMPLES / name), "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["agrees"] and len(data["checks"]) >= 3
    claims = {c["claim"] for c in data["checks"]}
    assert "unstable" in claims and "certified stable" in claims
    for c in data["checks"]:
        assert (c["linear_rate"] < 0) == (c["claim"] != "unstable")


def test_validate_the_seed_with_the_full_loop(capsys):
    assert main(["validate", str(EXAMPLES / "paper_three_arms.yaml")]) == 0
    out = capsys.readouterr().out
    assert "full loop" in out and "Verdict: the simulations agree" in out


def test_disagreement_exits_1(monkeypatch, capsys):
    bad = Validation("x", (Check(1.0, "certified stable", -0.5, 0.1, None, False, "grows"),),
                     (0.0, 2.0), 3.0, "|x|")
    monkeypatch.setattr("delaystab.validate.validate", lambda *a, **k: bad)
    assert main(["validate", str(EXAMPLES / "benchmarks" / "gu_p192.yaml")]) == 1
    assert "DO NOT agree" in capsys.readouterr().out


def test_validate_refuses_several_delays(capsys):
    assert main(["validate", str(EXAMPLES / "mixed_weights_pinned.yaml")]) == 2
    assert "validate handles one delay" in capsys.readouterr().err


def test_the_unstable_test_delay_is_unstable_or_absent():
    """The delay validate tests as "unstable" lies outside every exact window; windows that
    meet at touching points only (the touching ring) give none, not a stable delay."""
    from pathlib import Path

    import delaystab
    from delaystab.crossings import stability_intervals
    from delaystab.validate import unstable_delay
    data = Path(__file__).resolve().parent / "data"
    for path, expect in ((EXAMPLES / "benchmarks" / "gu_p192.yaml", "beyond"),
                         (data / "stability_switches.yaml", "gap"),
                         (data / "ring_touch.yaml", None)):
        dde = delaystab.derive(path).numeric()
        st = stability_intervals(dde, 20.0 / max(dde.taus), check=False)
        t = unstable_delay(st)
        windows = st.intervals_tau()
        if expect is None:
            assert t is None
            continue
        assert t is not None and not any(lo < t and (hi is None or t < hi) for lo, hi in windows)
        if expect == "beyond":
            assert t == pytest.approx(1.15 * st.delay_margin)
        else:
            assert windows[0][1] < t < windows[-1][0]
