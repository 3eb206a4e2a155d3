"""phm.features (paper §4): extract(signal, length=100, hop=100) -> FeatureMatrix (values, names,
starts, lengths); Standardizer, Pca, MahalanobisModel with scikit-learn's conventions."""
from . import _core
from ._reexport import reexport

__all__ = reexport(globals(), _core.features)
