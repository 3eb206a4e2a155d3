"""phm.gmm: Gaussian mixtures (Eq. 2 of the paper) fitted by EM in C++.

``GaussianMixture`` is a scikit-learn estimator with ``sklearn.mixture.GaussianMixture``'s
constructor keywords, methods and fitted attributes (same names, same layouts), so it drops into
``sklearn.pipeline.Pipeline`` and ``GridSearchCV``; the EM iterations run in phm's C++ core with
the GIL released. ``fit``/``select`` are the library's functions as they are (dict results).
"""
import warnings

import numpy as np
from sklearn.base import BaseEstimator, DensityMixin
from sklearn.exceptions import ConvergenceWarning
from sklearn.utils import check_random_state
from sklearn.utils.validation import check_is_fitted

from . import _core

_gmm = _core.gmm

Mixture = _gmm.GaussianMixture
fit = _gmm.fit
fit_warm = _gmm.fit_warm
select = _gmm.select
estimate_parameters = _gmm.estimate_parameters
n_parameters = _gmm.n_parameters

COVARIANCE_TYPES = ("full", "tied", "diag", "spherical")
INIT_PARAMS = ("kmeans", "k-means++", "random", "random_from_data")


def to_core_layout(covariance_type, array):
    """scikit-learn's layout of covariances/precisions -> the library's list of matrices."""
    a = np.asarray(array, dtype=np.float64)
    if covariance_type == "full":
        if a.ndim != 3:
            raise ValueError(f"full covariances/precisions must have shape (K, d, d), got {a.shape}")
        return [np.asfortranarray(a[k]) for k in range(a.shape[0])]
    if covariance_type == "spherical":
        if a.ndim != 1:
            raise ValueError(f"spherical covariances/precisions must have shape (K,), got {a.shape}")
        return [a.reshape(-1, 1)]
    if a.ndim != 2:
        raise ValueError(f"{covariance_type} covariances/precisions must be 2-D, got {a.shape}")
    return [np.asfortranarray(a)]


def from_core_layout(covariance_type, matrices):
    """The library's list of matrices -> scikit-learn's layout."""
    if covariance_type == "full":
        return np.stack([np.asarray(m) for m in matrices])
    if covariance_type == "spherical":
        return np.asarray(matrices[0])[:, 0].copy()
    return np.asarray(matrices[0])


def _seed(random_state):
    """An int is used as the library's seed itself (so results equal the C++/CLI runs with that
    seed); None or a RandomState draws one, as scikit-learn draws from its generator."""
    if isinstance(random_state, (int, np.integer)) and not isinstance(random_state, bool):
        if random_state < 0:
            raise ValueError(f"random_state must be >= 0, got {random_state}")
        return int(random_state)
    return int(check_random_state(random_state).randint(0, 2**31 - 1))


class GaussianMixture(DensityMixin, BaseEstimator):
    """Gaussian mixture fitted by EM (Dempster, Laird & Rubin 1977) with scikit-learn 1.2's
    semantics (tol on the per-sample mean log-likelihood, reg_covar on the diagonal, n_init
    restarts keeping the best lower bound), computed by phm's C++ core.

    Parameters are scikit-learn's; ``n_threads`` (None = all cores) sets the E-step threads and
    never changes the numbers. ``verbose`` and ``verbose_interval`` are accepted and ignored.
    """

    def __init__(self, n_components=1, *, covariance_type="full", tol=1e-3, reg_covar=1e-6, max_iter=100,
                 n_init=1, init_params="kmeans", weights_init=None, means_init=None, precisions_init=None,
                 random_state=None, warm_start=False, verbose=0, verbose_interval=10, n_threads=None):
        self.n_components = n_components
        self.covariance_type = covariance_type
        self.tol = tol
        self.reg_covar = reg_covar
        self.max_iter = max_iter
        self.n_init = n_init
        self.init_params = init_params
        self.weights_init = weights_init
        self.means_init = means_init
        self.precisions_init = precisions_init
        self.random_state = random_state
        self.warm_start = warm_start
        self.verbose = verbose
        self.verbose_interval = verbose_interval
        self.n_threads = n_threads

    # ---- parameters -------------------------------------------------------------------
    def _check_parameters(self, X):
        def integer(name, low):
            value = getattr(self, name)
            if not isinstance(value, (int, np.integer)) or isinstance(value, bool) or value < low:
                raise ValueError(f"{name} must be an integer >= {low}, got {value!r}")

        integer("n_components", 1)
        integer("max_iter", 0)
        integer("n_init", 1)
        for name in ("tol", "reg_covar"):
            value = getattr(self, name)
            if not isinstance(value, (int, float, np.floating, np.integer)) or not value >= 0:
                raise ValueError(f"{name} must be a number >= 0, got {value!r}")
        if self.covariance_type not in COVARIANCE_TYPES:
            raise ValueError(f"covariance_type must be one of {COVARIANCE_TYPES}, got {self.covariance_type!r}")
        if self.init_params not in INIT_PARAMS:
            raise ValueError(f"init_params must be one of {INIT_PARAMS}, got {self.init_params!r}")
        if self.n_threads is not None and (not isinstance(self.n_threads, (int, np.integer)) or self.n_threads < 1):
            raise ValueError(f"n_threads must be None or an integer >= 1, got {self.n_threads!r}")
        if X.shape[0] < self.n_components:
            raise ValueError("Expected n_samples >= n_components but got "
                             f"n_components = {self.n_components}, n_samples = {X.shape[0]}")

    def _threads(self):
        return 0 if self.n_threads is None else int(self.n_threads)

    def _initial_model(self, X, seed):
        """The user's start: the given weights/means/precisions, the missing ones from the
        `init_params` initialisation (what scikit-learn does with a partial *_init)."""
        k, d = self.n_components, X.shape[1]
        complete = self.weights_init is not None and self.means_init is not None and self.precisions_init is not None
        base = None if complete else _gmm.fit(X, k, self.covariance_type, max_iter=0, n_init=1, init=self.init_params,
                                              seed=seed, reg_covar=self.reg_covar, threads=self._threads())["model"]
        weights = base.weights if self.weights_init is None else np.asarray(self.weights_init, dtype=np.float64)
        means = base.means if self.means_init is None else np.asarray(self.means_init, dtype=np.float64)
        if weights.shape != (k,):
            raise ValueError(f"weights_init must have shape ({k},), got {weights.shape}")
        if means.shape != (k, d):
            raise ValueError(f"means_init must have shape ({k}, {d}), got {means.shape}")
        if self.precisions_init is None:
            return Mixture(self.covariance_type, weights, np.asfortranarray(means), base.covariances)
        precisions = to_core_layout(self.covariance_type, self.precisions_init)
        return Mixture.from_precisions(self.covariance_type, weights, np.asfortranarray(means), precisions)

    # ---- fitting ----------------------------------------------------------------------
    def fit(self, X, y=None):
        """Estimate the parameters by EM; returns self."""
        X = self._validate_data(X, dtype=[np.float64, np.float32], ensure_min_samples=2)
        self._check_parameters(X)
        X = np.asfortranarray(X, dtype=np.float64)  # the core reads a Fortran-ordered float64 array in place
        seed = _seed(self.random_state)
        common = dict(tol=float(self.tol), reg_covar=float(self.reg_covar), max_iter=int(self.max_iter),
                      threads=self._threads())
        if self.warm_start and hasattr(self, "_mixture"):
            result = _gmm.fit_warm(X, self._mixture, **common)
        elif self.weights_init is not None or self.means_init is not None or self.precisions_init is not None:
            result = _gmm.fit(X, self.n_components, self.covariance_type, n_init=int(self.n_init), init="user",
                              seed=seed, initial=self._initial_model(X, seed), **common)
        else:
            result = _gmm.fit(X, self.n_components, self.covariance_type, n_init=int(self.n_init),
                              init=self.init_params, seed=seed, **common)
        if result["status"] == "collapsed":
            raise ValueError("Fitting the mixture model failed because some components have ill-defined "
                             f"empirical covariance (component {result['collapsed_component']}). "
                             "Try to decrease the number of components, or increase reg_covar.")
        self._set_fitted(result)
        if not self.converged_ and self.max_iter > 0:
            warnings.warn("Initialization did not converge. Try different init parameters, or increase max_iter, "
                          "tol or check for degenerate data.", ConvergenceWarning)
        return self

    def _set_fitted(self, result):
        m = result["model"]
        t = self.covariance_type
        self._mixture = m
        self.weights_ = np.asarray(m.weights)
        self.means_ = np.asarray(m.means)
        self.covariances_ = from_core_layout(t, m.covariances)
        self.precisions_ = from_core_layout(t, m.precisions)
        self.precisions_cholesky_ = from_core_layout(t, m.precisions_cholesky)
        self.converged_ = bool(result["converged"])
        self.n_iter_ = int(result["n_iter"])
        self.lower_bound_ = float(result["lower_bound"])

    def fit_predict(self, X, y=None):
        """fit(X) and the most probable component of every row."""
        return self.fit(X).predict(X)

    # ---- scoring ----------------------------------------------------------------------
    def _checked(self, X):
        check_is_fitted(self)
        X = self._validate_data(X, reset=False, dtype=[np.float64, np.float32])
        return np.asfortranarray(X, dtype=np.float64)

    def score_samples(self, X):
        """log p(x) of every row (log-sum-exp over the components)."""
        return self._mixture.score_samples(self._checked(X), self._threads())

    def score(self, X, y=None):
        """Mean log-likelihood of the rows."""
        return float(self._mixture.score(self._checked(X), self._threads()))

    def predict(self, X):
        return np.asarray(self._mixture.predict(self._checked(X)), dtype=np.int64)

    def predict_proba(self, X):
        return self._mixture.predict_proba(self._checked(X))

    def bic(self, X):
        return float(self._mixture.bic(self._checked(X)))

    def aic(self, X):
        return float(self._mixture.aic(self._checked(X)))

    def sample(self, n_samples=1):
        """(X, labels): n_samples draws grouped by component, as scikit-learn returns them."""
        check_is_fitted(self)
        if not isinstance(n_samples, (int, np.integer)) or n_samples < 1:
            raise ValueError(f"Invalid value for 'n_samples': {n_samples!r}. The sampling requires at least "
                             "one sample.")
        X, labels = self._mixture.sample(int(n_samples), _seed(self.random_state))
        return X, np.asarray(labels, dtype=np.int64)

    @property
    def mixture(self):
        """The fitted C++ mixture (phm.gmm.Mixture)."""
        check_is_fitted(self)
        return self._mixture

    def _n_parameters(self):
        return self._mixture.n_parameters
