"""The uncertainty keys of a network file (`delaystab.spec.uncertainty`): what they read
into, the nominal file the other analyses see, and hostile values of every field: one
located `SpecError` (file, dotted key), never another exception, within a time bound."""

import copy
import subprocess
import sys

import pytest
import sympy as sp
import yaml
from hypothesis import given, settings
from hypothesis import strategies as st

from delaystab.errors import SpecError
from delaystab.spec.network_file import loads

from conftest import DATA, ROOT
from test_fuzz_files import bounded

NETWORK = {
    "dof": 1, "agents": ["a", "b", "c"],
    "coupling": {"scheme": "cross-coupled",
                 "edges": [{"between": ["a", "b"], "weight": {"nominal": 1.0,
                                                              "range": [0.8, 1.2]},
                            "tau": [0, 0.3]},
                           {"between": ["b", "c"], "weight": 1.0, "tau": [0.1, 0.2]}],
                 "pinning": {"a": {"nominal": 2.0, "range": [1.5, 2.5]}}},
    "uncertainty": {"measurement": {"b": [-0.1, 0.1]}},
}
RAW = {"system": {"A": [[-1]], "delays": [{"B": [[{"nominal": -2, "range": [-3, -1.2]}]],
                                           "tau": [0, 1]}]}}
#: NETWORK with a time-varying delay range on its first link
VARYING = copy.deepcopy(NETWORK)
VARYING["coupling"]["edges"][0]["tau"] = {"range": [0, 0.3], "rate": 0.5}


def _text(tree) -> str:
    return yaml.safe_dump(tree, sort_keys=False)


def test_every_kind_is_read_with_its_key_interval_and_nominal():
    spec = loads(_text(NETWORK), file="net.yaml")
    box = spec.uncertainty
    got = {p.key: (p.kind, p.lo, p.nominal, p.hi) for p in box.parameters}
    R = sp.Rational
    assert got == {
        "coupling.edges[0].tau": ("delay", 0, R(3, 10), R(3, 10)),
        "coupling.edges[0].weight": ("weight", R(4, 5), 1, R(6, 5)),
        "coupling.edges[1].tau": ("delay", R(1, 10), R(1, 5), R(1, 5)),
        "coupling.pinning.a": ("pinning", R(3, 2), 2, R(5, 2)),
        "uncertainty.measurement.b": ("measurement", R(-1, 10), 0, R(1, 10)),
    }
    # the nominal network is what every other analysis reads
    assert spec.edges[0].weight[0, 0] == 1 and spec.edges[0].delay.max == R(3, 10)
    assert spec.pinning[0][1][0, 0] == 2
    assert len(list(box.vertices())) == 2 ** 5


def test_all_agents_measurement_and_degenerate_intervals():
    tree = copy.deepcopy(NETWORK)
    tree["uncertainty"] = {"measurement": {"all": [-0.2, 0.2]}}
    tree["coupling"]["edges"][1]["tau"] = [0.2, 0.2]          # one point: no uncertainty
    box = loads(_text(tree), file="net.yaml").uncertainty
    assert [p.name for p in box.parameters if p.kind == "measurement"] == \
        ["delta[a]", "delta[b]", "delta[c]"]
    assert "coupling.edges[1].tau" not in {p.key for p in box.parameters}


def test_a_raw_systems_entries_and_delays():
    box = loads(_text(RAW), file="raw.yaml").uncertainty
    assert [(p.key, p.kind) for p in box.parameters] == [
        ("system.delays[0].B[0][0]", "entry"), ("system.delays[0].tau", "delay")]


def test_a_time_varying_delay_range_is_read_with_its_rate():
    """{range, rate}: time-varying with the rate; unbounded; rate null or absent: constant
    as the list; a raw system's delay the same; the nominal is the range's upper end."""
    R = sp.Rational
    spec = loads(_text(VARYING), file="net.yaml")
    p = spec.uncertainty.by_name("tau[a-b]")
    assert (p.lo, p.hi, p.nominal, p.rate, p.varying) == (0, R(3, 10), R(3, 10), R(1, 2), True)
    assert spec.edges[0].delay.max == R(3, 10) and not spec.edges[0].delay.varying
    assert "|tau a-b'(t)| <= 0.5" in spec.uncertainty.statement()
    for rate, want in (("unbounded", "unbounded"), (None, None), (0, 0)):
        tree = copy.deepcopy(VARYING)
        tree["coupling"]["edges"][0]["tau"]["rate"] = rate
        assert loads(_text(tree)).uncertainty.by_name("tau[a-b]").rate == want
    tree = copy.deepcopy(VARYING)
    del tree["coupling"]["edges"][0]["tau"]["rate"]
    assert loads(_text(tree)).uncertainty.by_name("tau[a-b]").rate is None
    raw = copy.deepcopy(RAW)
    raw["system"]["delays"][0]["tau"] = {"range": [0.1, 1], "rate": 0.2}
    p = loads(_text(raw)).uncertainty.by_name("tau[1]")
    assert (p.key, p.lo, p.hi, p.rate) == ("system.delays[0].tau", R(1, 10), 1, R(1, 5))


@pytest.mark.parametrize("tau, key, words", [
    ({"range": [0, 0.3], "rate": -0.1}, "coupling.edges[0].tau.rate", "negative"),
    ({"range": [0, 0.3], "rate": ".nan"}, "coupling.edges[0].tau.rate", "finite"),
    ({"range": [0, 0.3], "rate": ".inf"}, "coupling.edges[0].tau.rate", "unbounded"),
    ({"range": [0, 0.3], "rate": "fast"}, "coupling.edges[0].tau.rate", ""),
    ({"range": [0, 0.3], "rate": [1]}, "coupling.edges[0].tau.rate", "number"),
    ({"range": [0, 0.3], "rate": True}, "coupling.edges[0].tau.rate", "number"),
    ({"range": [0.2, 0.2], "rate": 0.1}, "coupling.edges[0].tau.rate", "point delay"),
    ({"range": [0.3, 0.1], "rate": 0.1}, "coupling.edges[0].tau.range", "exceeds"),
    ({"range": [-1, 0.1], "rate": 0.1}, "coupling.edges[0].tau.range[0]", "negative"),
    ({"range": [0, 1e9], "rate": 0.1}, "coupling.edges[0].tau.range[1]", "MAX_DELAY"),
    ({"range": 0.3, "rate": 0.1}, "coupling.edges[0].tau.range", "interval"),
    ({"range": [0, 0.3], "rate": 0.1, "max": 1}, "coupling.edges[0].tau.max", "unknown key"),
])
def test_a_bad_time_varying_range_is_one_located_line(tau, key, words):
    tree = copy.deepcopy(NETWORK)
    tree["coupling"]["edges"][0]["tau"] = tau
    text = _text(tree).replace("'.nan'", ".nan").replace("'.inf'", ".inf")
    with pytest.raises(SpecError) as err:
        loads(text, file="net.yaml")
    assert err.value.key == key and err.value.file == "net.yaml"
    assert words in err.value.problem and "\n" not in str(err.value)


def test_a_file_without_uncertainty_has_none():
    assert loads((ROOT / "examples" / "paper_three_arms.yaml").read_text()).uncertainty is None


@pytest.mark.parametrize("path, value, key, words", [
    (("coupling", "edges", 0, "tau"), [0.3, 0.1], "coupling.edges[0].tau", "exceeds"),
    (("coupling", "edges", 0, "tau"), [-0.1, 0.3], "coupling.edges[0].tau[0]", "negative"),
    (("coupling", "edges", 0, "tau"), [0, 1e9], "coupling.edges[0].tau[1]", "MAX_DELAY"),
    (("coupling", "edges", 0, "tau"), [0, ".nan"], "coupling.edges[0].tau[1]", ""),
    (("coupling", "edges", 0, "tau"), [0, 0.1, 0.2], "coupling.edges[0].tau", "two"),
    (("coupling", "edges", 0, "tau"), [0, "h"], "coupling.edges[0].tau[1]", ""),
    (("coupling", "edges", 0, "weight"), {"range": [-1, 2]}, "coupling.edges[0].weight.range",
     "positive"),
    (("coupling", "edges", 0, "weight"), {"nominal": 3, "range": [1, 2]},
     "coupling.edges[0].weight.nominal", "outside"),
    (("coupling", "edges", 0, "weight"), {"nominal": 1}, "coupling.edges[0].weight.range",
     "missing"),
    (("coupling", "edges", 0, "weight"), {"range": [1, 2], "x": 1},
     "coupling.edges[0].weight.x", "unknown key"),
    (("coupling", "pinning", "a"), {"range": "wide"}, "coupling.pinning.a.range", "interval"),
    (("uncertainty",), {"measurement": {"zz": [-0.1, 0.1]}}, "uncertainty.measurement.zz",
     "unknown agent"),
    (("uncertainty",), {"measurement": {"b": [-1.5, 0.1]}}, "uncertainty.measurement.b",
     "above -1"),
    (("uncertainty",), {"measurement": {"all": [-0.1, 0.1], "b": [0, 0.1]}},
     "uncertainty.measurement.all", "no agent"),
    (("uncertainty",), {"gain": 1}, "uncertainty.gain", "unknown key"),
    (("uncertainty",), [1, 2], "uncertainty", "mapping"),
    (("uncertainty",), {"measurement": {"b": [True, 0.1]}}, "uncertainty.measurement.b[0]",
     "number"),
])
def test_a_bad_value_is_one_located_line(path, value, key, words):
    tree = copy.deepcopy(NETWORK)
    node = tree
    for k in path[:-1]:
        node = node[k]
    node[path[-1]] = value
    text = _text(tree).replace("'.nan'", ".nan")
    with pytest.raises(SpecError) as err:
        loads(text, file="net.yaml")
    assert err.value.key == key and err.value.file == "net.yaml"
    assert words in err.value.problem and "\n" not in str(err.value)


def test_uncertainty_in_a_switching_file_or_on_a_raw_system_is_refused():
    text = (DATA.parent.parent / "examples" / "switching_ring_path.yaml").read_text()
    tree = yaml.safe_load(text)
    tree["uncertainty"] = {"measurement": {"all": [-0.1, 0.1]}}
    with pytest.raises(SpecError, match="switching"):
        loads(_text(tree), file="s.yaml")
    raw = copy.deepcopy(RAW)
    raw["uncertainty"] = {"measurement": {"all": [-0.1, 0.1]}}
    with pytest.raises(SpecError) as err:
        loads(_text(raw), file="r.yaml")
    assert err.value.key == "uncertainty"


def test_too_many_uncertain_parameters_names_the_limit():
    tree = {"dof": 1, "agents": [f"a{i}" for i in range(14)],
            "coupling": {"edges": [{"between": [f"a{i}", f"a{i + 1}"], "weight": 1,
                                    "tau": [0, 0.1]} for i in range(13)]}}
    with pytest.raises(SpecError, match="MAX_UNCERTAIN_PARAMETERS"):
        loads(_text(tree), file="big.yaml")


HOSTILE = st.one_of(
    st.none(), st.booleans(), st.integers(-10**30, 10**30),
    st.floats(allow_nan=True, allow_infinity=True), st.text(max_size=30),
    st.sampled_from(["1e999", "9**9**9", "nan", "-inf", "1/0", "x", "[", "{}", "a-b"]),
    st.lists(st.one_of(st.floats(allow_nan=True), st.integers(-5, 5), st.text(max_size=5)),
             max_size=4),
    st.dictionaries(st.sampled_from(["nominal", "range", "min", "all", "a", "b", "rate",
                                     "max"]),
                    st.one_of(st.floats(-3, 3), st.lists(st.floats(-3, 3), max_size=3)),
                    max_size=3))

#: every field of the uncertainty grammar (paths into NETWORK and RAW)
FIELDS = [("net", ("coupling", "edges", 0, "tau")), ("net", ("coupling", "edges", 0, "tau", 0)),
          ("net", ("coupling", "edges", 0, "tau", 1)), ("net", ("coupling", "edges", 0, "weight")),
          ("net", ("coupling", "edges", 0, "weight", "nominal")),
          ("net", ("coupling", "edges", 0, "weight", "range")),
          ("net", ("coupling", "edges", 0, "weight", "range", 0)),
          ("net", ("coupling", "pinning", "a")), ("net", ("coupling", "pinning", "a", "range")),
          ("net", ("uncertainty",)), ("net", ("uncertainty", "measurement")),
          ("net", ("uncertainty", "measurement", "b")),
          ("net", ("uncertainty", "measurement", "b", 1)),
          ("raw", ("system", "delays", 0, "B", 0, 0)),
          ("raw", ("system", "delays", 0, "B", 0, 0, "range")),
          ("raw", ("system", "delays", 0, "tau")), ("raw", ("system", "A")),
          ("tv", ("coupling", "edges", 0, "tau")), ("tv", ("coupling", "edges", 0, "tau", "rate")),
          ("tv", ("coupling", "edges", 0, "tau", "range")),
          ("tv", ("coupling", "edges", 0, "tau", "range", 1))]


@settings(max_examples=150)
@given(field=st.sampled_from(FIELDS), value=HOSTILE)
def test_fuzz_every_field(field, value):
    """A hostile value at any field of the grammar: a file, or one located SpecError."""
    which, path = field
    tree = copy.deepcopy({"net": NETWORK, "raw": RAW, "tv": VARYING}[which])
    node = tree
    for k in path[:-1]:
        node = node[k]
    node[path[-1]] = value
    try:
        text = _text(tree)
    except (yaml.YAMLError, ValueError):
        return
    with bounded(seconds=10):
        try:
            spec = loads(text, file="fuzz.yaml")
        except SpecError as err:
            assert err.file == "fuzz.yaml" and "\n" not in str(err)
            return
    box = spec.uncertainty
    for p in box.parameters if box else ():
        assert p.lo < p.hi and p.lo <= p.nominal <= p.hi
        assert p.rate is None or p.rate == "unbounded" or (p.kind == "delay" and p.rate >= 0)


def test_the_command_line_prints_one_line_and_exits_2(tmp_path):
    tree = copy.deepcopy(NETWORK)
    tree["coupling"]["edges"][0]["tau"] = [0.5, 0.1]
    path = tmp_path / "bad.yaml"
    path.write_text(_text(tree))
    out = subprocess.run([sys.executable, "-m", "delaystab", "certify", str(path)],
                         capture_output=True, text=True, timeout=120, cwd=ROOT)
    assert out.returncode == 2
    assert out.stderr.strip().count("\n") == 0
    assert f"{path}: coupling.edges[0].tau: " in out.stderr and "Traceback" not in out.stderr
