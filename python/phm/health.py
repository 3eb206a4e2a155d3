"""phm.health (paper §5): GmmNllIndicator (Eq. 3), MahalanobisIndicator, HealthReference (Eq. 6)
with normalized_rul (Eq. 5), mode_medians (Eq. 4), quality metrics."""
from . import _core
from ._reexport import reexport

__all__ = reexport(globals(), _core.health)
