#!/usr/bin/env python3
"""Tables and figures of the studies scripts/study-real-robot writes.

Reads OUT/<study>/summary.json and results.csv; writes OUT/tables.md (the
markdown tables of docs/real-robot.md) and OUT/real-robot-success.png
(success rate against the delay, per method and scene, with and without
vpRobot's limits) and OUT/real-robot-travel.png (how far failed runs
travelled before the servo stopped them).

Usage: /usr/bin/python3 scripts/real_robot_report.py OUT
"""
import csv
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from plot_run import save_atomic  # noqa: E402

SCENES = [("visp5", "ViSP scene, 5 cm / 5 deg"), ("paper10", "paper-6dof, 10 cm / 10 deg"),
          ("paper20", "paper-6dof, 20 cm / 15 deg")]
PEERS = ("photometric", "mi-coarse-to-fine")


def load(out, name):
    d = os.path.join(out, name)
    if not os.path.exists(os.path.join(d, "summary.json")):
        return None, []
    with open(os.path.join(d, "summary.json")) as f:
        summary = json.load(f)
    with open(os.path.join(d, "results.csv")) as f:
        rows = list(csv.DictReader(f))
    return summary, rows


def pct(m):
    return f"{100 * m['success_rate']:.0f} / {100 * m['precise_rate']:.0f}"


def main():
    if len(sys.argv) != 2:
        print(__doc__, file=sys.stderr)
        sys.exit(2)
    out = sys.argv[1]
    lines = []
    rates = {}  # (scene, limits) -> method -> [rate per delay]
    for scene, title in SCENES:
        lines += [f"### {title}", "",
                  "success / precise (%), 30 draws; columns: delay in periods, without limits | with vpRobot's",
                  "", "| method | 0 | 1 | 2 | 0, limits | 1, limits | 2, limits | median iterations (1, limits) |",
                  "| --- | --- | --- | --- | --- | --- | --- | --- |"]
        table = {}
        for limits in ("free", "visp"):
            for delay in (0, 1, 2):
                summary, _ = load(out, f"{scene}-d{delay}-{limits}")
                if summary is None:
                    continue
                for method, m in summary["methods"].items():
                    table.setdefault(method, {})[(limits, delay)] = m
                    rates.setdefault((scene, limits), {}).setdefault(method, {})[delay] = m["success_rate"]
        for method, cells in table.items():
            name = f"{method} (peer)" if method in PEERS else method
            row = [pct(cells[(lim, d)]) if (lim, d) in cells else "-" for lim in ("free", "visp") for d in (0, 1, 2)]
            med = cells.get(("visp", 1), {}).get("median_iterations_of_successes")
            lines.append(f"| {name} | " + " | ".join(row) + f" | {med if med is not None else '-'} |")
        lines.append("")

    lines += ["### The default method on more draws", "",
              "| study | draws | success (%) | precise (%) | median iterations | failed runs' travel (m) |",
              "| --- | --- | --- | --- | --- | --- |"]
    travel = []
    for name in sorted(os.listdir(out)):
        if not name.startswith("goal-"):
            continue
        summary, rows = load(out, name)
        if summary is None:
            continue
        for method, m in summary["methods"].items():
            failed = [float(r["travel_m"]) for r in rows if r["success"] != "1"]
            travel += [(name, t) for t in failed]
            t = ", ".join(f"{x:.2f}" for x in sorted(failed)) or "-"
            lines.append(f"| {name[5:]} | {m['draws']} | {100 * m['success_rate']:.0f} | "
                         f"{100 * m['precise_rate']:.0f} | {m['median_iterations_of_successes']} | {t} |")
    lines.append("")
    tables = os.path.join(out, "tables.md")
    with open(tables + ".tmp", "w") as f:
        f.write("\n".join(lines) + "\n")
    os.replace(tables + ".tmp", tables)
    print("\n".join(lines))

    fig, axes = plt.subplots(1, len(SCENES), figsize=(15, 4.2), sharey=True)
    for ax, (scene, title) in zip(axes, SCENES):
        for limits, style in (("free", "--"), ("visp", "-")):
            for i, (method, by_delay) in enumerate(rates.get((scene, limits), {}).items()):
                ds = sorted(by_delay)
                ax.plot(ds, [100 * by_delay[d] for d in ds], style, marker="o", color=f"C{i % 10}",
                        label=method if limits == "visp" else None, lw=2.2 if method.startswith("histogram-o") else 1)
        ax.set_title(title)
        ax.set_xlabel("delay (periods); solid: vpRobot's limits, dashed: none")
        ax.set_xticks([0, 1, 2])
    axes[0].set_ylabel("success (%)")
    axes[-1].legend(fontsize="x-small", loc="lower left")
    fig.tight_layout()
    save_atomic(fig, os.path.join(out, "real-robot-success.png"), dpi=100)

    if travel:
        fig, ax = plt.subplots(figsize=(7, 3.5))
        ax.hist([t for _, t in travel], bins=20)
        ax.axvline(0.1, color="k", lw=0.8, ls=":")
        ax.set_xlabel("travel of the camera centre before the servo stopped (m)")
        ax.set_ylabel("failed runs")
        ax.set_title("the default method's failed runs")
        fig.tight_layout()
        save_atomic(fig, os.path.join(out, "real-robot-travel.png"), dpi=100)
    plot_bound(os.path.join(out, "real-robot-bound.png"))
    print(f"tables: {os.path.join(out, 'tables.md')}; figures: {out}/real-robot-*.png")


def plot_bound(path):
    """The slowest root of z^(d+1) - z^d + c against c = kappa lambda T, for
    d = 0..3 (docs/derivation.md [delay-stability]): below 1 the loop
    converges, and the smaller the faster."""
    import numpy as np

    c = np.linspace(0.01, 2.2, 400)
    fig, ax = plt.subplots(figsize=(7, 4))
    for d in range(4):
        r = []
        for x in c:
            p = np.zeros(d + 2)
            p[0], p[1] = 1, -1
            p[-1] += x
            r.append(max(abs(np.roots(p))))
        ax.plot(c, r, label=f"{d} period(s) of delay: bound {2 * np.sin(np.pi / (2 * (2 * d + 1))):.3f}")
    ax.axhline(1, color="k", lw=0.8)
    ax.axvline(0.3, color="grey", ls=":", lw=1)
    ax.text(0.31, 1.55, "histvs: lambda T = 0.3", fontsize="small")
    ax.axvline(1.0, color="grey", ls="--", lw=1)
    ax.text(1.01, 1.55, "the paper: 1", fontsize="small")
    ax.set_xlabel("kappa lambda T")
    ax.set_ylabel("modulus of the slowest root")
    ax.set_ylim(0, 1.7)
    ax.legend(fontsize="small", loc="lower right")
    ax.set_title("e(k+1) = e(k) - kappa lambda T e(k-d)")
    fig.tight_layout()
    save_atomic(fig, path, dpi=100)


if __name__ == "__main__":
    main()
