#!/usr/bin/env python3
"""Helpers of scripts/predict-real.sh.

predict-real-table.py label EXTRACTED_CSV OUT_CSV THROWS_CSV
    Copies a dataset (and its _points.csv) adding spin_true from the launcher label of
    THROWS_CSV (the flight whose time range holds the throw's first point).
predict-real-table.py table OUT Y_HP
    Prints the Markdown report from OUT/<rate>/dataset.csv and predictions.csv: mean |error|
    of z_hp, T_h, x_hp per predictor and spin class, next to a trivial baseline (the mean
    label of the class's OTHER throws: leave-one-out).
"""
import csv
import statistics
import sys

SIGN = {"top": "1", "back": "-1", "none": "0"}
NAME = {"1": "top", "-1": "back", "0": "none"}


def launcher_label(throws, t1):
    for t in throws:
        if float(t["t_first_ms"]) - 1 <= t1 <= float(t["t_last_ms"]) + 1:
            return t
    return None


def label_cmd(src, dst, throws_csv):
    throws = list(csv.DictReader(open(throws_csv)))
    rows = list(csv.DictReader(open(src)))
    fields = list(rows[0].keys()) + ["spin_true"]
    counts = {}
    for r in rows:
        t = launcher_label(throws, float(r["t1_ms"]))
        r["spin_true"] = SIGN[t["spin"]] if t else ""
        key = f"{r['spin']} (launcher {t['spin'] if t else '?'})"
        counts[key] = counts.get(key, 0) + 1
    with open(dst, "w", newline="") as out:
        w = csv.DictWriter(out, fieldnames=fields, lineterminator="\n")
        w.writeheader()
        w.writerows(rows)
    with open(src[:-4] + "_points.csv") as pin, open(dst[:-4] + "_points.csv", "w") as pout:
        pout.write(pin.read())
    print("throws reaching the plane by class (launcher setting): " +
          ", ".join(f"{k} {n}" for k, n in sorted(counts.items())))


def table_cmd(out_dir, y_hp):
    preds = [("baseline", "baseline (LOO mean)"), ("paper", "paper Eq. 9-12 verbatim"),
             ("physics_iso", "physics, isotropic spin prior"), ("physics", "physics"),
             ("refined_iso", "refined, isotropic"), ("refined", "refined (100 ms)")]
    qty = [("z_hp", "z_hit", "z_hp_", "cm"), ("T_h", "t_hit_ms", "t_h_ms_", "ms"), ("x_hp", "x_hit", "x_hp_", "cm")]
    print("# Hitting-plane prediction on the real MPI launcher flights\n")
    print(f"Made by `scripts/predict-real.sh out/predict-real {y_hp}`: extract-dataset --positions "
          f"data/real/mpi-launcher/positions.csv (or its every-3rd-sample 60 Hz copy) --y-hp {y_hp}, then "
          "evaluate-dataset with configs/paper-regressors.yml carrying this plane and the physics constants of "
          "fit-physics on the same flights (k_D, k_M, e, mu: 4 global numbers from 87 flights) and the "
          "physics estimator's spin prior from the launcher's measured spin-axis scatter (0.03 /s along the flight "
          "and vertical; `isotropic`: 0.5 /s on every component, the fit-regressors default). Labels: the "
          "measured crossings (extract-dataset). Spin class: extract-dataset's classifier; `launcher`: the "
          "launcher setting of those throws. `baseline`: the mean label of the class's other throws "
          "(leave-one-out). The trained predictors (paper refit, hybrid) are not in the table: fit-regressors "
          "needs >= 8 throws of both top and back reaching the plane, and the recordings end at or just after "
          "the bounce (at most 5 backspin throws reach any post-bounce plane). Per-rate reports: 60/, 180/.\n")
    for rate in ("60", "180"):
        d = f"{out_dir}/{rate}"
        ds = {r["throw"]: r for r in csv.DictReader(open(f"{d}/dataset.csv"))}
        pr = {r["throw"]: r for r in csv.DictReader(open(f"{d}/predictions.csv"))}
        for r in csv.DictReader(open(f"{d}/predictions_iso.csv")):
            for k, v in r.items():
                if k.endswith("_physics") or k.endswith("_refined"):
                    pr[r["throw"]][k + "_iso"] = v
        print(f"## {rate} Hz\n")
        for line in open(f"{d}/extract.txt").read().strip().splitlines():
            print(f"- {line}")
        print()
        print("| spin | launcher | n | quantity | " + " | ".join(n for _, n in preds) + " |")
        print("|---" * (4 + len(preds)) + "|")
        for cls in ("top", "back", "none"):
            ids = [i for i, r in ds.items() if r["spin"] == cls]
            if not ids:
                continue
            c = {}
            for i in ids:
                lab = NAME.get(ds[i].get("spin_true", ""), "?")
                c[lab] = c.get(lab, 0) + 1
            launch = ", ".join(f"{k} {n}" for k, n in sorted(c.items()))
            for q, lab, col, unit in qty:
                cells = []
                for p, _ in preds:
                    e = []
                    for i in ids:
                        truth = float(ds[i][lab])
                        if p == "baseline":
                            others = [float(ds[j][lab]) for j in ids if j != i]
                            if not others:
                                continue
                            v = statistics.mean(others)
                        else:
                            key = col + p[:-4] + "_iso" if p.endswith("_iso") else col + p
                            s = pr[i].get(key, "")
                            if s == "":
                                continue
                            v = float(s)
                        e.append(abs(v - truth))
                    cells.append(f"{statistics.mean(e):.2f}" if e else "—")
                print(f"| {cls} | {launch} | {len(ids)} | {q} {unit} | " + " | ".join(cells) + " |")
        print()


if __name__ == "__main__":
    if len(sys.argv) == 5 and sys.argv[1] == "label":
        label_cmd(*sys.argv[2:5])
    elif len(sys.argv) == 4 and sys.argv[1] == "table":
        table_cmd(*sys.argv[2:4])
    else:
        sys.exit(__doc__)
