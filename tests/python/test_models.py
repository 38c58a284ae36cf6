"""decant.models: the random forest and the Gaussian process from Python give the
predictions of `decant ml fit` + `decant ml predict` on the same data, and share its files."""
import warnings

import numpy as np
import pytest

import decant
from conftest import decant_command
from decant.models import ConvergenceWarning, GaussianProcess, RandomForest


def data(n, seed):
    rng = np.random.default_rng(seed)
    x = rng.uniform(-1, 1, size=(n, 3))
    y = np.column_stack([np.sin(2 * x[:, 0]) + x[:, 1] * x[:, 2], x[:, 0] ** 2 - x[:, 1]]) + 0.05 * rng.normal(size=(n, 2))
    return x, y


def write_csv(path, x, y=None):
    columns = [f"x{k}" for k in range(x.shape[1])] + ([f"y{k}" for k in range(y.shape[1])] if y is not None else [])
    values = x if y is None else np.column_stack([x, y])
    with open(path, "w") as f:
        f.write(",".join(columns) + "\n")
        for row in values:
            f.write(",".join(repr(float(v)) for v in row) + "\n")


def read_csv(path):
    return np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)


def cli_fit_predict(tmp_path, x, y, x_test, *options):
    write_csv(tmp_path / "train.csv", x, y)
    write_csv(tmp_path / "test.csv", x_test)
    decant_command("ml", "fit", "--data", tmp_path / "train.csv", "--inputs", "x0,x1,x2", "--outputs", "y0,y1",
                   "--out", tmp_path / "cli.model", *options, check=True)
    decant_command("ml", "predict", "--model", tmp_path / "cli.model", "--data", tmp_path / "test.csv", "--out",
                   tmp_path / "pred.csv", check=True)
    return read_csv(tmp_path / "pred.csv")


def test_random_forest_equals_the_command_line(tmp_path):
    x, y = data(300, 0)
    x_test, y_test = data(50, 1)
    cli = cli_fit_predict(tmp_path, x, y, x_test, "--kind", "random-forest", "--trees", 30, "--max-depth", 10,
                          "--min-samples-leaf", 2, "--seed", 7)
    forest = RandomForest(n_estimators=30, max_depth=10, min_samples_leaf=2, random_state=7).fit(x, y)
    assert np.array_equal(forest.predict(x_test), cli)
    assert forest.score(x_test, y_test) > 0.6
    assert forest.n_features_in_ == 3 and forest.n_outputs_ == 2
    # The command line's file in Python, and Python's file on the command line.
    assert np.array_equal(decant.models.load(tmp_path / "cli.model").predict(x_test), cli)
    forest.save(tmp_path / "py.model")
    decant_command("ml", "predict", "--model", tmp_path / "py.model", "--data", tmp_path / "test.csv", "--out",
                   tmp_path / "py.csv", check=True)
    assert np.array_equal(read_csv(tmp_path / "py.csv"), cli)


def test_one_output_predicts_a_vector_and_the_seed_matters():
    x, y = data(200, 2)
    a = RandomForest(n_estimators=10, random_state=1).fit(x, y[:, 0])
    assert a.predict(x[:5]).shape == (5,)
    b = RandomForest(n_estimators=10, random_state=2).fit(x, y[:, 0])
    assert not np.array_equal(a.predict(x), b.predict(x))
    assert np.array_equal(a.predict(x), RandomForest(n_estimators=10, random_state=1).fit(x, y[:, 0]).predict(x))


def test_gaussian_process_equals_the_command_line(tmp_path):
    x, y = data(60, 3)
    x_test, _ = data(20, 4)
    cli = cli_fit_predict(tmp_path, x, y, x_test, "--kind", "gaussian-process", "--nu", 1.5, "--restarts", 1,
                          "--seed", 5)
    gp = GaussianProcess(nu=1.5, n_restarts_optimizer=1, random_state=5).fit(x, y)
    mean, std = gp.predict(x_test, return_std=True)
    assert np.array_equal(np.column_stack([mean, std]), cli)
    latent = gp.predict(x_test, return_std=True, std="latent")[1]
    assert np.all(latent < std), "the latent sigma leaves out the white noise"
    kernel = gp.kernel_
    assert kernel["nu"] == 1.5 and kernel["noise_level"] > 0 and "Matern" in kernel["description"]
    assert gp.log_marginal_likelihood_value_ == kernel["log_marginal_likelihood"]


def test_bad_input_and_unfitted_models(tmp_path):
    with pytest.raises(decant.InputError, match="not fitted"):
        RandomForest().predict([[0.0]])
    with pytest.raises(decant.InputError, match="trees"):
        RandomForest(n_estimators=0).fit([[0.0], [1.0]], [0.0, 1.0])
    x, y = data(20, 5)
    forest = RandomForest(n_estimators=3).fit(x, y)
    with pytest.raises(decant.InputError, match="2 features, the model was fitted on 3"):
        forest.predict(x[:, :2])
    forest.save(tmp_path / "f.model")
    with pytest.raises(decant.InputError, match="holds a random forest"):
        GaussianProcess.load(tmp_path / "f.model")
    (tmp_path / "bad.model").write_bytes(b"not a model")
    with pytest.raises(decant.InputError):
        decant.models.load(tmp_path / "bad.model")
    assert RandomForest(max_depth=None).set_params(n_estimators=5).get_params()["n_estimators"] == 5


def test_length_scale_takes_a_number_or_one_per_input():
    x, y = data(40, 6)
    gp = GaussianProcess(anisotropic=True, length_scale=[0.5, 1.0, 2.0], optimize=False).fit(x, y[:, 0])
    assert gp.kernel_["length_scales"] == [0.5, 1.0, 2.0]
    gp = GaussianProcess(anisotropic=True, length_scale=np.array([0.5, 1.0, 2.0]), optimize=False).fit(x, y[:, 0])
    assert gp.kernel_["length_scales"] == [0.5, 1.0, 2.0]
    assert GaussianProcess(length_scale=0.7, optimize=False).fit(x, y[:, 0]).kernel_["length_scales"] == [0.7]
    with pytest.raises(decant.InputError, match="2 values for 3 inputs"):
        GaussianProcess(anisotropic=True, length_scale=[1.0, 2.0]).fit(x, y[:, 0])
    with pytest.raises(decant.InputError, match="need anisotropic=True"):
        GaussianProcess(length_scale=[1.0, 2.0, 3.0]).fit(x, y[:, 0])
    with pytest.raises(decant.InputError, match="positive"):
        GaussianProcess(anisotropic=True, length_scale=[1.0, -2.0, 3.0]).fit(x, y[:, 0])
    with pytest.raises(decant.InputError, match="length_scale"):
        GaussianProcess(length_scale="long").fit(x, y[:, 0])


def test_the_optimiser_says_whether_it_converged():
    # Duplicated inputs with different targets and no noise term: K is singular, jitter
    # makes the likelihood jump, and the optimiser stalls far from a stationary point.
    x, y = data(40, 7)
    x2, y2 = np.vstack([x, x]), np.concatenate([y[:, 0], y[:, 0] + np.where(np.arange(40) % 2, 0.3, -0.3)])
    with pytest.warns(ConvergenceWarning, match="did not converge"):
        stuck = GaussianProcess(noise_level=None, alpha=0.0).fit(x2, y2)
    assert stuck.kernel_["optimizer_converged"] is False
    assert stuck.kernel_["optimizer_projected_gradient"] > 0.1
    # A fit that converges is silent, and says so.
    with warnings.catch_warnings():
        warnings.simplefilter("error", ConvergenceWarning)
        fine = GaussianProcess(anisotropic=True).fit(x, y[:, 0])
    assert fine.kernel_["optimizer_converged"] is True
    assert fine.kernel_["optimizer_warning"] == ""
