"""What a run of URDF arms did against their limits: torque saturation, joint-limit violations.

A URDF gives each joint an effort limit [N m], a velocity limit [rad/s] and a position range
[rad]. The simulator (`delaystab.sim.rigid_body`) clips each joint's commanded torque at its
effort limit (unless the robot section says ``saturate: false``) and, at every step t_k = k dt,
hands the commanded torque and the true state to a `LimitRecorder`, which counts per agent
and joint the steps at which the commanded torque exceeded the limit (saturation), the
position left [lower, upper] or |q'| exceeded the velocity limit, with the first and last
such instant [s] and the worst excess. The certified delay margin is about the loop without
saturation (the sliding phase s' = -K sigma(s) needs the whole equivalent control): a run
whose torques saturate has left that premise, which `LimitRecord.premise` says.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..jsonio import jsonable

#: what is recorded, in the order of `LimitRecord.events`: (key, words, unit)
KINDS = (("saturation", "torque beyond the effort limit", "N m"),
         ("position", "position outside the joint range", "rad"),
         ("velocity", "speed beyond the velocity limit", "rad/s"))


class LimitRecorder:
    """Collects one run's events, step by step (arrays are (p, n): agents x joints)."""

    def __init__(self, lower, upper, velocity, effort, dt: float):
        self.lower, self.upper = np.asarray(lower, float), np.asarray(upper, float)
        self.velocity, self.effort = np.asarray(velocity, float), np.asarray(effort, float)
        self.dt = float(dt)
        shape = self.lower.shape
        self.count = {k: np.zeros(shape, dtype=np.int64) for k, _, _ in KINDS}
        self.first = {k: np.full(shape, np.nan) for k, _, _ in KINDS}
        self.last = {k: np.full(shape, np.nan) for k, _, _ in KINDS}
        self.worst = {k: np.zeros(shape) for k, _, _ in KINDS}
        self.steps = 0

    def step(self, k: int, q, dq, u) -> None:
        """Step k (t = k dt [s]): the true positions q [rad], velocities dq [rad/s] and the
        commanded torques u [N m] before clipping."""
        t = k * self.dt
        self.steps += 1
        excess = {"saturation": np.abs(u) - self.effort,
                  "position": np.maximum(self.lower - q, q - self.upper),
                  "velocity": np.abs(dq) - self.velocity}
        for kind, e in excess.items():
            hit = e > 0
            if not hit.any():
                continue
            self.count[kind] += hit
            self.first[kind] = np.where(hit & np.isnan(self.first[kind]), t, self.first[kind])
            self.last[kind] = np.where(hit, t, self.last[kind])
            self.worst[kind] = np.where(hit, np.maximum(self.worst[kind], e), self.worst[kind])

    def adopt(self, count, first, last, worst, *, steps: int) -> None:
        """Take the counts, first and last instants [s] and worst excesses of a run recorded
        elsewhere (the compiled loop's), each (3, p, n) in `KINDS` order, over ``steps``
        steps."""
        for k, (kind, _, _) in enumerate(KINDS):
            self.count[kind] = np.array(count[k], dtype=np.int64)
            self.first[kind] = np.array(first[k], dtype=float)
            self.last[kind] = np.array(last[k], dtype=float)
            self.worst[kind] = np.array(worst[k], dtype=float)
        self.steps = int(steps)

    def record(self, agents, joints, clipped) -> "LimitRecord":
        """The `LimitRecord` of the run (``joints``: per agent its joint names; ``clipped``:
        per agent whether its torques were clipped)."""
        events = []
        for kind, _, _ in KINDS:
            for i, j in zip(*np.nonzero(self.count[kind])):
                events.append(LimitEvent(kind, agents[i], int(j), joints[i][j],
                                         float(self.first[kind][i, j]),
                                         float(self.last[kind][i, j]),
                                         int(self.count[kind][i, j]),
                                         float(self.worst[kind][i, j])))
        events.sort(key=lambda e: (e.first, [k for k, _, _ in KINDS].index(e.kind)))
        return LimitRecord(tuple(agents), tuple(tuple(j) for j in joints),
                           tuple(bool(c) for c in clipped), self.effort.copy(),
                           self.steps, tuple(events))


@dataclass(frozen=True)
class LimitEvent:
    """One agent's joint against one limit: from ``first`` to ``last`` [s] in ``steps``
    steps, by at most ``worst`` (N m, rad or rad/s beyond the limit)."""

    kind: str            # saturation | position | velocity
    agent: str
    joint: int           # 0-based
    name: str            # the URDF joint's name
    first: float
    last: float
    steps: int
    worst: float

    def words(self, steps: int) -> str:
        what = dict((k, w) for k, w, _ in KINDS)[self.kind]
        unit = dict((k, u) for k, _, u in KINDS)[self.kind]
        share = 100.0 * self.steps / max(steps, 1)
        return (f"{self.agent} joint {self.joint + 1} ({self.name}): {what} from t = "
                f"{self.first:.4g} s to {self.last:.4g} s ({share:.3g}% of the steps, by up to "
                f"{self.worst:.4g} {unit})")


@dataclass(frozen=True, eq=False)
class LimitRecord:
    """The limits of one run's URDF arms and what happened against them.

    ``clipped``: per agent, whether its torques were clipped at ``effort`` (p, n) [N m] (the
    URDF's effort limits, or a saturation disturbance's lower limit); ``steps``: the steps
    checked; ``events``: the `LimitEvent`s, earliest first."""

    agents: tuple[str, ...]
    joints: tuple[tuple[str, ...], ...]
    clipped: tuple[bool, ...]
    effort: np.ndarray
    steps: int
    events: tuple[LimitEvent, ...] = ()

    def of(self, kind: str) -> tuple[LimitEvent, ...]:
        return tuple(e for e in self.events if e.kind == kind)

    @property
    def saturated(self) -> bool:
        """Whether a clipped torque saturated (the run's loop is not the certified one)."""
        return any(self.clipped[self.agents.index(e.agent)] for e in self.of("saturation"))

    def premise(self) -> str | None:
        """Why the certified margin's premise is broken (which joint, when), or None."""
        sat = [e for e in self.of("saturation") if self.clipped[self.agents.index(e.agent)]]
        if not sat:
            return None
        e = sat[0]
        more = f" (and {len(sat) - 1} more joints)" if len(sat) > 1 else ""
        return (f"torques saturate: {e.agent} joint {e.joint + 1} ({e.name}) hit its effort "
                f"limit {self.effort[self.agents.index(e.agent), e.joint]:.4g} N m at t = "
                f"{e.first:.4g} s{more}; the certified margin assumes the whole equivalent "
                "control is applied")

    def lines(self) -> list[str]:
        """What ``delaystab simulate`` prints of the limits."""
        clipped = [a for a, c in zip(self.agents, self.clipped) if c]
        if len(clipped) == len(self.agents):
            how = "torques clipped at the effort limits of the URDF or MJCF"
        elif not clipped:
            how = "torques not clipped (saturate: false)"
        else:
            how = "torques clipped at the effort limits of the URDF or MJCF for " + ", ".join(clipped)
        if not self.events:
            return [f"  limits: {how}; no saturation, every joint within its position and "
                    "velocity limits"]
        out = [f"  limits: {how}; {len(self.events)} events:"]
        out += [f"    {e.words(self.steps)}" for e in self.events[:12]]
        if len(self.events) > 12:
            out.append(f"    ... {len(self.events) - 12} more (see --json)")
        return out

    def to_json(self) -> dict:
        return jsonable({
            "clipped": dict(zip(self.agents, self.clipped)),
            "effort_limits": {a: self.effort[i].tolist() for i, a in enumerate(self.agents)},
            "joints": {a: list(j) for a, j in zip(self.agents, self.joints)},
            "steps": self.steps,
            "saturated": self.saturated,
            "premise_broken": self.premise(),
            **{kind: [{"agent": e.agent, "joint": e.joint, "name": e.name,
                       "first": e.first, "last": e.last, "steps": e.steps, "worst": e.worst}
                      for e in self.of(kind)] for kind, _, _ in KINDS}})
