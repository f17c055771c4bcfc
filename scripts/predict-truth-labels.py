#!/usr/bin/env python3
"""Replace a simulated dataset's measured labels by the simulator's exact crossing.

usage: predict-truth-labels.py SIM_DIR DATASET_CSV OUT_CSV

extract-dataset labels every throw from its measured post-bounce points (docs/dataset.md,
~0.02 cm / 0.05 cm / 0.18 ms from the truth). The issue's accuracy goals are against the
simulator's exact crossing, so this writes a copy of the dataset (and its _points.csv) whose
x_hit, z_hit, t_hit_ms come from SIM_DIR/truth.csv (t_hit_ms = t_hit_abs_ms - t11_ms) and
which carries spin_true (+1 top, -1 back, 0 none) and spin_rev_s for the evaluation report.
A throw is matched to the truth throw whose frames contain its first frame; unmatched rows
are an error.
"""
import csv
import os
import shutil
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from sim_truth import load_truth, truth_throw  # noqa: E402


def main():
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    sim, src, dst = sys.argv[1:]
    truth = load_truth(sim)
    rows = list(csv.DictReader(open(src)))
    fields = list(rows[0].keys()) if rows else []
    for extra in ("spin_true", "spin_rev_s"):
        if extra not in fields:
            fields.append(extra)
    sign = {"top": 1, "back": -1, "none": 0}
    for r in rows:
        t = truth_throw(truth, r, src)
        r["x_hit"] = t["x_hit"]
        r["z_hit"] = t["z_hit"]
        r["t_hit_ms"] = repr(float(t["t_hit_abs_ms"]) - float(r["t11_ms"]))
        r["spin_true"] = str(sign[t["spin"]])
        r["spin_rev_s"] = t["spin_rev_s"]
    with open(dst, "w", newline="") as out:
        w = csv.DictWriter(out, fieldnames=fields, lineterminator="\n")
        w.writeheader()
        w.writerows(rows)
    sp, dp = src[:-4] + "_points.csv", dst[:-4] + "_points.csv"
    shutil.copyfile(sp, dp)
    print(f"{dst}: {len(rows)} throws relabelled from {sim}/truth.csv")


if __name__ == "__main__":
    main()
