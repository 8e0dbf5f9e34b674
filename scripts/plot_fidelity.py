#!/usr/bin/env python3
"""Figures of a `histvs fidelity` output folder: DIR/fidelity_forms.png (per
axis cosine and norm ratio of the bin-residual Jacobian, spline vs kernel
form) and DIR/fidelity_settings.png (overall figures of every configuration).
Usage: /usr/bin/python3 scripts/plot_fidelity.py DIR"""
import csv
import os
import sys
import tempfile

try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    sys.exit("plot_fidelity.py needs matplotlib: apt-get install python3-matplotlib, and run it with /usr/bin/python3")

AXES = ["tx", "ty", "tz", "wx", "wy", "wz"]


def save(fig, path):
    fd, tmp = tempfile.mkstemp(dir=os.path.dirname(path), suffix=".png")
    os.close(fd)
    fig.savefig(tmp, dpi=120)
    os.chmod(tmp, 0o644)
    os.replace(tmp, path)


def main():
    if len(sys.argv) != 2 or not os.path.isfile(os.path.join(sys.argv[1], "results.csv")):
        print(__doc__, file=sys.stderr)
        sys.exit(2)
    d = sys.argv[1]
    rows = list(csv.DictReader(open(os.path.join(d, "results.csv"))))
    base = [r for r in rows if r["gradient"] == "central" and r["supersampling"] == "1" and float(r["prefilter_px"]) == 0]

    fig, ax = plt.subplots(2, 2, figsize=(12, 7), sharex=True)
    for col, tex in enumerate(["klimt", "procedural"]):
        for r in base:
            if r["texture"] != tex or r["pose"] != "goal" or (r["jacobian"], r["window"]) not in (
                    ("spline", "gaussian"), ("kernel", "cos2")):
                continue
            label = "spline form, Gaussian cells (the paper)" if r["jacobian"] == "spline" else "kernel form, cos^2 windows"
            ax[0][col].plot(AXES, [float(r["cos_" + a]) for a in AXES], "o-", label=label)
            ax[1][col].plot(AXES, [float(r["ratio_" + a]) for a in AXES], "o-", label=label)
        ax[0][col].set_title(f"{tex} texture, at the desired pose")
        ax[0][col].set_ylabel("cosine with finite differences")
        ax[0][col].set_ylim(-0.1, 1.05)
        ax[1][col].set_ylabel("norm ratio analytic / finite differences")
        ax[1][col].set_yscale("log")
        ax[1][col].axhline(1.0, color="k", lw=0.8, ls="--")
        for a in ax[:, col]:
            a.grid(alpha=0.3)
        ax[0][col].legend(fontsize=8, loc="lower left")
    fig.suptitle("Bin-residual Jacobian against finite differences of re-rendered images (paper-6dof scene, 16 bins)")
    fig.tight_layout()
    save(fig, os.path.join(d, "fidelity_forms.png"))

    goal = [r for r in rows if r["pose"] == "goal"]
    labels, cos, ratio, colors = [], [], [], []
    for r in goal:
        extra = []
        if r["gradient"] != "central":
            extra.append(r["gradient"])
        if r["supersampling"] != "1":
            extra.append(f"ss {r['supersampling']}")
        if float(r["prefilter_px"]) > 0:
            extra.append(f"blur {float(r['prefilter_px']):g}")
        labels.append(f"{r['texture'][:5]} {r['jacobian']} {r['window']}" + (" " + ", ".join(extra) if extra else ""))
        cos.append(float(r["overall_cos"]))
        ratio.append(float(r["overall_ratio"]))
        colors.append("tab:green" if r["jacobian"] == "kernel" else "tab:blue")
    fig, ax = plt.subplots(1, 2, figsize=(13, 0.32 * len(labels) + 1.5), sharey=True)
    y = range(len(labels))
    ax[0].barh(y, cos, color=colors)
    ax[0].set_xlabel("overall cosine")
    ax[0].set_xlim(-0.1, 1.05)
    ax[1].barh(y, ratio, color=colors)
    ax[1].set_xscale("log")
    ax[1].axvline(1.0, color="k", lw=0.8, ls="--")
    ax[1].set_xlabel("overall norm ratio (analytic / finite differences)")
    ax[0].set_yticks(list(y))
    ax[0].set_yticklabels(labels, fontsize=8)
    ax[0].invert_yaxis()
    for a in ax:
        a.grid(alpha=0.3, axis="x")
    fig.suptitle("Which settings bring each form near the truth (blue: spline form, green: kernel form)")
    fig.tight_layout()
    save(fig, os.path.join(d, "fidelity_settings.png"))
    print(f"plot_fidelity.py: wrote {d}/fidelity_forms.png and {d}/fidelity_settings.png")


if __name__ == "__main__":
    main()
