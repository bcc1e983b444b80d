"""A check the C-kernel tests share: a run in a fresh process leaves numba unimported."""

import os
import subprocess
import sys
from pathlib import Path

import delaystab


def imports_numba(code: str) -> bool:
    """Run ``code`` (which must print nothing) in a new Python with DELAYSTAB_KERNEL=c and the
    tested delaystab on the path; whether numba ended up in sys.modules."""
    root = Path(delaystab.__file__).resolve().parent.parent
    env = dict(os.environ, DELAYSTAB_KERNEL="c",
               PYTHONPATH=os.pathsep.join([str(root), os.environ.get("PYTHONPATH", "")]))
    out = subprocess.run([sys.executable, "-c", code + "; import sys; print('numba' in sys.modules)"],
                         env=env, capture_output=True, text=True, check=True)
    return out.stdout.strip() == "True"
