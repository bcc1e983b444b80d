"""The criterion's definition lives in the trusted kernel: `delaystab.kernel.delay_independent`."""

from ..kernel.delay_independent import program

__all__ = ["program"]
