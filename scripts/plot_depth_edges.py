#!/usr/bin/env python3
"""Figures for the scenes with large depth jumps (docs/depth-study.md).

    plot_depth_edges.py fidelity DIR   # DIR from `histvs fidelity-depth`: DIR/fidelity_vs_ratio.png
                                       # (off the goal, where the desired map differs from the exact one)
    plot_depth_edges.py study DIR [MORE ...]   # from `histvs study depth --families wall,slanted,nothing`:
                                               # DIR/success_vs_ratio.png; a run (scene, draw, method) in a
                                               # later folder replaces the same run in an earlier one

Walls are plotted at their depth ratio (log axis), the slanted wall as a
separate marker at its ratio, and the scenes before nothing at the right
end, labelled "none".

Usage: /usr/bin/python3 scripts/plot_depth_edges.py {fidelity,study} DIR [MORE ...]
"""
import argparse
import csv
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from plot_study import fail, np, plt, save_atomic  # noqa: E402  (matplotlib set up there)

NOTHING_X = 100.0  # where the scenes before nothing are drawn
COLOURS = {"constant": "tab:gray", "exact": "tab:blue", "exact-raw": "tab:cyan",
           "desired": "tab:green", "desired-raw": "tab:olive"}


def read_csv(path):
    if not os.path.isfile(path):
        fail(f"{path} not found")
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        fail(f"{path}: no data rows")
    return rows


def ratio_axis(ax):
    ax.set_xscale("log")
    ticks = [1.5, 3, 10, 30, NOTHING_X]
    ax.set_xticks(ticks)
    ax.set_xticklabels(["1.5", "3", "10", "30", "none"])
    ax.set_xlabel("background depth / object depth")
    ax.grid(alpha=0.3)


def x_of(backdrop, ratio):
    return NOTHING_X if backdrop == "nothing" else float(ratio)


def fidelity(directory):
    rows = [r for r in read_csv(os.path.join(directory, "results.csv")) if r["pose"] == "off-goal"]
    variants = list(dict.fromkeys(r["depth"] for r in rows))
    fig, axes = plt.subplots(2, 2, figsize=(12, 8), squeeze=False)
    panels = [("histogram_cos", "histogram J: cosine"), ("histogram_ratio", "histogram J: norm ratio"),
              ("photometric_cos", "photometric L: cosine"), ("photometric_ratio", "photometric L: norm ratio")]
    for ax, (column, title) in zip(axes.flat, panels):
        for v in variants:
            for objects, style in (("textured", "-"), ("flat", "--")):
                pts = sorted((x_of(r["backdrop"], r["depth_ratio"]), float(r[column])) for r in rows
                             if r["depth"] == v and r["objects"] == objects and r["backdrop"] != "slanted")
                if pts:
                    ax.plot(*zip(*pts), style, marker="o", color=COLOURS.get(v), label=f"{v}, {objects}")
                slanted = [(float(r["depth_ratio"]), float(r[column])) for r in rows
                           if r["depth"] == v and r["objects"] == objects and r["backdrop"] == "slanted"]
                if slanted:
                    ax.plot(*zip(*slanted), linestyle="none", marker="*", markersize=11, color=COLOURS.get(v),
                            markerfacecolor="none" if objects == "flat" else COLOURS.get(v))
        ratio_axis(ax)
        ax.set_title(title, fontsize=10)
        if column.endswith("ratio"):
            ax.axhline(1.0, color="k", linewidth=0.8)
    axes[0][1].legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1))
    fig.suptitle("Interaction matrices against re-rendered images, 4-5 mm and 0.2-0.4 deg off the goal "
                 "(stars: slanted wall; dashed and hollow: flat-shaded objects)", fontsize=10)
    fig.tight_layout()
    save_atomic(fig, os.path.join(directory, "fidelity_vs_ratio.png"))


def study(directory, more=()):
    runs = {}
    for d in (directory, *more):
        for r in read_csv(os.path.join(d, "results.csv")):
            runs[(r["scene"], r["draw"], r["method"])] = r
    rows = [r for r in runs.values() if r.get("scene_kind", "").split("-")[0] in ("wall", "slanted", "nothing")]
    if not rows:
        fail(f"{directory}/results.csv has no occlusion scenes (run the study with --families wall,slanted,nothing)")
    methods = list(dict.fromkeys(r["method"] for r in rows))
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.5), squeeze=False)
    for ax, objects in zip(axes[0], ("textured", "flat")):
        for i, m in enumerate(methods):
            feature, _, mode = m.partition("/")
            colour = COLOURS.get(mode)
            style = "-" if feature == "histogram" else ":"
            shift = 0.012 * (i - (len(methods) - 1) / 2)
            per_x = {}
            for r in rows:
                backdrop = r["scene_kind"].split("-")[0]
                if r["method"] != m or not r["scene_kind"].endswith(objects) or backdrop == "slanted":
                    continue
                x = NOTHING_X if math.isinf(float(r["nonplanarity"])) else float(r["nonplanarity"])
                per_x.setdefault(x, []).append(int(r["success"]))
            if per_x:
                xs = sorted(per_x)
                ax.plot(xs, [np.mean(per_x[x]) + shift for x in xs], style, marker="o", color=colour, label=m)
            slanted = [int(r["success"]) for r in rows
                       if r["method"] == m and r["scene_kind"] == "slanted-" + objects]
            if slanted:
                ax.plot([3.0], [np.mean(slanted) + shift], marker="*", markersize=12, linestyle="none",
                        color=colour)
        ratio_axis(ax)
        ax.set(ylim=(-0.06, 1.06), ylabel="success rate", title=f"{objects} objects (star: slanted wall at 3)")
    axes[0][1].legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1))
    fig.tight_layout()
    save_atomic(fig, os.path.join(directory, "success_vs_ratio.png"))


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("what", choices=["fidelity", "study"])
    parser.add_argument("dir")
    parser.add_argument("more", nargs="*", help="study only: further folders whose runs replace the same runs")
    a = parser.parse_args()
    if a.what == "fidelity":
        fidelity(a.dir)
    else:
        study(a.dir, a.more)


if __name__ == "__main__":
    main()
