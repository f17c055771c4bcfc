#!/usr/bin/env python3
"""Gross misses of the point-11 predictors on a simulated dataset, against the simulator's truth.

usage: predict-outliers.py SIM_DIR DATASET_CSV PREDICTIONS_CSV [LIMIT_CM (default 10)]

Per spin class over every throw of the dataset: how many serves the simulator bounced within
15 cm of the robot's end line (y = 0), and for each predictor the throws whose z_hp misses
the exact crossing by more than LIMIT_CM, with their true bounce y. Prints Markdown. Used by
scripts/predict-evidence.sh (REPORT_DIR/outliers.md); docs/predict.md "Predictions assume the
serve bounces" quotes it.
"""
import csv
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from sim_truth import load_truth, truth_throw  # noqa: E402


def main():
    if len(sys.argv) not in (4, 5):
        sys.exit(__doc__)
    sim, ds_path, pred_path = sys.argv[1:4]
    limit = float(sys.argv[4]) if len(sys.argv) == 5 else 10.0
    truth = load_truth(sim)
    pred = {r["throw"]: r for r in csv.DictReader(open(pred_path))}
    rows = list(csv.DictReader(open(ds_path)))
    predictors = [c[5:] for c in next(iter(pred.values())).keys() if c.startswith("z_hp_")]
    print("| spin | throws | true bounce within 15 cm of the end line | predictor | misses > %g cm (throw: error cm, true bounce y cm) |" % limit)
    print("|---|---|---|---|---|")
    for spin in sorted({r["spin"] for r in rows}):
        mine = [r for r in rows if r["spin"] == spin]
        bounce_y = {r["throw"]: float(truth_throw(truth, r, ds_path)["bounce_y_cm"]) for r in mine}
        near = sum(1 for y in bounce_y.values() if y < 15.0)
        for q in predictors:
            misses = []
            for r in mine:
                z = pred.get(r["throw"], {}).get("z_hp_" + q, "")
                if z and abs(float(z) - float(r["z_hit"])) > limit:
                    misses.append(f"{r['throw']}: {float(z) - float(r['z_hit']):+.1f}, {bounce_y[r['throw']]:.1f}")
            print(f"| {spin} | {len(mine)} | {near} | {q} | {len(misses)}{': ' + '; '.join(misses) if misses else ''} |")


if __name__ == "__main__":
    main()
