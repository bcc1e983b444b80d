"""The spectral abscissa against a coupling gain or a file parameter at the nominal delays:
the curve ``delaystab exact FILE --plot P --gain-range [NAME=]LO:HI[:N]`` draws beside the
stability chart."""

from __future__ import annotations

import numpy as np

from ..errors import SpecError

#: the name of the factor on every coupling weight (no parameter of the file)
GAIN = "gain"


def check_name(dde, name: str) -> None:
    """`SpecError` (key ``--gain-range``) unless ``name`` is `GAIN` or a parameter of the
    file of ``dde`` (an `ErrorDDE`)."""
    if name != GAIN and name not in dde.parameters:
        raise SpecError(f"the file has no parameter {name!r} (its parameters: "
                        f"{', '.join(dde.parameters) or 'none'}; or give LO:HI to scale "
                        "all coupling weights)", key="--gain-range")


def gain_curve(dde, name: str, gains, *, taus=None, values: dict | None = None):
    """(label, gains, abscissas [1/s]): the spectral abscissa of ``dde`` (an `ErrorDDE`) at
    each of ``gains``. ``name`` `GAIN`: every B_k (and A too for a network, whose A and B_k
    all come from the coupling) multiplied by the gain, at the delays ``taus`` [s] (default
    the file's); else the file's parameter ``name`` set to each value (with the other
    ``values``) and the system derived again. `SpecError` (key ``--gain-range``) for a name
    that is not a parameter of the file."""
    from .spectrum import spectral_abscissa
    from ..symbolic.error_dde import derive
    check_name(dde, name)
    gains = np.asarray(gains, dtype=float)
    points = []
    num = dde.numeric() if name == GAIN else None
    for g in gains:
        if name == GAIN:
            system = num.with_gain(g, undelayed=dde.kind == "network")
            points.append(spectral_abscissa(system, taus=taus))
        else:
            system = derive(dde.spec, {**(values or {}), name: float(g)}).numeric()
            points.append(spectral_abscissa(system))
    label = "coupling gain (factor on the weights)" if name == GAIN else name
    return label, gains, np.array(points)
