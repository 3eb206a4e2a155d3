"""phm: physics-aided prognostics and health management of servo-driven joints, from Python.

Submodules (docs/python.md):
    phm.dynamics     §3  simulate degradation modes, mode tables, component model files
    phm.features     §4  windowed features, Standardizer, Pca, MahalanobisModel
    phm.gmm          §5  GaussianMixture (a scikit-learn estimator) and the EM core
    phm.health       §5  GMM-NLL / Mahalanobis indicators, references, Normalized-RUL, metrics
    phm.cwt          §6  continuous wavelet transform, scalograms, frames
    phm.lstm         §6  LSTM model, training with a per-epoch callback, PyTorch state_dict
    phm.pipeline         the paper end to end: run(config) -> NumPy arrays and dicts
    phm.prognostics      RUL estimators fitted on run-to-failure fleets

Arrays: rows are observations (N x D), float64; a Fortran-ordered float64 array is read in place,
anything else is converted once. Bad input raises ValueError with the library's message (TypeError
when an argument cannot be converted to an array of the right rank at all).
"""
from . import _core
from . import cwt, dynamics, features, gmm, health, lstm, pipeline, prognostics

__version__ = _core.__version__
__all__ = ["cwt", "dynamics", "features", "gmm", "health", "lstm", "pipeline", "prognostics", "__version__"]
