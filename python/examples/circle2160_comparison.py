#!/usr/bin/env python3
"""The paper's circle2160 comparison from Python: state transformation (ST) against the
small-angle assumption (SAA) on the paper's model, eq. (3), plotted into one PNG.

    python3 python/examples/circle2160_comparison.py circle2160.png [--degrees 2160]

Prints the metrics table of `circle_tracking --compare` (same runs, same numbers) and writes a
figure with the 3-D paths, the position errors and the reference roll and pitch of both
controllers.
"""

import argparse
import sys

import matplotlib

matplotlib.use("Agg")  # no display needed

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import quadctl  # noqa: E402

CONTROLLERS = {
    "st-backstepping": quadctl.StateTransformationController,
    "saa-pd": quadctl.SmallAnglePdController,
}


def run_comparison(degrees):
    """One simulate() per controller: the circle, the paper's start and timing."""
    circle = quadctl.AscendingCircle.from_degrees(degrees)  # 20 s, r = 1 m, v_z = 0.1 m/s
    plant = quadctl.PaperModel()
    return {
        name: quadctl.simulate(plant, cls(), circle,
                               record=["t", "position", "reference_position", "reference_euler",
                                       "error", "achieved_input"])
        for name, cls in CONTROLLERS.items()
    }


def print_table(runs):
    fields = ["rms_error_m", "steady_rms_error_m", "max_error_m", "max_ref_tilt_deg",
              "max_tilt_deg", "max_thrust_N", "min_thrust_N"]
    print("| controller | " + " | ".join(fields) + " |")
    print("|---" * (len(fields) + 1) + "|")
    for name, run in runs.items():
        s = run.summary
        print(f"| {name} | " + " | ".join(f"{getattr(s, f):.6g}" for f in fields) + " |")


def plot(runs, degrees, path):
    fig = plt.figure(figsize=(13, 8.5))
    ax3d = fig.add_subplot(2, 2, 1, projection="3d")
    ref = runs["st-backstepping"].reference_position
    ax3d.plot(ref[:, 0], ref[:, 1], ref[:, 2], "k:", lw=1, label="reference")
    for name, run in runs.items():
        p = run.position
        ax3d.plot(p[:, 0], p[:, 1], p[:, 2], lw=1, label=name)
    ax3d.set_xlabel("x [m]")
    ax3d.set_ylabel("y [m]")
    ax3d.set_zlabel("z [m]")
    ax3d.set_title(f"3-D path, {degrees:g}°")
    ax3d.legend(loc="upper left", fontsize=8)

    ax = fig.add_subplot(2, 2, 2)
    for name, run in runs.items():
        ax.semilogy(run.t, np.maximum(run.error, 1e-9), lw=1,
                    label=f"{name} (steady RMS {run.summary.steady_rms_error_m * 1e3:.3g} mm)")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("|P − P_d| [m]")
    ax.set_title("position error")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)

    for k, (name, run) in enumerate(runs.items()):
        ax = fig.add_subplot(2, 2, 3 + k)
        ax.plot(run.t, np.degrees(run.reference_euler[:, 0]), lw=1, label="φ_d (roll)")
        ax.plot(run.t, np.degrees(run.reference_euler[:, 1]), lw=1, label="θ_d (pitch)")
        ax.set_xlabel("t [s]")
        ax.set_ylabel("[deg]")
        ax.set_title(f"reference angles, {name}")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8, loc="upper right")

    fig.suptitle(f"circle{degrees:g} on the paper model: state transformation vs small-angle "
                 "assumption (quadctl Python)")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("png", help="the figure to write (PNG)")
    parser.add_argument("--degrees", type=float, default=2160.0,
                        help="how far the circle turns in 20 s (default 2160)")
    args = parser.parse_args(argv)
    runs = run_comparison(args.degrees)
    for name, run in runs.items():
        if not run.completed:
            print(f"{name}: the run ended early: {run.status}", file=sys.stderr)
            return 3
    print_table(runs)
    st = runs["st-backstepping"].summary.steady_rms_error_m
    saa = runs["saa-pd"].summary.steady_rms_error_m
    print(f"\nsteady-state RMS error: SAA / ST = {saa / st:.0f}x ({saa * 1e3:.3g} mm vs "
          f"{st * 1e3:.3g} mm)")
    plot(runs, args.degrees, args.png)
    print(f"wrote {args.png}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
