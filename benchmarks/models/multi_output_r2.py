#!/usr/bin/python3
"""Each output's test-set R² of decant's forest and of scikit-learn's RandomForestRegressor,
both fitted on two outputs at once, over several seeds.

  benchmarks/models/multi_output_r2.py BUILD_DIR [--seeds N] [-- extra 'decant ml fit' flags]

The data are those of the multi-output test in tests/models/random_forest_test.cpp, drawn
with numpy: 10 inputs uniform in [0, 1], Friedman #1 on inputs 0-4 (noise sd 1) and
sin(2 pi x5) + 0.5 x6 (noise sd 0.1); 2000 training and 1000 test rows; 100 trees, depth
20 on both sides. Example: compare the index order with
  benchmarks/models/multi_output_r2.py build -- --features-in-order"""
import argparse
import os
import subprocess
import sys
import tempfile

import numpy as np
from sklearn.ensemble import RandomForestRegressor
from sklearn.metrics import r2_score


def data(seed, rows):
    rng = np.random.RandomState(seed)
    x = rng.uniform(size=(rows, 10))
    friedman = (10 * np.sin(np.pi * x[:, 0] * x[:, 1]) + 20 * (x[:, 2] - 0.5) ** 2 + 10 * x[:, 3] + 5 * x[:, 4]
                + rng.normal(size=rows))
    small = np.sin(2 * np.pi * x[:, 5]) + 0.5 * x[:, 6] + 0.1 * rng.normal(size=rows)
    return x, np.c_[friedman, small]


def write_csv(path, x, y):
    names = [f"x{i}" for i in range(x.shape[1])] + ["friedman1", "small"][: y.shape[1]]
    np.savetxt(path, np.c_[x, y], delimiter=",", header=",".join(names), comments="", fmt="%.17g")


def main():
    argv = sys.argv[1:]
    extra = argv[argv.index("--") + 1:] if "--" in argv else []
    argv = argv[: argv.index("--")] if "--" in argv else argv
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("build")
    parser.add_argument("--seeds", type=int, default=10)
    parser.add_argument("--data-seed", type=int, default=7)
    args = parser.parse_args(argv)
    decant = os.path.join(args.build, "bin", "decant")
    x, y = data(args.data_seed, 3000)
    inputs = ",".join(f"x{i}" for i in range(10))
    results = []
    with tempfile.TemporaryDirectory() as tmp:
        train, test, model, pred = (os.path.join(tmp, n) for n in ("train.csv", "test.csv", "m.model", "p.csv"))
        write_csv(train, x[:2000], y[:2000])
        write_csv(test, x[2000:], y[2000:])
        for seed in range(args.seeds):
            theirs = RandomForestRegressor(100, max_depth=20, random_state=seed, n_jobs=1).fit(x[:2000], y[:2000])
            subprocess.run([decant, "ml", "fit", "--kind", "random-forest", "--data", train, "--inputs", inputs,
                            "--outputs", "friedman1,small", "--trees", "100", "--max-depth", "20", "--seed", str(seed),
                            "--out", model] + extra, check=True, capture_output=True)
            subprocess.run([decant, "ml", "predict", "--model", model, "--data", test, "--out", pred], check=True,
                           capture_output=True)
            ours = np.loadtxt(pred, delimiter=",", skiprows=1)
            sk = theirs.predict(x[2000:])
            row = [r2_score(y[2000:, k], f[:, k]) for f in (ours, sk) for k in range(2)]
            results.append(row)
            print(f"seed {seed}: decant {row[0]:.4f} {row[1]:.4f}  scikit-learn {row[2]:.4f} {row[3]:.4f}", flush=True)
    r = np.array(results)
    difference = r[:, :2] - r[:, 2:]
    print(f"mean over {args.seeds} seeds: decant friedman1 {r[:, 0].mean():.4f} small {r[:, 1].mean():.4f}; "
          f"scikit-learn {r[:, 2].mean():.4f} {r[:, 3].mean():.4f}")
    print(f"decant - scikit-learn: friedman1 {difference[:, 0].mean():+.4f} (sd {difference[:, 0].std(ddof=1):.4f}), "
          f"small {difference[:, 1].mean():+.4f} (sd {difference[:, 1].std(ddof=1):.4f})")


if __name__ == "__main__":
    main()
