"""Decant's random forest and Gaussian process with a scikit-learn-like interface.

Both are the C++ models of `decant ml` and of the experiment (models/README.md), fitted on
numpy arrays: ``fit(X, y)`` returns the model, ``predict(X)`` the predictions (for the GP
optionally with ``return_std``), ``score`` the R^2. ``save(path)`` writes the model file
`decant ml fit` writes (columns named x0, x1, ... and y0, ... unless given), so
``decant ml predict --model path`` predicts with it, and ``load(path)`` reads one written by
either. Defaults are the paper's where it sets them (100 trees of depth at most 20; Matern
nu = 2.5 with white noise), scikit-learn's otherwise.
"""
import warnings

import numpy as np

from . import _decant

__all__ = ["RandomForest", "GaussianProcess", "ConvergenceWarning", "load"]


class ConvergenceWarning(UserWarning):
    """The GP's hyperparameter optimiser stopped without converging (as scikit-learn's
    sklearn.exceptions.ConvergenceWarning); the model file records it too."""


def _matrix(values, name):
    array = np.asarray(values, dtype=np.float64)
    if array.ndim == 1:
        array = array.reshape(-1, 1)
    if array.ndim != 2:
        raise _decant.InputError(f"{name}: expected a 2-D array (samples x features), got {array.ndim} dimensions")
    return np.ascontiguousarray(array)


class _Model:
    """What both models share: the fitted C++ model, parameters, prediction shape, files."""

    def __init__(self, **params):
        self._params = params
        self._model = None
        self._one_output = False

    def get_params(self, deep=True):
        return dict(self._params)

    def set_params(self, **params):
        unknown = set(params) - set(self._params)
        if unknown:
            raise _decant.InputError(f"{type(self).__name__}: unknown parameters {sorted(unknown)}")
        self._params.update(params)
        return self

    def __getattr__(self, name):
        params = self.__dict__.get("_params", {})
        if name in params:
            return params[name]
        raise AttributeError(name)

    def __repr__(self):
        args = ", ".join(f"{k}={v!r}" for k, v in self._params.items())
        return f"{type(self).__name__}({args})"

    def _columns(self, x, y, input_names, output_names):
        inputs = list(input_names) if input_names is not None else [f"x{k}" for k in range(x.shape[1])]
        outputs = list(output_names) if output_names is not None else [f"y{k}" for k in range(y.shape[1])]
        return inputs, outputs

    def _fitted(self):
        if self._model is None:
            raise _decant.InputError(f"{type(self).__name__} is not fitted yet: call fit(X, y) or load(path)")
        return self._model

    def _shape(self, values):
        return values[:, 0] if self._one_output else values

    @property
    def n_features_in_(self):
        return len(self._fitted().inputs)

    @property
    def n_outputs_(self):
        return len(self._fitted().outputs)

    @property
    def feature_names_in_(self):
        return list(self._fitted().inputs)

    def score(self, X, y):
        """R^2 of the predictions, averaged over the outputs (as scikit-learn's)."""
        truth = _matrix(y, "y")
        prediction = _matrix(self.predict(X), "prediction")
        residual = ((truth - prediction) ** 2).sum(axis=0)
        spread = ((truth - truth.mean(axis=0)) ** 2).sum(axis=0)
        return float(np.mean(np.where(spread > 0, 1 - residual / np.where(spread > 0, spread, 1), 0.0)))

    def describe(self):
        """What `decant ml info` prints about the fitted model."""
        return self._fitted().describe()

    def save(self, path):
        """Writes the model file of `decant ml fit` (atomically)."""
        self._fitted().save(str(path))

    @classmethod
    def load(cls, path):
        """Reads a model file written by save() or `decant ml fit`."""
        model = _decant._ColumnModel.load(str(path))
        if model.is_gaussian_process != (cls is GaussianProcess) and cls is not _Model:
            kind = "a Gaussian process" if model.is_gaussian_process else "a random forest"
            raise _decant.InputError(f"{path}: holds {kind}, not a {cls.__name__}")
        out = (GaussianProcess if model.is_gaussian_process else RandomForest)()
        out._model = model
        out._one_output = len(model.outputs) == 1
        return out


class RandomForest(_Model):
    """A multi-output random-forest regressor with scikit-learn's semantics (bootstrap,
    every feature tried at each split, mid-point thresholds, MSE impurity). max_depth=None
    grows trees without a depth limit; random_state seeds the bootstrap."""

    def __init__(self, n_estimators=100, max_depth=20, min_samples_split=2, min_samples_leaf=1, bootstrap=True,
                 random_state=0):
        super().__init__(n_estimators=n_estimators, max_depth=max_depth, min_samples_split=min_samples_split,
                         min_samples_leaf=min_samples_leaf, bootstrap=bootstrap, random_state=random_state)

    def fit(self, X, y, input_names=None, output_names=None):
        x, targets = _matrix(X, "X"), _matrix(y, "y")
        self._one_output = np.ndim(y) == 1
        inputs, outputs = self._columns(x, targets, input_names, output_names)
        p = self._params
        self._model = _decant._ColumnModel.fit_random_forest(
            x, targets, inputs, outputs, trees=int(p["n_estimators"]),
            max_depth=0 if p["max_depth"] is None else int(p["max_depth"]),
            min_samples_split=int(p["min_samples_split"]), min_samples_leaf=int(p["min_samples_leaf"]),
            bootstrap=bool(p["bootstrap"]), seed=int(p["random_state"] or 0))
        return self

    def predict(self, X):
        return self._shape(self._fitted().predict(_matrix(X, "X")))


class GaussianProcess(_Model):
    """Gaussian-process regression with scikit-learn's GaussianProcessRegressor semantics:
    kernel signal_variance * Matern(length_scale, nu) + WhiteKernel(noise_level), where
    signal_variance=None or noise_level=None drop that term and the values given are where
    the optimiser starts (length_scale: a number, or one per input when anisotropic);
    bounds are (lower, upper) or "fixed". The hyperparameters
    maximise the log marginal likelihood (L-BFGS-B, n_restarts_optimizer extra random
    starts seeded by random_state) unless optimize=False; fit() warns with a
    ConvergenceWarning when the optimiser stopped without converging. Inputs and outputs
    are standardised unless normalize_X / normalize_y are False."""

    def __init__(self, nu=2.5, anisotropic=False, signal_variance=1.0, length_scale=1.0, noise_level=1.0,
                 signal_variance_bounds=(1e-5, 1e5), length_scale_bounds=(1e-5, 1e5), noise_level_bounds=(1e-5, 1e5),
                 alpha=1e-10, normalize_X=True, normalize_y=True, optimize=True, n_restarts_optimizer=0,
                 random_state=0):
        super().__init__(nu=nu, anisotropic=anisotropic, signal_variance=signal_variance, length_scale=length_scale,
                         noise_level=noise_level, signal_variance_bounds=signal_variance_bounds,
                         length_scale_bounds=length_scale_bounds, noise_level_bounds=noise_level_bounds, alpha=alpha,
                         normalize_X=normalize_X, normalize_y=normalize_y, optimize=optimize,
                         n_restarts_optimizer=n_restarts_optimizer, random_state=random_state)

    def fit(self, X, y, input_names=None, output_names=None):
        x, targets = _matrix(X, "X"), _matrix(y, "y")
        self._one_output = np.ndim(y) == 1
        inputs, outputs = self._columns(x, targets, input_names, output_names)
        p = self._params
        self._model = _decant._ColumnModel.fit_gaussian_process(
            x, targets, inputs, outputs, nu=float(p["nu"]), anisotropic=bool(p["anisotropic"]),
            signal_variance=p["signal_variance"], length_scale=_length_scale(p["length_scale"]),
            noise_level=p["noise_level"], signal_variance_bounds=p["signal_variance_bounds"],
            length_scale_bounds=p["length_scale_bounds"], noise_level_bounds=p["noise_level_bounds"],
            alpha=float(p["alpha"]), normalize_inputs=bool(p["normalize_X"]), normalize_outputs=bool(p["normalize_y"]),
            optimize=bool(p["optimize"]), restarts=int(p["n_restarts_optimizer"]), seed=int(p["random_state"] or 0))
        warning = self._model.kernel["optimizer_warning"]
        if warning:
            warnings.warn(warning, ConvergenceWarning, stacklevel=2)
        return self

    def predict(self, X, return_std=False, std="with-noise"):
        """The posterior mean; with return_std also the standard deviation: of an
        observation (std="with-noise", scikit-learn's return_std) or of the noise-free
        function (std="latent", what the planner's deviation estimators use)."""
        if std not in ("with-noise", "latent"):
            raise _decant.InputError(f"std must be 'with-noise' or 'latent', not {std!r}")
        model = self._fitted()
        values = model.predict(_matrix(X, "X"), latent=std == "latent")
        k = len(model.outputs)
        mean = self._shape(values[:, :k])
        return (mean, self._shape(values[:, k:])) if return_std else mean

    @property
    def kernel_(self):
        """The fitted kernel: its description (scikit-learn's repr) and hyperparameters."""
        return self._fitted().kernel

    @property
    def log_marginal_likelihood_value_(self):
        return self._fitted().kernel["log_marginal_likelihood"]


def _length_scale(value):
    """A number, or one per input (a list or 1-D array) for an anisotropic kernel."""
    try:
        scales = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError):
        raise _decant.InputError(f"length_scale: expected a number or one number per input, got {value!r}") from None
    if scales.ndim == 0:
        return float(scales)
    if scales.ndim != 1:
        raise _decant.InputError(f"length_scale: expected a number or a 1-D sequence, got {scales.ndim} dimensions")
    return [float(v) for v in scales]


def load(path):
    """A RandomForest or GaussianProcess from a model file (save() or `decant ml fit`)."""
    return _Model.load(path)
