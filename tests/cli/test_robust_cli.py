"""``certify --robust``, ``exact --worst`` and ``verify`` of a robust certificate on the
command line: exit codes, one-line refusals, the JSON keys."""

import json

import pytest

from delaystab.cli import main

from conftest import DATA, EXAMPLES

ROBUST = DATA / "robust"


def test_the_seeds_box_is_certified_written_and_verified(tmp_path, capsys):
    cert = tmp_path / "robust.json"
    file = str(ROBUST / "seed_measurement.yaml")
    assert main(["certify", file, "--out", str(cert)]) == 0
    out = capsys.readouterr().out
    assert "every delay" in out and "certified" in out and cert.exists()
    assert main(["verify", str(cert), file]) == 0
    assert "1/1 certificates proven" in capsys.readouterr().out


def test_a_box_with_an_unstable_point_exits_1(capsys):
    file = str(ROBUST / "scalar_unstable_vertex.yaml")
    assert main(["certify", file, "--json"]) == 1
    data = json.loads(capsys.readouterr().out)
    assert data["box_certified"] is False and data["status"] == "not certified"
    assert data["certified_margin"] < data["worst"]["value"]
    assert main(["exact", file, "--worst", "--json"]) == 1
    data = json.loads(capsys.readouterr().out)
    assert data["ok"] is False and data["abscissa"]["value"] > 0


def test_exact_worst_of_a_stable_box_exits_0(capsys):
    assert main(["exact", str(ROBUST / "scalar_interval.yaml"), "--worst"]) == 0
    assert "no unstable point found" in capsys.readouterr().out


@pytest.mark.parametrize("argv, key", [
    (["certify", str(EXAMPLES / "paper_three_arms.yaml"), "--robust"], "uncertainty"),
    (["exact", str(EXAMPLES / "paper_three_arms.yaml"), "--worst"], "uncertainty"),
    (["certify", str(ROBUST / "scalar_interval.yaml"), "--method", "jensen"], "--method"),
])
def test_misuse_is_one_line_exit_2(argv, key, capsys):
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and key in err


VARYING = ("name: scalar time-varying\nsystem:\n  A: [[0]]\n  delays:\n"
           "    - {B: [[-1]], tau: {range: [0, 1], rate: 0.5}}\n")


def test_a_time_varying_box_is_certified_printed_and_verified(tmp_path, capsys):
    """x' = -x(t - tau(t)), tau(t) in [0, 1], |tau'| <= 0.5: certified (exit 0), the rates
    printed, the worst case marked as over constant delays; verify prints the theorem."""
    file = tmp_path / "tv.yaml"
    file.write_text(VARYING)
    cert = tmp_path / "tv.json"
    assert main(["certify", str(file), "--robust", "--out", str(cert)]) == 0
    out = capsys.readouterr().out
    assert "time-varying delays: tau_1 |rate| <= 0.5" in out and "CONSTANT delays" in out
    assert main(["verify", str(cert), str(file)]) == 0
    out = capsys.readouterr().out
    assert "tau_1(t) in [0, " in out and "|tau_1'(t)| <= 0.5" in out
    assert main(["certify", str(file), "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["time_varying"] == [{"label": "tau_1", "rate": "1/2"}]
    assert data["worst_over"].startswith("constant delays")


@pytest.mark.parametrize("rate, words", [("-0.5", "negative"), (".nan", "finite"),
                                         ("1", "point delay")])
def test_a_bad_rate_is_one_line_exit_2(tmp_path, capsys, rate, words):
    text = VARYING.replace("rate: 0.5", f"rate: {rate}")
    if words == "point delay":
        text = text.replace("[0, 1]", "[1, 1]")
    file = tmp_path / "bad.yaml"
    file.write_text(text)
    assert main(["certify", str(file)]) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and "system.delays[0].tau" in err and words in err
    assert "Traceback" not in err
