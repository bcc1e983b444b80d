"""delaystab simulate: every example, output files, bad input (tests/data/bad_sim)."""

import json
import re

import numpy as np
import pytest

from delaystab.cli import main

from conftest import DATA, EXAMPLES

EXAMPLE_FILES = sorted(EXAMPLES.rglob("*.yaml"))
BAD_FILES = sorted((DATA / "bad_sim").glob("*.yaml"))
SEED = str(EXAMPLES / "paper_three_arms.yaml")


def expectation(path):
    m = re.match(r"# expect: (.*)", path.read_text().splitlines()[0])
    assert m, f"{path.name} needs a first line '# expect: ...'"
    return m.group(1)


@pytest.mark.parametrize("path", EXAMPLE_FILES, ids=lambda p: p.name)
def test_simulate_every_example(path, capsys):
    args = ["simulate", str(path), "--t-end", "1", "--quiet"]
    if path.name == "symbolic_ring.yaml":
        args += ["--set", "a=2,h=0.4"]
    assert main(args) == 0
    out = capsys.readouterr().out
    # a first run (empty kernel cache) reports the compilation instead of a real-time factor
    assert "real-time factor" in out or "including numba's compilation" in out
    assert "max |zeta = q - q_d|" in out or "max |x|" in out


@pytest.mark.parametrize("path", BAD_FILES, ids=lambda p: p.name)
def test_bad_simulator_sections_give_one_clear_line(path, capsys):
    code = main(["simulate", str(path), "--quiet"])
    out, err = capsys.readouterr()
    assert code == 2 and out == ""
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith(f"{path}: "), lines[0]
    assert expectation(path) in lines[0], lines[0]


def test_npz_layout(tmp_path, capsys):
    out = tmp_path / "run.npz"
    assert main(["simulate", SEED, "--t-end", "1", "--out", str(out), "--quiet"]) == 0
    data = np.load(out)
    assert data["t"].shape == (1001,)
    for key in ("q", "dq", "u", "s"):
        assert data[key].shape == (1001, 3, 3)
    assert data["q_d"].shape == (1001, 3)
    assert list(data["agents"]) == ["R1", "R2", "R3"]
    assert np.allclose(data["q_d"][:, 0], 0.5 * np.sin(data["t"]))
    assert np.allclose(data["q"][0], data["q_d"][0] + [[0.1] * 3, [-0.1] * 3, [0.05] * 3])


def test_sweep_npz_and_csv(tmp_path, capsys):
    out = tmp_path / "sweep.npz"
    assert main(["simulate", SEED, "--t-end", "1", "--sweep-tau", "0.1:0.5:3", "--record-dt",
                 "0.01", "--out", str(out), "--quiet"]) == 0
    data = np.load(out)
    assert data["tau"].tolist() == pytest.approx([0.1, 0.3, 0.5])
    assert data["q"].shape == (3, 101, 3, 3) and data["t"].shape == (101,)
    assert "sweep over 3 delays" in capsys.readouterr().out
    csv = tmp_path / "run.csv"
    assert main(["simulate", SEED, "--t-end", "0.1", "--out", str(csv), "--quiet"]) == 0
    lines = csv.read_text().splitlines()
    header = lines[0].split(",")
    assert header[:4] == ["t", "q_d1", "q_d2", "q_d3"] and "R3.s3" in header
    assert len(lines) == 102 and len(header) == 4 + 4 * 9


def test_json_and_plot(tmp_path, capsys):
    png = tmp_path / "fig.png"
    assert main(["simulate", SEED, "--t-end", "1", "--json", "--plot", str(png), "--quiet"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["kind"] == "closed-loop" and data["law"] == "corrected"
    assert set(data["runs"][0]["max_torque"]) == {"R1", "R2", "R3"}
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_linear_option(capsys):
    assert main(["simulate", SEED, "--t-end", "1", "--linear", "--json", "--quiet"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["kind"] == "linear-error-dde"


def test_blow_up_exits_1(tmp_path, capsys):
    """An unstable raw DDE (x' = 0.5 x - x(t - tau) with a long delay grows)."""
    f = tmp_path / "unstable.yaml"
    f.write_text("system:\n  A: [[0.5]]\n  delays: [{B: [[-1]], tau: 3.0}]\n")
    assert main(["simulate", str(f), "--t-end", "100", "--dt", "0.01", "--quiet"]) == 1
    err = capsys.readouterr().err
    assert "the run blew up at t =" in err and "Traceback" not in err


@pytest.mark.parametrize("args, message", [
    (["--sweep-tau", "0:1"], "--sweep-tau: expected START:STOP:COUNT"),
    (["--tau", "-1"], "--tau: a delay must be a finite non-negative number"),
    (["--tau", "0.2", "--sweep-tau", "0:1:3"], "give either one delay or a sweep"),
    (["--t-end", "0"], "--t-end: must be a positive number"),
    (["--out", "x.txt"], "--out: the output must end in .npz or .csv"),
])
def test_bad_options(args, message, capsys):
    assert main(["simulate", SEED, "--quiet"] + args) == 2
    err = capsys.readouterr().err
    assert message in err and len(err.strip().splitlines()) == 1


@pytest.mark.parametrize("args, message", [
    (["--dt", "-1"], "--dt: must be a positive number"),
    (["--t-end", "0.0005"], "--t-end: t_end (0.0005 s) must be a whole number of steps"),
    (["--record-dt", "0.0001"], "--record-dt: record_dt (0.0001 s) is shorter than the step"),
])
def test_bad_options_raw_system(args, message, capsys):
    raw = str(EXAMPLES / "benchmarks" / "gu_p192.yaml")
    assert main(["simulate", raw, "--quiet"] + args) == 2
    err = capsys.readouterr().err
    assert message in err and len(err.strip().splitlines()) == 1
