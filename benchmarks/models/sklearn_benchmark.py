#!/usr/bin/python3
"""scikit-learn's side of the learned-model benchmarks, on the CSV files that
decant_models_benchmark --write-data wrote, and the comparison table.

  sklearn_benchmark.py DATA_DIR OURS.json   (OURS.json: google-benchmark JSON output)

Prints a Markdown table of both times and their ratio (scikit-learn / decant). The forest
runs with n_jobs=2 (this machine's cores); for one-sample prediction the faster of
n_jobs=2 and n_jobs=1 is reported. scikit-learn's GP runs on the system BLAS."""
import json
import statistics
import sys
import time

import numpy as np
from sklearn.ensemble import RandomForestRegressor
from sklearn.gaussian_process import GaussianProcessRegressor
from sklearn.gaussian_process.kernels import ConstantKernel, Matern, WhiteKernel
from sklearn.preprocessing import StandardScaler


def load(path):
    return np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)


def best_time(run, repeats):
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        run()
        times.append(time.perf_counter() - start)
    return min(times)


def per_call(run, calls):
    start = time.perf_counter()
    for i in range(calls):
        run(i)
    return (time.perf_counter() - start) / calls


def paper_gp():
    kernel = ConstantKernel(1.0) * Matern(length_scale=1.0, nu=2.5) + WhiteKernel(1.0)
    return GaussianProcessRegressor(kernel, normalize_y=True)


def main():
    data_dir, ours_path = sys.argv[1:3]
    forest_data, gp_data = load(f"{data_dir}/forest_train.csv"), load(f"{data_dir}/gp_train.csv")
    queries = load(f"{data_dir}/queries.csv")
    x_forest, y_forest = forest_data[:, :8], forest_data[:, 8:]
    seconds = {}

    forest = RandomForestRegressor(n_estimators=100, max_depth=20, n_jobs=2, random_state=0)
    seconds["forest_fit"] = best_time(lambda: forest.fit(x_forest, y_forest), 3)
    one_sample = []
    for jobs in (2, 1):
        forest.set_params(n_jobs=jobs)
        one_sample.append(per_call(lambda i: forest.predict(queries[i : i + 1]), 200))
    seconds["forest_predict_one"] = min(one_sample)
    forest.set_params(n_jobs=2)
    seconds["forest_predict_10k"] = best_time(lambda: forest.predict(queries), 3)

    scaler = StandardScaler()
    for n in (500, 2000):
        x = scaler.fit_transform(gp_data[:n, :8])
        gp = paper_gp()
        seconds[f"gp_fit/{n}"] = best_time(lambda: gp.fit(x, gp_data[:n, 8]), 1)
        if n == 500:
            gp_500, x_queries = gp, scaler.transform(queries)
    seconds["gp_predict_one/500"] = per_call(lambda i: gp_500.predict(x_queries[i : i + 1], return_std=True), 200)
    seconds["gp_predict_10k/500"] = best_time(lambda: gp_500.predict(x_queries, return_std=True), 2)

    with open(ours_path) as f:
        ours = {}
        for b in json.load(f)["benchmarks"]:
            name = b["name"].replace("/iterations:5", "").replace("/iterations:3", "").replace("/iterations:1", "")
            scale = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}[b["time_unit"]]
            ours[name] = b["real_time"] * scale

    def shown(s):
        return f"{s * 1e6:.1f} µs" if s < 1e-3 else f"{s * 1e3:.1f} ms" if s < 1 else f"{s:.2f} s"

    print("| benchmark | decant | scikit-learn | scikit-learn / decant |")
    print("|---|---:|---:|---:|")
    for name, theirs in seconds.items():
        mine = ours.get(name)
        if mine is None:
            continue
        print(f"| {name} | {shown(mine)} | {shown(theirs)} | {theirs / mine:.1f}x |")


if __name__ == "__main__":
    main()
