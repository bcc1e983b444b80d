"""The criterion's definition lives in the trusted kernel: `delaystab.kernel.multiple_delay`."""

from ..kernel.multiple_delay import MAX_PIECES, commensurate, pieces, program

__all__ = ["MAX_PIECES", "commensurate", "pieces", "program"]
