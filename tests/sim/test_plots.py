"""The simulation figures' axes-level functions draw into the Axes given and return it; the
figure-level ones compose them."""

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import delaystab  # noqa: E402
from delaystab.sim import plots  # noqa: E402

from conftest import EXAMPLES  # noqa: E402

SEED = EXAMPLES / "paper_three_arms.yaml"


def test_panels_take_ax_and_return_it():
    run = delaystab.simulate(SEED, linear=True, t_end=0.5)
    fig, axes = plt.subplots(1, 3)
    for f, ax in zip((plots.positions, plots.velocities, plots.torques), axes):
        assert f(run, 1, ax) is ax
        assert len(ax.lines) >= len(run.agents)            # one curve per robot
    fig = plots.overview(run)
    assert len(fig.axes) == 3 * run.dof
    sweep = delaystab.simulate(SEED, linear=True, t_end=0.5, sweep=[0.1, 0.3])
    ax = plots.disagreement(sweep)
    assert len(ax.lines) == 2 and ax.get_yscale() == "log"
    assert len(plots.overview(sweep).axes) == 1
    plt.close("all")
