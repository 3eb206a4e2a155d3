"""phm.dynamics (paper §3): simulate a degradation mode, the whole mode table or a component model
file. Configurations are dicts with the JSON keys of docs/dynamics.md ("drivetrain", "modes",
"scenario"); results are dicts of NumPy arrays (t, phi, omega, alpha, alpha_clean, ...) with the
integration statistics under "stats"."""
from . import _core
from ._reexport import reexport

__all__ = reexport(globals(), _core.dynamics)
