#!/usr/bin/env python3
"""Decompose the point-11 x_hp error of a simulated dataset on the simulator's truth.

usage: predict-x-decomposition.py SIM_DIR DATASET_CSV PREDICTIONS_CSV [REGRESSORS_YML]

For every throw (test throws only when REGRESSORS_YML gives the split) it takes the TRUE
state at point 11 (SIM_DIR/truth_frames.csv) and the true launch spin (truth.csv; decay
0.5 %/s ignored) and propagates it with the simulator's model (drag + Magnus, RK4 0.25 ms,
Nakashima bounce; constants of configs/paper-scenario.yml) to the plane:
  exact       : everything true                     (checks this integrator: ~0 error)
  no gyro     : w_y (spin along the flight) set to 0 -> what an ideal predictor that cannot
                see spin along the flight misses (mostly the bounce's sideways kick)
  no gyro (heading): only the spin component along the launch's horizontal heading set to 0;
                the rest of w_y (w sin(azimuth) for a spin axis across the heading) follows
                from the heading, which the flight shows: the floor of a point-11 predictor
  no side     : w_z set to 0 as well -> the part of the lateral Magnus curve (observable)
How invisible the heading spin is before point 11: from the true state at point 1, the
first 11 frames with and without the spin along the heading; the largest position
difference per throw is printed (against ~1 mm of lateral measurement noise per point).
It compares with each predictor's x error in PREDICTIONS_CSV (x_hp_<p> - x_hit). The
rest (predictor error not explained by w_y) is measurement noise plus model/fit error.
Prints a Markdown table.
"""
import csv
import math
import os
import re
import statistics
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from sim_truth import load_truth, truth_throw  # noqa: E402

KD, KM, E, MU, R, G = 0.14, 0.002, 0.9, 0.25, 0.020, 9.81
DT = 0.25e-3


def acc(v, w):
    sp = math.sqrt(v[0] ** 2 + v[1] ** 2 + v[2] ** 2)
    c = (w[1] * v[2] - w[2] * v[1], w[2] * v[0] - w[0] * v[2], w[0] * v[1] - w[1] * v[0])
    return [-KD * sp * v[i] + KM * c[i] - (G if i == 2 else 0.0) for i in range(3)]


def rk4(p, v, w, dt):
    def f(pp, vv):
        return vv, acc(vv, w)
    k1p, k1v = f(p, v)
    k2p, k2v = f([p[i] + 0.5 * dt * k1p[i] for i in range(3)], [v[i] + 0.5 * dt * k1v[i] for i in range(3)])
    k3p, k3v = f([p[i] + 0.5 * dt * k2p[i] for i in range(3)], [v[i] + 0.5 * dt * k2v[i] for i in range(3)])
    k4p, k4v = f([p[i] + dt * k3p[i] for i in range(3)], [v[i] + dt * k3v[i] for i in range(3)])
    pn = [p[i] + dt / 6 * (k1p[i] + 2 * k2p[i] + 2 * k3p[i] + k4p[i]) for i in range(3)]
    vn = [v[i] + dt / 6 * (k1v[i] + 2 * k2v[i] + 2 * k3v[i] + k4v[i]) for i in range(3)]
    return pn, vn


def bounce(v, w):
    ux, uy = v[0] - R * w[1], v[1] + R * w[0]
    ut = math.hypot(ux, uy)
    a = 0.4 if ut < 1e-9 else min(0.4, MU * (1 + E) * abs(v[2]) / ut)
    vn = [(1 - a) * v[0] + a * R * w[1], (1 - a) * v[1] - a * R * w[0], -E * v[2]]
    wn = [-(3 * a / (2 * R)) * v[1] + (1 - 1.5 * a) * w[0], (3 * a / (2 * R)) * v[0] + (1 - 1.5 * a) * w[1], w[2]]
    return vn, wn


def frames_apart(p, v, w, w2, n, dt_frame):
    """Largest distance (m) between two flights from the same state with spins w and w2 over
    n frames (no bounce: the first 11 points are before it)."""
    pa, va, pb, vb, worst = p, v, p, v, 0.0
    steps = int(round(dt_frame / DT))
    for _ in range(n - 1):
        for _ in range(steps):
            pa, va = rk4(pa, va, w, DT)
            pb, vb = rk4(pb, vb, w2, DT)
        worst = max(worst, math.dist(pa, pb))
    return worst


def to_plane(p, v, w, y_hp):
    """p, v in m, m/s; returns x at y = y_hp (m) after at most one bounce."""
    bounced = False
    for _ in range(20000):
        pn, vn = rk4(p, v, w, DT)
        if not bounced and pn[2] <= R and vn[2] < 0:
            # locate the contact by linear interpolation inside the step (0.25 ms: < 0.01 mm)
            f = (p[2] - R) / (p[2] - pn[2])
            pc, vc = rk4(p, v, w, f * DT)
            vb, w = bounce(vc, w)
            p, v, bounced = pc, vb, True
            continue
        if pn[1] <= y_hp:
            f = (p[1] - y_hp) / (p[1] - pn[1])
            return p[0] + f * (pn[0] - p[0])
        p, v = pn, vn
    return float("nan")


def main():
    if len(sys.argv) not in (4, 5):
        sys.exit(__doc__)
    sim, ds_path, pred_path = sys.argv[1:4]
    test = None
    if len(sys.argv) == 5:
        text = open(sys.argv[4]).read()
        test = set()
        for key in ("top_test", "back_test", "none_test"):
            m = re.search(key + r":\s*\[([^\]]*)\]", text)
            if m:
                test |= {int(x) for x in m.group(1).split(",") if x.strip()}
    truth = load_truth(sim)
    frames = {}
    for r in csv.DictReader(open(f"{sim}/truth_frames.csv")):
        frames[(r["throw"], round(float(r["t_ms"]), 3))] = r
    ds = {r["throw"]: r for r in csv.DictReader(open(ds_path))}
    pred = {r["throw"]: r for r in csv.DictReader(open(pred_path))}
    y_hp = -0.42
    predictors = [c[5:] for c in next(iter(pred.values())).keys() if c.startswith("x_hp_")]
    out = {}
    for tid, d in ds.items():
        if test is not None and int(tid) not in test:
            continue
        t = truth_throw(truth, d, ds_path)
        fr = frames.get((t["throw"], round(float(d["t11_ms"]), 3)))
        if fr is None:
            continue
        p = [float(fr[k]) / 100 for k in ("x_cm", "y_cm", "z_cm")]
        v = [float(fr[k]) / 100 for k in ("vx_cm_s", "vy_cm_s", "vz_cm_s")]
        w = [float(t[k]) for k in ("wx0_rad_s", "wy0_rad_s", "wz0_rad_s")]
        x_hit = float(d["x_hit"])
        xe = 100 * to_plane(p, v, w, y_hp) - x_hit
        xg = 100 * to_plane(p, v, [w[0], 0.0, w[2]], y_hp) - x_hit
        az = math.radians(float(t["azimuth_deg"]))
        h = (math.sin(az), -math.cos(az), 0.0)
        wh = w[0] * h[0] + w[1] * h[1]
        xh = 100 * to_plane(p, v, [w[i] - wh * h[i] for i in range(3)], y_hp) - x_hit
        xs = 100 * to_plane(p, v, [w[0], 0.0, 0.0], y_hp) - x_hit
        f1r = frames.get((t["throw"], round(float(d["t1_ms"]), 3)))
        seen = float("nan")
        if f1r is not None:
            p1 = [float(f1r[k]) / 100 for k in ("x_cm", "y_cm", "z_cm")]
            v1 = [float(f1r[k]) / 100 for k in ("vx_cm_s", "vy_cm_s", "vz_cm_s")]
            dt_frame = (float(d["t11_ms"]) - float(d["t1_ms"])) / 10 / 1000
            seen = 1000 * frames_apart(p1, v1, w, [w[i] - wh * h[i] for i in range(3)], 11, dt_frame)
        errs = {q: float(pred[tid]["x_hp_" + q]) - x_hit for q in predictors if pred[tid].get("x_hp_" + q)}
        out.setdefault(d["spin"], []).append((xe, xg, xs, errs, w, xh, seen))
    mae = lambda a: statistics.mean(abs(x) for x in a)
    print("| spin | n | exact (check) | no gyro: w_y unknown | no gyro (heading): spin along the heading unknown | no side: w_y, w_z unknown | " +
          " | ".join(f"{q} | {q} - (no gyro)" for q in predictors) + " |")
    print("|---" * (6 + 2 * len(predictors)) + "|")
    for spin, rows in sorted(out.items()):
        cells = [spin, str(len(rows)), f"{mae([r[0] for r in rows]):.3f}", f"{mae([r[1] for r in rows]):.2f}",
                 f"{mae([r[5] for r in rows]):.2f}", f"{mae([r[2] for r in rows]):.2f}"]
        for q in predictors:
            e = [(r[3][q], r[1]) for r in rows if q in r[3]]
            cells += [f"{mae([a for a, _ in e]):.2f}", f"{mae([a - b for a, b in e]):.2f}"]
        print("| " + " | ".join(cells) + " |")
    print()
    print("mean |error| in cm, the simulator's exact crossing as reference; 'p - (no gyro)' is the predictor's error "
          "with the w_y part (an ideal predictor's miss) removed: noise + model + the observable lateral part.")
    for spin, rows in sorted(out.items()):
        wy = [r[4][1] for r in rows]
        print(f"- {spin}: sd of w_y {statistics.pstdev(wy):.1f} rad/s; corr(hybrid error, w_y-part) "
              f"{statistics.correlation([r[3].get('hybrid', 0) for r in rows], [r[1] for r in rows]):.2f}"
              if 'hybrid' in predictors else "")
    for spin, rows in sorted(out.items()):
        seen = [r[6] for r in rows if not math.isnan(r[6])]
        if seen:
            print(f"- {spin}: the spin along the heading moves the first 11 points by at most "
                  f"{statistics.mean(seen):.3f} mm on average (largest {max(seen):.3f} mm over {len(seen)} throws)")


if __name__ == "__main__":
    main()
