"""``design FILE --reaching``: raise the sliding gain K to meet the reaching estimate.

The reaching estimate (`delaystab.robots.reaching`) gives the factor c by which the file's K
must be scaled for the reaching condition (seed eq. 15) to hold over the arms' joint box
with the file's model error. The condition's left side is linear in K and its right side does
not depend on K, so K' = safety x c x K meets it with the factor 1 / safety. The designed
K is max(K, safety x c x K) per joint, written into the file's ``controller.K`` (a scalar
stays a scalar) like design's other edits (`delaystab.spec.yaml_edit.edit`). K does not enter
the error DDE, so the delay margins and certificates of the file are unchanged; a larger K
means larger torques in the reaching phase (check saturation with ``validate``). The result
is an ESTIMATE, not a proof, as the estimate it rests on.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

from ..robots.reaching import ReachingStatus

#: the default safety factor on the estimated gain
SAFETY = 1.5


@dataclass(frozen=True, eq=False)
class ReachingDesign:
    """The estimate before (``estimate``), the gains before and after (``K``, ``designed``
    [rad/s^2]), the ``safety`` factor, and the designed file's ``text`` (None when the
    estimate cannot be met)."""

    estimate: object
    K: tuple
    designed: tuple | None
    safety: float
    text: str | None
    original: str | None
    source: str | None

    @property
    def status(self) -> ReachingStatus:
        """MET (estimate) with the designed K, UNREACHABLE when no K meets the estimate."""
        return (ReachingStatus.MET if self.designed is not None
                else ReachingStatus.UNREACHABLE)

    @property
    def ok(self) -> bool:
        return self.status.ok

    def diff(self, tofile: str | None = None) -> str:
        from ..spec.yaml_edit import unified_diff
        if self.text is None or self.original is None:
            return ""
        name = self.source or "input"
        return unified_diff(self.original, self.text, name, tofile or f"{name} (designed)")

    def to_json(self) -> dict:
        return {"status": str(self.status),
                "ok": self.ok, "estimate": True, "proof": False, "safety": self.safety,
                "K": list(self.K), "K_designed": None if self.designed is None else
                list(self.designed), "reaching": self.estimate.to_json()}

    def to_text(self) -> str:
        fmt = ", ".join
        lines = self.estimate.to_text().splitlines()
        if self.designed is None:
            lines.append("  design --reaching: no K meets the estimate; K left as it is")
        else:
            lines.append(f"  design --reaching: K [{fmt(f'{k:.4g}' for k in self.K)}] -> "
                         f"[{fmt(f'{k:.4g}' for k in self.designed)}] (safety factor "
                         f"{self.safety:g}); an ESTIMATE, not a proof. K does not enter the "
                         "error DDE: margins and certificates are unchanged; check the larger "
                         "torques' saturation with validate")
        return "\n".join(lines)


def _up(x: float) -> float:
    """``x`` > 0 rounded up to 4 significant digits."""
    unit = 10.0 ** (math.floor(math.log10(x)) - 3)
    out = float(f"{math.ceil(x / unit) * unit:.4g}")
    return out if out >= x else float(f"{out + unit:.4g}")


def design_reaching(source, *, safety: float = SAFETY, samples: int | None = None):
    """The `ReachingDesign` of the network file ``source`` (a path)."""
    from ..robots import reaching
    from ..spec.network_file import load
    from ..spec.yaml_edit import edit, plain
    from ..spec.yaml_source import parse_yaml
    net = load(source)
    result = reaching.estimate(net, samples=samples)
    K = tuple(float(k) for k in net.setup.controller.K)
    original = Path(source).read_text(encoding="utf-8")
    if not math.isfinite(result.factor):
        return ReachingDesign(result, K, None, safety, None, original, str(source))
    scale = result.factor * safety
    designed = tuple(_up(k * scale) if scale > 1 else k for k in K)
    given = (plain(parse_yaml(original, file=str(source))).get("controller") or {}).get("K")
    value = list(designed) if isinstance(given, list) or len(set(designed)) > 1 \
        else designed[0]
    text = edit(original, [(["controller", "K"], value)], file=str(source))
    return ReachingDesign(result, K, designed, safety, text, original, str(source))
