#!/usr/bin/env python3
"""Measured labels and spin classes of a simulated dataset against the simulator's truth.

usage: label-errors.py SIM_DIR DATASET_CSV [OUT_MD]

extract-dataset labels every throw from its measured post-bounce points (docs/dataset.md);
the simulator knows the exact plane crossing (SIM_DIR/truth.csv). Each dataset throw is
matched to the truth throw whose frames contain its first frame (as predict-truth-labels.py
does); the report gives, per spin class, the mean and max |error| of x_hit, z_hit (cm) and
t_hit (ms, t_hit_ms + t11_ms against t_hit_abs_ms), the signed mean z error (a calibrated world
frame's offset shows there), the spin classes against the truth, and the truth throws no
dataset row was found for. Writes Markdown to OUT_MD (default: stdout).
"""
import csv
import os
import statistics
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from sim_truth import load_truth, truth_throw  # noqa: E402


def main():
    if len(sys.argv) not in (3, 4):
        sys.exit(__doc__)
    sim, ds_path = sys.argv[1:3]
    truth = load_truth(sim)
    rows = list(csv.DictReader(open(ds_path)))
    found, errors, confusion = set(), {}, {}
    for r in rows:
        t = truth_throw(truth, r, ds_path)
        found.add(t["throw"])
        key = (t["spin"], r["spin"])
        confusion[key] = confusion.get(key, 0) + 1
        e = (float(r["x_hit"]) - float(t["x_hit"]), float(r["z_hit"]) - float(t["z_hit"]),
             float(r["t_hit_ms"]) + float(r["t11_ms"]) - float(t["t_hit_abs_ms"]))
        errors.setdefault(t["spin"], []).append(e)
    out = [f"# Dataset labels against the simulator's truth", "",
           f"`{ds_path}` ({len(rows)} throws) against `{sim}/truth.csv` ({len(truth)} throws; "
           f"{len(truth) - len(found)} without a dataset row). Errors: measured label - exact crossing.", "",
           "| spin (truth) | n | x mean / max |err| cm | z mean / max |err| cm | z signed mean cm | t mean / max |err| ms |",
           "|---|---|---|---|---|---|"]
    for spin in sorted(errors):
        es = errors[spin]
        col = lambda k: [abs(e[k]) for e in es]
        out.append(f"| {spin} | {len(es)} | {statistics.mean(col(0)):.3f} / {max(col(0)):.3f} | "
                   f"{statistics.mean(col(1)):.3f} / {max(col(1)):.3f} | {statistics.mean(e[1] for e in es):+.3f} | "
                   f"{statistics.mean(col(2)):.3f} / {max(col(2)):.3f} |")
    allx = [e for es in errors.values() for e in es]
    if allx:
        out.append(f"| all | {len(allx)} | {statistics.mean(abs(e[0]) for e in allx):.3f} / {max(abs(e[0]) for e in allx):.3f} | "
                   f"{statistics.mean(abs(e[1]) for e in allx):.3f} / {max(abs(e[1]) for e in allx):.3f} | "
                   f"{statistics.mean(e[1] for e in allx):+.3f} | "
                   f"{statistics.mean(abs(e[2]) for e in allx):.3f} / {max(abs(e[2]) for e in allx):.3f} |")
    classes = ("top", "back", "none")
    out += ["", "Spin class (rows: truth, columns: extract-dataset):", "",
            "| truth | " + " | ".join(classes) + " |", "|---" * (len(classes) + 1) + "|"]
    for a in classes:
        if any(k[0] == a for k in confusion):
            out.append(f"| {a} | " + " | ".join(str(confusion.get((a, b), 0)) for b in classes) + " |")
    text = "\n".join(out) + "\n"
    if len(sys.argv) == 4:
        open(sys.argv[3], "w").write(text)
    else:
        sys.stdout.write(text)


if __name__ == "__main__":
    main()
