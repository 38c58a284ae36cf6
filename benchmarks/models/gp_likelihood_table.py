#!/usr/bin/python3
"""Fitted log marginal likelihoods of Decant's GP and scikit-learn's on the same data,
kernel, bounds and start (no restarts), as models/README.md's comparison table.

  /usr/bin/python3 benchmarks/models/gp_likelihood_table.py BUILD_DIR

Data: issue 28's y = sin(3 x0) + x1^2 - 0.5 x2 x3 + 0.05 eps, 5 inputs uniform in
[-1, 1], 300 rows, numpy's default_rng(seed) for seeds 0-4; the kernel
C * Matern(nu) + WhiteKernel with every value 1 and bounds [1e-5, 1e5], standardised
inputs (StandardScaler, both sides) and outputs (normalize_y)."""
import sys
import warnings

import numpy as np

sys.path.insert(0, sys.argv[1] + "/python")
import decant.models  # noqa: E402
from sklearn.exceptions import ConvergenceWarning  # noqa: E402
from sklearn.gaussian_process import GaussianProcessRegressor  # noqa: E402
from sklearn.gaussian_process.kernels import ConstantKernel, Matern, WhiteKernel  # noqa: E402
from sklearn.preprocessing import StandardScaler  # noqa: E402


def data(seed):
    rng = np.random.default_rng(seed)
    x = rng.uniform(-1, 1, (300, 5))
    y = np.sin(3 * x[:, 0]) + x[:, 1] ** 2 - 0.5 * x[:, 2] * x[:, 3] + 0.05 * rng.standard_normal(300)
    return x, y


def main():
    print("| kernel | seed | decant LML | scikit-learn LML | relative difference | decant optimiser | scikit-learn optimiser |")
    print("|---|---:|---:|---:|---:|---|---|")
    for nu, anisotropic in ((2.5, False), (2.5, True), (1.5, True)):
        for seed in range(5):
            x, y = data(seed)
            with warnings.catch_warnings(record=True) as caught:
                warnings.simplefilter("always")
                ours = decant.models.GaussianProcess(nu=nu, anisotropic=anisotropic).fit(x, y)
                scales = np.ones(5) if anisotropic else 1.0
                kernel = ConstantKernel() * Matern(scales, nu=nu) + WhiteKernel()
                theirs = GaussianProcessRegressor(kernel, normalize_y=True).fit(StandardScaler().fit_transform(x), y)
            sk_failed = any(issubclass(w.category, ConvergenceWarning) and "lbfgs" in str(w.message) for w in caught)
            a, b = ours.log_marginal_likelihood_value_, theirs.log_marginal_likelihood_value_
            report = ours.kernel_
            status = "converged" if report["optimizer_converged"] else "NOT converged"
            if "stalled" in report["optimizer_status"]:
                status += " (stalled)"
            name = f"{'anisotropic' if anisotropic else 'isotropic'} nu={nu}"
            print(f"| {name} | {seed} | {a:.6f} | {b:.6f} | {(a - b) / abs(b):+.1e} | {status} | "
                  f"{'not converged (warned)' if sk_failed else 'converged'} |", flush=True)


if __name__ == "__main__":
    main()
