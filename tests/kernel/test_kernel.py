"""The trusted kernel: honest certificates of every kind are proven and their derived
theorems are true; every mutation of a certificate is refused, not proven, or proves a
theorem that the exact analysis confirms."""

import copy
import random
import subprocess
import sys
from fractions import Fraction
from pathlib import Path

import numpy as np
import pytest

from delaystab.kernel import CRITERIA, FormatError, Model, check
from delaystab.kernel.criteria import KINDS
from delaystab.kernel.model import matrix

import certs
from conftest import EXAMPLES
from truth import assert_true

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def certificates():
    return certs.corpus(EXAMPLES)


LABELS_OF_CERTIFICATES = ["range", "point", "interval", "tv-one-sided", "tv-two-sided",
                          "tv-any-rate", "several", "delay-independent", "decay", "l2",
                          "consensus", "explicit", "scalar-point", "tracking-lmi",
                          "tracking-frequency", "consensus-oblique", "l2-oblique",
                          "switching", "switching-consensus"]

# --- mutations ------------------------------------------------------------------------------

LABELS = sorted(set(KINDS) | set(CRITERIA) | {"bogus", "", "delaystab-certificate/1"})


def _nodes(node, path=()):
    yield path, node
    if isinstance(node, dict):
        for k, v in node.items():
            yield from _nodes(v, path + (k,))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            yield from _nodes(v, path + (i,))


def _replacements(value):
    if isinstance(value, bool) or value is None:
        return [not value, None, 0, "1", []]
    if isinstance(value, (int, float)):
        return [0, -value, 2 * value, value / 2, value + 1e-3, "1", None]
    if isinstance(value, str):
        try:
            q = Fraction(value)
        except ValueError:
            return LABELS + [value + "x"]
        return ["0", str(-q), str(2 * q), str(q / 2), str(q + 1), str(q + Fraction(1, 10**9)),
                "1", "-1", "x", 1.0]
    if isinstance(value, list):
        out = [[]] + ([value[:-1], value + value[-1:], value[::-1]] if value else [])
        return out
    return [{}]


def _set(data, path, value):
    node = data
    for k in path[:-1]:
        node = node[k]
    if value is _DELETE:
        del node[path[-1]]
    else:
        node[path[-1]] = value


_DELETE = object()


def _rehash(data):
    """The model's hash made consistent again, the stored theorem dropped: the mutation
    then has to be caught by the proof (or be harmless)."""
    out = copy.deepcopy(data)
    out.pop("theorem", None)
    if isinstance(out.get("model"), dict):
        out["model"]["sha256"] = _hash_of(out["model"])
    return out


def _hash_of(m):
    try:
        return Model(matrix(m["A"], "A"), tuple(
            (Fraction(d["tau"]), matrix(d["B"], "B"), None if d["varying"] is None else
             tuple(None if d["varying"][k] is None else Fraction(d["varying"][k])
                   for k in ("min", "max", "rate")))
            for d in m["delays"]), tuple((Fraction(f["tau"]), matrix(f["F"], "F"))
                                         for f in m.get("forcing", [])),
            tuple((matrix(x["A"], "A"), tuple(
                (Fraction(d["tau"]), matrix(d["B"], "B"), None if d["varying"] is None else
                 tuple(None if d["varying"][k] is None else Fraction(d["varying"][k])
                       for k in ("min", "max", "rate"))) for d in x["delays"]))
                  for x in m.get("modes", []))).sha256()
    except Exception:
        return ""


def mutations(data, others, rng):
    """Generic mutations: every node replaced by values of other types and sizes, every key
    deleted, unknown keys added; matrix entries sampled; plus models swapped between
    certificates, shifted to instability, and reduction bases made singular."""
    generic, entries = [], []
    for path, value in _nodes(data):
        if not path or path[0] == "provenance" and len(path) > 1:
            continue
        deep = (len(path) >= 4 and path[0] in ("pieces", "model", "reduction", "explicit") and
                not isinstance(value, (dict, list))) or (len(path) >= 5 and isinstance(value, list)) \
            or (path[0] == "pieces" and len(path) > 1 and path[1] >= 2) \
            or (path[:2] == ("l2", "frequencies") and len(path) == 3)
        bucket = entries if deep else generic
        for v in _replacements(value):
            bucket.append((path, v))
        if isinstance(path[-1], str):
            bucket.append((path, _DELETE))
        if isinstance(value, dict):
            generic.append((path + ("bogus",), 1))
    generic.append((("bogus",), 1))
    for key in ("claim", "tau_certified", "interval", "verified", "io"):
        generic.append(((key,), "for every delay in [0, 100] s"))
    generic.append((("decay",), {"alpha": "1/4", "factor": "1"}))
    chosen = generic + rng.sample(entries, min(len(entries), 30))
    for path, v in chosen:
        m = copy.deepcopy(data)
        try:
            _set(m, path, copy.deepcopy(v))
        except (KeyError, IndexError, TypeError):
            continue
        yield f"{path}={v!r}"[:120], m
    yield from _relabelled(data)
    for name, other in others.items():
        m = copy.deepcopy(data)
        m["model"] = copy.deepcopy(other["model"])
        yield f"model of {name}", m
    m = copy.deepcopy(data)
    for i, row in enumerate(m["model"]["A"]):
        row[i] = str(Fraction(row[i]) + 2)
    yield "A + 2 I", m
    if "reduction" in data:
        m = copy.deepcopy(data)
        m["reduction"]["W"] = [[row[0]] * len(row) for row in m["reduction"]["W"]]
        yield "W with equal columns", m
        m = copy.deepcopy(data)
        m["reduction"]["W"] = [[str(2 * Fraction(v)) for v in row] for row in m["reduction"]["W"]]
        yield "W scaled by 2", m


def _relabelled(data):
    """The certificate relabelled as every kind with every criterion, its factors fitted to
    the kind (so that only the kernel's rules about kinds and criteria stand in the way)."""
    top = data.get("factors", ["1", "1"])[1]
    order = data["criterion"]["order"] if data["criterion"]["order"] is not None else 2
    fit = {"point": [top, top], "range": ["0", top], "time-varying": ["0", top]}
    for kind in KINDS:
        for method, crit in CRITERIA.items():
            for rate in ([None, "0", "1/4"] if crit.rate is not None else [None]):
                m = copy.deepcopy(data)
                m["kind"] = kind
                m["criterion"] = {"method": method, "rate": rate,
                                  "order": order if crit.orders else None}
                m.pop("factors", None)
                if kind in fit:
                    m["factors"] = fit[kind]
                yield f"relabelled {kind} by {method} (rate {rate})", m


def _outcome(data):
    try:
        r = check(data)
    except FormatError:
        return None
    return r if r.proven else None


@pytest.fixture(params=["ball", "float"])
def backend(request, monkeypatch):
    """Every proof in 256-bit balls, or every proof in rigorous float intervals (the backend
    of large programmes, `delaystab.kernel.float_proof`, forced here for every size)."""
    if request.param == "float":
        import delaystab.kernel.program as program
        monkeypatch.setattr(program, "FLOAT_PROOF_ROWS", 1)
    return request.param


@pytest.mark.parametrize("label", LABELS_OF_CERTIFICATES)
def test_honest_certificates_are_proven_and_true(certificates, label, backend):
    data = certificates[label]
    r = check(copy.deepcopy(data))
    assert r.proven, [w for w, ok in r.checks if not ok]
    assert r.theorem == data["theorem"]
    assert_true(r, data)
    if label in ("consensus", "explicit"):
        assert "converges to the consensus subspace" in r.claim and "not stability" in r.claim


@pytest.mark.parametrize("label", LABELS_OF_CERTIFICATES)
def test_mutations_are_refused_or_true(certificates, label, backend):
    data = certificates[label]
    others = {k: v for k, v in certificates.items() if k != label}
    rng = random.Random(label)
    accepted = 0
    for what, m in mutations(data, others, rng):
        for variant in (m, _rehash(m)):
            r = _outcome(copy.deepcopy(variant))
            if r is not None:
                accepted += 1
                try:
                    assert_true(r, variant)
                except AssertionError:
                    pytest.fail(f"{label}: the mutation {what} proves a false theorem: {r.claim}")
    assert accepted > 0          # harmless mutations (provenance, equal re-spellings) pass


def test_the_known_false_claims_are_not_proven(certificates, backend):
    # x' = -x(t - tau(t)): tau = 1.5708 is stable as a constant delay, not for every tau(t)
    tv = _rehash(certificates["tv-any-rate"])
    tv["factors"] = ["0", "1.5708"]
    tv["pieces"][0]["points"] = ["1.5708"]
    assert not check(tv).proven
    # a point certificate relabelled "every constant delay" or time-varying: refused
    for kind in ("delay-independent", "time-varying", "range", "anything"):
        with pytest.raises(FormatError):
            check(dict(_rehash(certificates["point"]), kind=kind))
    empty = _rehash(certificates["range"])
    empty["pieces"] = []
    assert not check(empty).proven
    decay = _rehash(certificates["decay"])
    decay["factors"] = ["2", "2"]
    assert not check(decay).proven
    singular = _rehash(certificates["consensus"])
    W = singular["reduction"]["W"]
    singular["reduction"]["W"] = [[row[0], row[0]] for row in W]
    assert not check(singular).proven
    unstable = _rehash(certificates["explicit"])
    unstable["model"] = copy.deepcopy(certificates["delay-independent"]["model"])
    with pytest.raises(FormatError):
        check(unstable)                      # Q_k no longer fits the model
    star = _rehash(certificates["explicit"])
    star["model"]["A"] = [[str(-Fraction(v)) for v in row] for row in star["model"]["A"]]
    star = _rehash(star)
    assert not check(star).proven
    with pytest.raises(FormatError, match="unknown field 'claim'"):
        check(dict(certificates["range"], claim="stable for every delay in [0, 100] s"))
    with pytest.raises(FormatError, match="unknown certificate format"):
        check(dict(certificates["range"], format="delaystab-certificate/1"))
    edited = copy.deepcopy(certificates["range"])
    edited["theorem"]["statement"] = edited["theorem"]["statement"].replace("4.47", "100")
    assert not check(edited).proven


def test_the_kernel_does_not_import_the_solving_side():
    code = ("import sys, delaystab.kernel, delaystab.kernel.checker; "
            "bad = [m for m in sys.modules if m.split('.')[0] in ('cvxpy', 'clarabel', 'scs') "
            "or m.startswith('delaystab.lmi')]; print(bad); sys.exit(1 if bad else 0)")
    run = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True,
                         env={"PYTHONPATH": str(ROOT), "PATH": "/usr/bin:/bin"})
    assert run.returncode == 0, run.stdout + run.stderr


def _code_lines(path):
    """Lines holding code: not blank, not only a comment, not a docstring."""
    import io
    import tokenize
    lines, prev = set(), None
    skip = (tokenize.COMMENT, tokenize.NL, tokenize.NEWLINE, tokenize.INDENT, tokenize.DEDENT,
            tokenize.ENDMARKER)
    for tok in tokenize.generate_tokens(io.StringIO(path.read_text()).readline):
        if tok.type in skip:
            prev = prev if tok.type == tokenize.NL else tok
            continue
        if tok.type == tokenize.STRING and (prev is None or prev.type in skip):
            prev = tok
            continue
        lines.update(range(tok.start[0], tok.end[0] + 1))
        prev = tok
    return len(lines)


def test_the_kernel_is_small():
    files = list((ROOT / "delaystab" / "kernel").glob("*.py"))
    code = sum(_code_lines(p) for p in files)
    # README: "What verify proves" (1,550 with the coupled criterion of several delays,
    # the rigorous float proof of large programmes, the frequency cover of L2 gains and
    # the common functional of switched systems; 2,044 with the crossing-set certificate,
    # about 500 lines: the exact polynomial algebra and root isolation of its proof,
    # kernel/crossing_set.py, its claims and theorem, kernel/crossing_claim.py, and the
    # checker's dispatch; 2,167 with the criteria registry, kernel/criteria.py, and the
    # kernel's declared face, kernel/__init__.py; 2,254 with the exact isolation of the
    # real roots of the resultant's unit-circle part, kernel/real_roots.py, which replaced
    # enclosing all its complex roots: 7x faster on a dense 12-state block; about 2,540
    # with the robust claim over a box of parameters, kernel/robust.py, 280 lines: its
    # strict reader, the vertex programme and the measured-position consensus form; about
    # 2,610 with its moment functionals, Wirtinger and N = 2 at the delays' ends, 350 lines;
    # about 2,720 with its time-varying functional, Jensen and the reciprocally convex
    # combination with a rate per delay, kernel/robust_varying.py, 56 lines, and the reading
    # of the rates and the theorem in kernel/robust.py, 49 lines; about 2,830 with the
    # decoupled robust claim, the direct sum of one certificate per group of states,
    # kernel/robust_decoupled.py, 87 lines, and its hook in kernel/robust.py, 17)
    assert code < 2840, code


def test_canonical_form_and_hash():
    model = Model(np.array([[Fraction(-1, 2)]], dtype=object),
                  ((Fraction(1), np.array([[Fraction(3, 10)]], dtype=object), None),))
    text = '{"A":[["-1/2"]],"delays":[{"B":[["3/10"]],"tau":"1","varying":null}]}'
    import hashlib
    assert model.sha256() == hashlib.sha256(text.encode()).hexdigest()
