#!/usr/bin/env python3
"""Plot the estimator Monte Carlo (paper Fig. 3): RMSE of position and velocity."""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(src: str, dst: str) -> None:
    t, pos, vel = [], [], []
    with open(src, newline="") as f:
        for row in csv.DictReader(f):
            t.append(float(row["t_s"]) / 60.0)
            pos.append(float(row["rmse_position_m"]))
            vel.append(float(row["rmse_velocity_mps"]))
    fig, (a, b) = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    a.plot(t, pos, lw=0.8)
    a.set_ylabel("position RMSE [m]")
    a.grid(alpha=0.3)
    b.plot(t, vel, lw=0.8, color="tab:orange")
    b.set_ylabel("velocity RMSE [m/s]")
    b.set_xlabel("time [min]")
    b.grid(alpha=0.3)
    fig.suptitle("Kalman filter Monte Carlo (cf. paper Fig. 3)")
    fig.tight_layout()
    fig.savefig(dst, dpi=120)


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit("usage: estimator_rmse.py RMSE.csv OUT.png")
    main(sys.argv[1], sys.argv[2])
