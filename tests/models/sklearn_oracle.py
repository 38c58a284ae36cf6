#!/usr/bin/python3
"""Test oracle: fits scikit-learn's RandomForestRegressor or GaussianProcessRegressor on a
CSV and prints, as JSON, what the C++ models are checked against.

  sklearn_oracle.py forest TRAIN TEST INPUTS OUTPUTS CONFIG_JSON
  sklearn_oracle.py gp     TRAIN TEST INPUTS OUTPUTS CONFIG_JSON
  sklearn_oracle.py gp_fits JOBS_JSON

INPUTS and OUTPUTS are comma-separated column names; CONFIG_JSON holds the settings
(see forest() and gp() below). A forest config with "seeds": [...] instead of "seed" fits
one forest per seed (one start-up of scikit-learn) and prints {"runs": [...]}. gp_fits
fits one GP per job ({"train", "inputs", "outputs", "config"} each, in one start-up) and
prints {"fits": [{"log_marginal_likelihood", "theta", "kernel", "converged"}, ...]}."""
import csv
import json
import sys

import numpy as np


def read_columns(path, names):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header = rows[0]
    index = [header.index(n) for n in names]
    return np.array([[float(r[i]) for i in index] for r in rows[1:] if r], dtype=np.float64)


def forest(x_train, y_train, x_test, y_test, config):
    from sklearn.ensemble import RandomForestRegressor
    from sklearn.metrics import r2_score

    model = RandomForestRegressor(
        n_estimators=config["trees"],
        max_depth=config["max_depth"] or None,
        min_samples_split=config["min_samples_split"],
        min_samples_leaf=config["min_samples_leaf"],
        random_state=config["seed"],
        n_jobs=1,
    )
    model.fit(x_train, y_train if y_train.shape[1] > 1 else y_train[:, 0])
    prediction = model.predict(x_test).reshape(len(x_test), -1)
    return {"r2": r2_score(y_test, prediction), "prediction": prediction.tolist()}


def gp_kernel(config, dimensions):
    from sklearn.gaussian_process.kernels import ConstantKernel, Matern, WhiteKernel

    def bounds(name):
        b = config[name + "_bounds"]
        return "fixed" if b == "fixed" else tuple(b)

    scales = config["length_scales"]
    if config["anisotropic"] and len(scales) == 1:
        scales = scales * dimensions
    kernel = Matern(
        length_scale=np.array(scales) if config["anisotropic"] else scales[0],
        length_scale_bounds=bounds("length_scale"),
        nu=config["nu"],
    )
    if config["signal_variance"]:
        kernel = ConstantKernel(config["signal_variance_value"], bounds("signal_variance")) * kernel
    if config["white_noise"]:
        kernel = kernel + WhiteKernel(config["noise_level"], bounds("noise_level"))
    return kernel


def gp(x_train, y_train, x_test, y_test, config):
    from scipy.linalg import solve_triangular
    from sklearn.gaussian_process import GaussianProcessRegressor
    from sklearn.preprocessing import StandardScaler

    if config["normalize_inputs"]:
        scaler = StandardScaler().fit(x_train)
        x_train, x_test = scaler.transform(x_train), scaler.transform(x_test)
    model = GaussianProcessRegressor(
        kernel=gp_kernel(config, x_train.shape[1]),
        alpha=config["alpha"],
        optimizer="fmin_l_bfgs_b" if config["optimize"] else None,
        n_restarts_optimizer=config["restarts"],
        normalize_y=config["normalize_outputs"],
        random_state=config["seed"],
    )
    model.fit(x_train, y_train)
    mean, std = model.predict(x_test, return_std=True)
    # The noise-free (latent) std: the same posterior without the WhiteKernel's diagonal.
    k_trans = model.kernel_(x_test, model.X_train_)
    v = solve_triangular(model.L_, k_trans.T, lower=True)
    latent_kernel = model.kernel_.k1 if config["white_noise"] else model.kernel_
    latent_var = np.clip(latent_kernel.diag(x_test) - np.einsum("ij,ij->j", v, v), 0, None)
    latent_std = np.sqrt(np.outer(latent_var, model._y_train_std ** 2))
    evaluations = []
    for theta in config.get("evaluate_theta", []):
        value, gradient = model.log_marginal_likelihood(np.array(theta), eval_gradient=True)
        evaluations.append({"value": value, "gradient": gradient.tolist()})
    return {
        "mean": mean.reshape(len(x_test), -1).tolist(),
        "std": std.reshape(len(x_test), -1).tolist(),
        "latent_std": latent_std.reshape(len(x_test), -1).tolist(),
        "theta": model.kernel_.theta.tolist(),
        "log_marginal_likelihood": model.log_marginal_likelihood_value_,
        "evaluations": evaluations,
        "kernel": repr(model.kernel_),
    }


def gp_fit_only(job):
    """The fitted likelihood of one job, and whether every optimiser run converged
    (scikit-learn warns with a ConvergenceWarning otherwise)."""
    import warnings

    from sklearn.exceptions import ConvergenceWarning
    from sklearn.gaussian_process import GaussianProcessRegressor
    from sklearn.preprocessing import StandardScaler

    config = job["config"]
    x, y = read_columns(job["train"], job["inputs"]), read_columns(job["train"], job["outputs"])
    if config["normalize_inputs"]:
        x = StandardScaler().fit_transform(x)
    model = GaussianProcessRegressor(
        kernel=gp_kernel(config, x.shape[1]),
        alpha=config["alpha"],
        n_restarts_optimizer=config["restarts"],
        normalize_y=config["normalize_outputs"],
        random_state=config["seed"],
    )
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        model.fit(x, y)
    failed = [w for w in caught if issubclass(w.category, ConvergenceWarning) and "lbfgs" in str(w.message)]
    return {
        "log_marginal_likelihood": model.log_marginal_likelihood_value_,
        "theta": model.kernel_.theta.tolist(),
        "kernel": repr(model.kernel_),
        "converged": not failed,
    }


def main():
    if sys.argv[1] == "gp_fits":
        json.dump({"fits": [gp_fit_only(job) for job in json.loads(sys.argv[2])]}, sys.stdout)
        return
    mode, train, test, inputs, outputs, config = sys.argv[1:7]
    inputs, outputs = inputs.split(","), outputs.split(",")
    x_train, y_train = read_columns(train, inputs), read_columns(train, outputs)
    x_test, y_test = read_columns(test, inputs), read_columns(test, outputs)
    config = json.loads(config)
    if mode == "forest" and "seeds" in config:
        result = {"runs": [forest(x_train, y_train, x_test, y_test, dict(config, seed=s)) for s in config["seeds"]]}
    else:
        result = {"forest": forest, "gp": gp}[mode](x_train, y_train, x_test, y_test, config)
    json.dump(result, sys.stdout)


if __name__ == "__main__":
    main()
