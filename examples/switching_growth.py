"""The growth rates of examples/switching_unstable.yaml: the envelope of |q_1 - q_2| (max
over 12 s windows) under the file's periodic switching signal and with each mode alone, for
the linear error DDE and the nonlinear arms; the rate [1/s] is a least-squares fit of
log(envelope) over the last two thirds of the run (t_end = 300 s).

    python examples/switching_growth.py
"""

import dataclasses
from pathlib import Path

import numpy as np

import delaystab

FILE = Path(__file__).with_name("switching_unstable.yaml")


def growth(run, window=12.0):
    """(rate [1/s], first envelope, last envelope) of |q_1 - q_2| [rad]."""
    y, t = run.q[0, :, 0, 0] - run.q[0, :, 1, 0], run.t
    starts = np.arange(0.0, t[-1] - window + 1e-9, window)
    env = np.array([np.abs(y[(t >= a) & (t < a + window)]).max() for a in starts])
    lo = len(env) // 3
    return float(np.polyfit(starts[lo:], np.log(env[lo:]), 1)[0]), env[0], env[-1]


def main() -> None:
    net = delaystab.load(FILE)
    alone = dataclasses.replace(net.setup, simulation=dataclasses.replace(
        net.setup.simulation, switching=None))
    for linear in (True, False):
        what = "linear error DDE" if linear else "nonlinear arms"
        rate, first, last = growth(delaystab.simulate(net, linear=linear))
        print(f"{what}, switching: rate {rate:.4f} 1/s, envelope {first:.3g} -> {last:.3g} rad")
        for k, mode in enumerate(net.modes):
            rate, first, last = growth(delaystab.simulate(mode, alone, linear=linear))
            print(f"  mode {k} alone: rate {rate:.4f} 1/s, envelope {first:.3g} -> {last:.3g}")


if __name__ == "__main__":
    main()
