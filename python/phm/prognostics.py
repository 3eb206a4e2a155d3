"""phm.prognostics: RulEstimator.fit(units, feature_names, ...) on run-to-failure units given as
dicts {"name", "time", "features", "complete"}; predict(unit) -> dict with rul, lower, upper,
status; RUL metrics."""
from . import _core
from ._reexport import reexport

__all__ = reexport(globals(), _core.prognostics)
