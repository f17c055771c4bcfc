"""Helpers for the scripts that join a simulated dataset with the simulator's truth.

A dataset throw is the truth throw whose frames (first_frame..last_frame of truth.csv)
contain the dataset row's first frame (frame1).
"""
import csv
import sys


def load_truth(sim_dir):
    """The rows of SIM_DIR/truth.csv."""
    return list(csv.DictReader(open(f"{sim_dir}/truth.csv")))


def truth_throw(truth, dataset_row, where):
    """The truth row of a dataset row; exits with a one-line error naming `where` unless exactly one matches."""
    f1 = int(dataset_row["frame1"])
    m = [t for t in truth if int(t["first_frame"]) <= f1 <= int(t["last_frame"])]
    if len(m) != 1:
        sys.exit(f"{where}: throw {dataset_row['throw']}: {len(m)} truth throws contain frame {f1}")
    return m[0]
