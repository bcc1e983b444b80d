"""``verify CERT MODEL`` binds a certificate to a file by the file's declared delays, not only
its matrices (delaystab.certificates.binding): a constant-delay theorem never covers a
time-varying delay, a point certificate at another delay does not cover the file's, a rate
bound below the file's does not cover it; ``--tau T`` binds at exactly the rational typed
and says so; binding a switched certificate imports nothing of the solving side."""

import json
import subprocess
import sys
from fractions import Fraction
from pathlib import Path

import pytest

import delaystab
from delaystab.cli import main
from delaystab.errors import SpecError
from delaystab.lmi.table import certify

ROOT = Path(__file__).resolve().parents[2]
SCALAR = "name: x' = -x(t - tau)\nsystem:\n  A: 0\n  delays:\n    - {{B: -1, tau: {tau}}}\n"


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    d = tmp_path_factory.mktemp("binding")
    out = {}
    for name, tau in [("tv", "{max: 1.56}"), ("tv_rate", "{max: 1.56, rate: 0.5}"),
                      ("tv_low", "{max: 1.2, min: 0.5, rate: 0.1}"), ("const", "1.56"),
                      ("short", "1.2"), ("one", "1"), ("three_tenths", "0.3")]:
        out[name] = d / f"{name}.yaml"
        out[name].write_text(SCALAR.format(tau=tau))
    return out


def _bundle(path, *certificates):
    path.write_text(json.dumps({"format": "delaystab-certificates/1", "name": "x",
                                "certificates": [c.to_json() for c in certificates]}))
    return path


def _rows(source, **options):
    return [r for r in certify(delaystab.derive(source), **options).rows
            if r.certificate is not None]


@pytest.fixture(scope="module")
def certificates(files, tmp_path_factory):
    """Honest certificates of the scalar x' = -x(t - tau) (exact margin pi/2)."""
    d = tmp_path_factory.mktemp("certs")
    # rate 0 (constant delays), the two-sided criterion: [0, 1.5674] s, beyond 1.56
    split = next(r.certificate for r in _rows(files["tv"], methods=[("jensen", None)],
                                                 kinds=("time-varying",), rate=0)
                 if r.certificate.method == "tv-wirtinger-split")
    assert split.tau_certified > 1.56
    rows = _rows(files["const"], methods=[("wirtinger", None)], kinds=("range", "point"))
    range_ = next(r.certificate for r in rows if r.kind == "range")
    point = next(r.certificate for r in rows if r.kind == "point")
    decay = next(r.certificate for r in _rows(files["three_tenths"], methods=[("jensen", None)],
                                                 kinds=(), decay=0.25)
                 if r.certificate.system.decay is not None)
    return {"split": _bundle(d / "split.json", split), "range": _bundle(d / "range.json", range_),
            "point": _bundle(d / "point.json", point), "decay": _bundle(d / "decay.json", decay),
            "point_tau": point.to_json()["theorem"]["largest_delay"][1],
            "both": _bundle(d / "both.json", range_, point)}


def _verify(capsys, *args):
    rc = main(["verify", *map(str, args)])
    out, err = capsys.readouterr()
    assert "Traceback" not in err
    return rc, out, err


def test_a_constant_delay_certificate_does_not_cover_a_time_varying_file(files, certificates,
                                                                           capsys):
    # rate 0: constant delays, proven up to 1.5674 s; the file: any tau(t) <= 1.56 s (not
    # uniformly stable: Myshkis' 3/2 bound)
    rc, out, _ = _verify(capsys, certificates["split"], files["tv"])
    assert rc == 1 and "[PROVEN, NOT COVERING]" in out and "exactly" not in out
    assert ("the certificate proves 0 <= tau(t) <= 1.567" in out and "with |tau'(t)| <= 0; "
            "the file declares a time-varying delay 0 <= tau(t) <= 1.56 s with no bound on "
            "tau'(t): not covered" in out)
    rc, out, _ = _verify(capsys, certificates["split"], files["tv_rate"])
    assert rc == 1 and "|tau'(t)| <= 0.5: not covered" in out
    # a constant delay is a time-varying one with tau' = 0: covered
    rc, out, _ = _verify(capsys, certificates["split"], files["const"])
    assert rc == 0 and "the constant delay tau = 1.56 s, covered (the theorem covers more)" in out
    # a range of constant delays: never a time-varying delay
    for file in ("tv", "tv_rate", "tv_low"):
        rc, out, _ = _verify(capsys, certificates["range"], files[file])
        assert rc == 1 and "the certificate proves constant delays; the file declares a " \
            "time-varying delay" in out, file
    rc, out, _ = _verify(capsys, certificates["range"], files["const"])
    assert rc == 0 and "[VERIFIED]" in out


def test_a_certificate_that_covers_more_is_fine_and_says_so(files, certificates, capsys):
    # the range [0, 1.5674] s of the file at 1.56 s covers the same system at 1.2 s
    rc, out, _ = _verify(capsys, certificates["range"], files["short"])
    assert rc == 0
    assert "the constant delay tau = 1.2 s, covered (the theorem covers more)" in out
    assert out.rstrip().splitlines()[-1].startswith(
        f"1/1 certificate proven; 1 of them about {files['short']} and covering")
    rc, out, _ = _verify(capsys, certificates["split"], files["tv_low"])  # [0.5, 1.2] in [0, h]
    assert rc == 1 and "|tau'(t)| <= 0.1" in out        # but its rate bound 0 < 0.1


def test_a_point_certificate_at_another_delay(files, certificates, capsys):
    rc, out, _ = _verify(capsys, certificates["point"], files["const"])
    assert rc == 1 and "[PROVEN, NOT COVERING]" in out
    assert "the file declares the constant delay tau = 1.56 s: not covered" in out
    assert out.rstrip().splitlines()[-1].endswith("not a certificate of that file")
    # a bundle with a covering range and that point: the file is certified, the point says
    # what it proves
    rc, out, _ = _verify(capsys, certificates["both"], files["const"])
    assert rc == 0 and "[VERIFIED]" in out and "[PROVEN, NOT COVERING]" in out
    data = json.loads(_verify(capsys, certificates["both"], files["const"], "--json")[1])
    assert (data["ok"], data["covering_count"], data["proven_count"]) == (True, 1, 2)
    assert [c["covers_model"] for c in data["certificates"]] == [True, False]
    assert data["certificates"][1]["scope_mismatch"].endswith("not covered")


def test_tau_binds_the_rational_typed_and_says_what_was_compared(files, certificates, capsys):
    # the point certificate's delay typed exactly: covered, at tau = T, never "exactly"
    rc, out, _ = _verify(capsys, certificates["point"], files["const"], "--tau",
                         certificates["point_tau"])
    assert rc == 0 and "exactly" not in out
    assert f"the system of {files['const']} at tau = " in out and \
        "s, all link delays scaled together (the same matrices)" in out
    # a decay certificate at 0.3 s against x' = -x(t - 1) scaled to 0.3 s
    decay, one = certificates["decay"], files["one"]
    assert _verify(capsys, decay, one)[0] == 1
    for typed in ("0.3", "3/10", "3e-1", "0.30"):
        rc, out, _ = _verify(capsys, decay, one, "--tau", typed)
        assert rc == 0 and "at tau = 0.3 s, all link delays scaled together" in out, typed
    # 0.30000000000000001 is not 3/10 (a float would round it to 0.3)
    rc, out, _ = _verify(capsys, decay, one, "--tau", "0.30000000000000001")
    assert rc == 1 and "not covered" in out
    for bad in ("0", "-1", "nan", "inf", "1/0", "x", "1e99999", "0.3s"):
        rc, _, err = _verify(capsys, decay, one, "--tau", bad)
        assert rc == 2 and len(err.strip().splitlines()) == 1 and "--tau" in err, bad
    rc, _, err = _verify(capsys, decay, "--tau", "0.3")
    assert rc == 2 and "give MODEL" in err


def test_the_library_takes_exact_delays():
    from delaystab.certificates.binding import exact_delay
    assert exact_delay("0.1") == Fraction(1, 10) and exact_delay(Fraction(3, 7)) == Fraction(3, 7)
    assert exact_delay(0.1) == Fraction(1, 10) and exact_delay("1e-400") == Fraction(1, 10 ** 400)
    for bad in (True, None, -1, 0, "1/0", float("inf"), float("nan")):
        with pytest.raises(SpecError):
            exact_delay(bad)


SWITCHING = """
name: a path and a triangle, switching
dof: 1
agents: [A, B, C]
coupling:
  scheme: self-delayed
  modes:
    - edges:
        - {between: [A, B], weight: 1.0}
        - {between: [B, C], weight: 1.0}
    - edges:
        - {between: [A, B], weight: 1.0}
        - {between: [B, C], weight: 1.0}
        - {between: [C, A], weight: 1.0}
  switching: arbitrary
delay: {tau: 0.1}
"""


def test_switched_binding_does_not_import_the_solving_side(tmp_path):
    from delaystab.lmi.switching import certify_switching
    from delaystab.symbolic.switching import mode_systems
    file = tmp_path / "switching.yaml"
    file.write_text(SWITCHING)
    result = certify_switching(mode_systems(delaystab.load(file)), methods=[("jensen", None)])
    cert = tmp_path / "cert.json"
    cert.write_text(json.dumps([result.best.certificate.to_json()]))
    code = ("import sys\nfrom delaystab.cli import main\n"
            f"rc = main(['verify', {str(cert)!r}, {str(file)!r}])\n"
            "bad = [m for m in sys.modules if m.split('.')[0] in ('cvxpy', 'clarabel', 'scs') "
            "or m.startswith('delaystab.lmi')]\n"
            "print('imported:', bad)\nsys.exit(rc if not bad else 9)\n")
    run = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True,
                         env={"PYTHONPATH": str(ROOT), "PATH": "/usr/bin:/bin"}, timeout=120)
    assert run.returncode == 0, run.stdout + run.stderr
    assert "switching among 2 modes, covered" in run.stdout and "imported: []" in run.stdout
