#!/usr/bin/env python3
"""Write a dataset's measured points (DATASET_points.csv: throw,point,t_ms,x_cm,y_cm,z_cm;
extract-dataset drops the outliers) as a positions log plus a flights table for fit-physics.

usage: predict-points-to-log.py DATASET_CSV POSITIONS_OUT THROWS_OUT
"""
import csv
import sys

if len(sys.argv) != 4:
    sys.exit(__doc__)
ds, pos_out, thr_out = sys.argv[1:]
spin = {r["throw"]: r["spin"] for r in csv.DictReader(open(ds))}
pts = {}
for r in csv.DictReader(open(ds[:-4] + "_points.csv")):
    pts.setdefault(r["throw"], []).append(r)
with open(pos_out, "w") as p, open(thr_out, "w") as t:
    p.write("frame,t_ms,x_cm,y_cm,z_cm\n")
    t.write("throw,spin,t_first_ms,t_last_ms\n")
    frame = 0
    for tid in sorted(pts, key=lambda k: float(pts[k][0]["t_ms"])):
        rows = sorted(pts[tid], key=lambda r: float(r["t_ms"]))
        for r in rows:
            frame += 1
            p.write(f"{frame},{r['t_ms']},{r['x_cm']},{r['y_cm']},{r['z_cm']}\n")
        t.write(f"{tid},{spin.get(tid, '')},{rows[0]['t_ms']},{rows[-1]['t_ms']}\n")
print(f"{pos_out}: {frame} points of {len(pts)} throws")
