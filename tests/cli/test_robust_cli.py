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
