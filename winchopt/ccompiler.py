"""The system C compiler, for the parts of winchopt that turn CasADi functions into machine code:
the co-design's integrators (CasADi's just-in-time "shell" compiler), the operability chart's
sea model and the FMU binary.  Every user of compiled code keeps a path without it: the same
functions evaluated in CasADi's virtual machine."""
from __future__ import annotations

import os
import shutil

DISABLE = "WINCHOPT_NO_COMPILE"
"""Environment variable: set to 1 and the integrators stay on CasADi's virtual machine (the FMU
export, which cannot do without a compiler, ignores it)."""


def compiler() -> list[str] | None:
    """The C compiler command ($CC, else gcc, else cc on the PATH), or None."""
    import shlex

    if os.environ.get("CC"):
        cmd = shlex.split(os.environ["CC"])
        return cmd if cmd and shutil.which(cmd[0]) else None
    found = shutil.which("gcc") or shutil.which("cc")
    return [found] if found else None


def jit_compiler() -> list[str] | None:
    """The compiler for the integrators' just-in-time code: compiler(), unless DISABLE is set."""
    if os.environ.get(DISABLE, "").strip() not in ("", "0"):
        return None
    return compiler()
