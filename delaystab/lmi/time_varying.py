"""The criterion's definition lives in the trusted kernel: `delaystab.kernel.time_varying`."""

from ..kernel.time_varying import program

__all__ = ["program"]
