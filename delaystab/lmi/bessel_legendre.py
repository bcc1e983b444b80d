"""The criterion's definition lives in the trusted kernel: `delaystab.kernel.bessel_legendre`."""

from ..kernel.bessel_legendre import program

__all__ = ["program"]
