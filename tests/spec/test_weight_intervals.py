"""Matrix weights and pinning gains with intervals per entry (`delaystab.spec.intervals`):
the entries read as parameters (the (i, j) and (j, i) entries one), the nominal file the
other analyses see, the relative form P%, positive definiteness over the whole box, and
every bad value one located `SpecError` line."""

import copy

import pytest
import sympy as sp
import yaml
from hypothesis import given, settings
from hypothesis import strategies as st

from delaystab.errors import SpecError
from delaystab.spec.network_file import loads

from test_fuzz_files import bounded

R = sp.Rational
FULL = {"nominal": [[2, 0.5], [0.5, 1]],
        "range": [[[1.8, 2.2], [0.4, 0.6]], [[0.4, 0.6], [1, 1]]]}
NETWORK = {
    "dof": 2, "agents": ["a", "b", "c"],
    "coupling": {"scheme": "self-delayed",
                 "edges": [{"between": ["a", "b"], "weight": FULL},
                           {"between": ["b", "c"], "weight": {"nominal": [1, 2],
                                                              "range": "10%"}}],
                 "pinning": {"a": {"nominal": [[1, 0.2], [0.2, 1]], "range": "50%"}}},
    "delay": {"tau": 0.2},
}


def _load(tree):
    return loads(yaml.safe_dump(tree, sort_keys=False), file="net.yaml")


def _with(path, value):
    tree = copy.deepcopy(NETWORK)
    node = tree
    for k in path[:-1]:
        node = node[k]
    node[path[-1]] = value
    return tree


def test_each_uncertain_entry_is_one_parameter_and_the_nominal_is_read():
    spec = _load(NETWORK)
    got = {p.key: (p.name, p.kind, p.lo, p.nominal, p.hi) for p in spec.uncertainty.parameters}
    assert got == {
        "coupling.edges[0].weight[0][0]": ("w[a-b][1,1]", "weight", R(9, 5), 2, R(11, 5)),
        "coupling.edges[0].weight[0][1]": ("w[a-b][1,2]", "weight", R(2, 5), R(1, 2), R(3, 5)),
        # [1][1] is a one-point interval: no uncertainty; [1][0] is [0][1]
        "coupling.edges[1].weight[0][0]": ("w[b-c][1,1]", "weight", R(9, 10), 1, R(11, 10)),
        "coupling.edges[1].weight[1][1]": ("w[b-c][2,2]", "weight", R(9, 5), 2, R(11, 5)),
        # 50 % of every nonzero entry of the pinning gain
        "coupling.pinning.a[0][0]": ("k[a][1,1]", "pinning", R(1, 2), 1, R(3, 2)),
        "coupling.pinning.a[0][1]": ("k[a][1,2]", "pinning", R(1, 10), R(1, 5), R(3, 10)),
        "coupling.pinning.a[1][1]": ("k[a][2,2]", "pinning", R(1, 2), 1, R(3, 2)),
    }
    # the nominal network is what every other analysis reads
    assert spec.edges[0].weight == sp.Matrix([[2, R(1, 2)], [R(1, 2), 1]])
    assert spec.edges[1].weight == sp.diag(1, 2)
    assert spec.pinning[0][1] == sp.Matrix([[1, R(1, 5)], [R(1, 5), 1]])


def test_without_a_nominal_the_midpoint_in_the_ranges_form():
    spec = _load(_with(("coupling", "edges", 0, "weight"), {"range": FULL["range"]}))
    assert spec.edges[0].weight == sp.Matrix([[2, R(1, 2)], [R(1, 2), 1]])
    spec = _load(_with(("coupling", "edges", 1, "weight"), {"range": [[0.5, 1.5], [1, 3]]}))
    assert spec.edges[1].weight == sp.diag(1, 2)


def test_a_box_positive_definite_at_its_centre_but_not_everywhere_is_refused():
    """Entries [1,1], [2,2] in [1, 3] and [1,2] in [0, 2]: the centre (2, 1; 1, 2) is PD, the
    point (1, 2; 2, 1) of the box is not: Rohn's sign vertices find it."""
    box = {"range": [[[1, 3], [0, 2]], [[0, 2], [1, 3]]]}
    with pytest.raises(SpecError) as err:
        _load(_with(("coupling", "edges", 0, "weight"), box))
    assert err.value.key == "coupling.edges[0].weight.range"
    assert "not positive definite at every point" in err.value.problem
    assert "\n" not in str(err.value)


def test_a_box_whose_every_point_is_positive_definite_is_accepted_exactly():
    """(2, c; c, 1) with c in [-1.4, 1.4]: det 2 - 1.96 > 0 at the ends, the norm bound
    (lambda_min(centre) = 1 < 1.4) fails and the exact sign-vertex test decides it."""
    box = {"nominal": [[2, 0], [0, 1]], "range": [[[2, 2], [-1.4, 1.4]], [[-1.4, 1.4], [1, 1]]]}
    spec = _load(_with(("coupling", "edges", 0, "weight"), box))
    assert [p.name for p in spec.uncertainty.parameters][0] == "w[a-b][1,2]"
    box["range"][0][1] = box["range"][1][0] = [-1.5, 1.5]        # det 2 - 2.25 < 0
    with pytest.raises(SpecError, match="not positive definite"):
        _load(_with(("coupling", "edges", 0, "weight"), box))


@pytest.mark.parametrize("value, key, words", [
    ({"nominal": [[2, 0.5], [0.5, 1]], "range": [[[1.8, 2.2], [0.4, 0.6]], [[0.3, 0.6], [1, 1]]]},
     "coupling.edges[0].weight.range", "one parameter"),
    ({"nominal": [[2, 0.5], [0.4, 1]], "range": [[[1.8, 2.2], [0.4, 0.6]], [[0.4, 0.6], [1, 1]]]},
     "coupling.edges[0].weight.nominal", "not symmetric"),
    ({"nominal": [[2, 0.7], [0.7, 1]], "range": FULL["range"]},
     "coupling.edges[0].weight.nominal[0][1]", "outside"),
    ({"nominal": [[2, 0.5], [0.5, 1]], "range": [[[1.8, 2.2], [0.4, 0.6]]]},
     "coupling.edges[0].weight.range", "2 rows"),
    ({"nominal": [[2, 0.5], [0.5, 1]], "range": [[[1.8, 2.2], [0.4, 0.6]], [[0.4, 0.6]]]},
     "coupling.edges[0].weight.range", "2 rows of 2"),
    ({"nominal": [[2, 0.5], [0.5, 1]], "range": [[[1.8, 2.2], 0.5], [[0.4, 0.6], [1, 1]]]},
     "coupling.edges[0].weight.range[0][1]", "interval"),
    ({"nominal": [[2, 0.5], [0.5, 1]], "range": [[[2.2, 1.8], [0.4, 0.6]], [[0.4, 0.6], [1, 1]]]},
     "coupling.edges[0].weight.range[0][0]", "exceeds"),
    ({"nominal": [[2, 0.5], [0.5]], "range": "10%"}, "coupling.edges[0].weight.nominal",
     "square"),
    ({"nominal": [[2, 0.5], 1], "range": "10%"}, "coupling.edges[0].weight.nominal", "mix"),
    ({"nominal": [[2, "x"], [0.5, 1]], "range": "10%"},
     "coupling.edges[0].weight.nominal[0][1]", ""),
    ({"nominal": [[2, 0.5], [0.5, 1]], "range": "120%"}, "coupling.edges[0].weight.range",
     "below 100 %"),
    ({"nominal": [[2, 0.5], [0.5, 1]], "range": "ten%"}, "coupling.edges[0].weight.range", ""),
    ({"range": "10%"}, "coupling.edges[0].weight.nominal", "relative"),
    ({"nominal": [1, 1], "range": [[0.5, 1.5]]}, "coupling.edges[0].weight.range",
     "one per diagonal entry"),
    ({"nominal": [1, 1], "range": [[-0.5, 1.5], [0.5, 1.5]]}, "coupling.edges[0].weight.range",
     "not positive definite"),
    ({"nominal": [1, 1, 1], "range": "10%"}, "coupling.edges[0].weight", "dof is 2"),
    ({"nominal": [[1, 0.5], [0.5, 1]], "range": [[[0.5, 1.5], [0.4, 0.6]],
                                                   [[0.4, 0.6], [0.5, 1.5]]], "x": 1},
     "coupling.edges[0].weight.x", "unknown key"),
    ({"nominal": 1.0, "range": "5%"}, None, None),                    # the scalar form too
])
def test_a_bad_matrix_interval_is_one_located_line(value, key, words):
    tree = _with(("coupling", "edges", 0, "weight"), value)
    if key is None:
        p = _load(tree).uncertainty.parameters[0]
        assert (p.key, p.lo, p.hi) == ("coupling.edges[0].weight", R(19, 20), R(21, 20))
        return
    with pytest.raises(SpecError) as err:
        _load(tree)
    assert err.value.key == key and err.value.file == "net.yaml"
    assert words in err.value.problem and "\n" not in str(err.value)


def test_a_pinning_gains_entries_are_checked_the_same_way():
    bad = {"nominal": [[1, 0.2], [0.2, 1]], "range": [[[1, 1], [0.1, 0.3]], [[0.1, 0.4], [1, 1]]]}
    with pytest.raises(SpecError) as err:
        _load(_with(("coupling", "pinning", "a"), bad))
    assert err.value.key == "coupling.pinning.a.range" and "one parameter" in err.value.problem


HOSTILE = st.recursive(
    st.one_of(st.none(), st.booleans(), st.integers(-10**30, 10**30),
              st.floats(allow_nan=True, allow_infinity=True), st.text(max_size=6),
              st.sampled_from(["10%", "-5%", "1e999%", "%", "nan", "x", "1/0", "100%"])),
    lambda inner: st.one_of(st.lists(inner, max_size=3),
                            st.dictionaries(st.sampled_from(["nominal", "range", "x"]), inner,
                                            max_size=2)),
    max_leaves=12)

#: every field of the per-entry grammar (paths into NETWORK)
FIELDS = [("coupling", "edges", 0, "weight"), ("coupling", "edges", 0, "weight", "nominal"),
          ("coupling", "edges", 0, "weight", "nominal", 0),
          ("coupling", "edges", 0, "weight", "nominal", 0, 1),
          ("coupling", "edges", 0, "weight", "range"),
          ("coupling", "edges", 0, "weight", "range", 0),
          ("coupling", "edges", 0, "weight", "range", 0, 1),
          ("coupling", "edges", 0, "weight", "range", 1, 0, 1),
          ("coupling", "edges", 1, "weight", "range"), ("coupling", "pinning", "a"),
          ("coupling", "pinning", "a", "nominal")]


@settings(max_examples=200, deadline=None)
@given(path=st.sampled_from(FIELDS), value=HOSTILE)
def test_fuzz_every_entry_field(path, value):
    """A hostile value at any field of the per-entry grammar: a file whose every weight of
    the box is positive definite, or one located SpecError."""
    try:
        text = yaml.safe_dump(_with(path, value), sort_keys=False)
    except (yaml.YAMLError, ValueError):
        return
    with bounded(seconds=10):
        try:
            spec = loads(text, file="fuzz.yaml")
        except SpecError as err:
            assert err.file == "fuzz.yaml" and "\n" not in str(err)
            return
    for p in spec.uncertainty.parameters:
        assert p.lo < p.hi and p.lo <= p.nominal <= p.hi
