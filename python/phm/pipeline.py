"""phm.pipeline: the paper end to end. run(config) takes a "phm.pipeline" configuration (a dict,
a JSON text, or None for the reference scenario; docs/reproduce.md) and returns every intermediate
result: per-mode arrays, the fitted Standardizer/Pca/MahalanobisModel/GaussianMixture objects, the
BIC curve, the indicators with their references and metrics, and the trained LSTM."""
from . import _core
from ._reexport import reexport

__all__ = reexport(globals(), _core.pipeline)
