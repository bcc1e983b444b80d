"""Hypothesis strategies: random valid network files (as YAML data) of every form."""

import numpy as np
from hypothesis import strategies as st

DELAYS = [0.0, 0.2, 0.4, 0.7]


@st.composite
def spd_weights(draw, n):
    """A scalar, a positive diagonal or a full integer SPD matrix R R^T + I (n x n)."""
    form = draw(st.sampled_from(["scalar", "diagonal", "full"]))
    if form == "scalar":
        return draw(st.sampled_from([0.5, 1.0, 2.0, 3.5]))
    if form == "diagonal" or n == 1:
        return [draw(st.sampled_from([0.5, 1.0, 2.0, 3.0])) for _ in range(n)]
    R = np.array(draw(st.lists(st.integers(-2, 2), min_size=n * n, max_size=n * n))).reshape(n, n)
    return (R @ R.T + np.eye(n, dtype=int)).astype(int).tolist()


@st.composite
def networks(draw, max_agents=5, max_dof=3, schemes=("cross-coupled", "self-delayed"),
             pinning=True, directed=False):
    """YAML data of a random network: random graph (possibly disconnected), weights,
    per-edge delays from `DELAYS`, optional pinning; ``directed``: each pair linked by an
    undirected edge, a directed one either way, or two directed ones (own weights)."""
    p = draw(st.integers(2, max_agents))
    n = draw(st.integers(1, max_dof))
    agents = [f"R{i + 1}" for i in range(p)]
    pairs = [(i, j) for i in range(p) for j in range(i + 1, p)]
    chosen = draw(st.lists(st.sampled_from(pairs), min_size=1, unique=True))
    edges = []
    for i, j in chosen:
        form = draw(st.sampled_from(["between", "i->j", "j->i", "both"])) if directed \
            else "between"
        ends = {"between": [None], "i->j": [(i, j)], "j->i": [(j, i)],
                "both": [(i, j), (j, i)]}[form]
        for end in ends:
            edge = ({"between": [agents[i], agents[j]]} if end is None else
                    {"from": agents[end[0]], "to": agents[end[1]]})
            edge["weight"] = draw(spd_weights(n))
            if draw(st.booleans()):
                edge["tau"] = draw(st.sampled_from(DELAYS))
            edges.append(edge)
    data = {"dof": n, "agents": agents,
            "coupling": {"scheme": draw(st.sampled_from(schemes)), "edges": edges},
            "delay": {"tau": draw(st.sampled_from(DELAYS[1:]))}}
    if pinning and draw(st.booleans()):
        pinned = draw(st.lists(st.sampled_from(agents), min_size=1, max_size=2, unique=True))
        data["coupling"]["pinning"] = {a: draw(spd_weights(n)) for a in pinned}
    return data
