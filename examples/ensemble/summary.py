#!/usr/bin/env python3
"""The ensemble's summary: one row per model and variant, as TSV, Markdown and an SVG plot.

    summary.py RESULTS MODEL/VARIANT... --tsv F --md F --svg F

Reads RESULTS/MODEL/VARIANT/quality.json (geo-quality's report with the gates)
and mesh.benchmark (Snakemake's timing of geo-mesh). Columns: tetrahedra,
geo-mesh wall seconds, smallest dihedral angle, radius ratio p5 and median,
the worst stratum's volume error (percent), pass or fail (every gate and the
fidelity check held). The plot: radius ratio p5 and median and the smallest
dihedral angle per run, the failed runs marked.
"""
import argparse
import csv
import json
import os
import sys
from xml.sax.saxutils import escape

COLUMNS = ["model", "variant", "tetrahedra", "seconds", "min_dihedral", "radius_ratio_p5",
           "radius_ratio_median", "worst_volume_error_percent", "result"]


def row(results, run):
    model, variant = run.split("/")
    with open(os.path.join(results, run, "quality.json")) as f:
        report = json.load(f)
    with open(os.path.join(results, run, "mesh.benchmark")) as f:
        seconds = float(next(csv.DictReader(f, delimiter="\t"))["s"])
    metrics = report["whole_mesh"]["metrics"]
    strata = report.get("fidelity", {}).get("strata", [])
    return {
        "model": model, "variant": variant,
        "tetrahedra": report["tetrahedra"],
        "seconds": round(seconds, 2),
        "min_dihedral": round(metrics["min_dihedral"]["min"], 2),
        "radius_ratio_p5": round(metrics["radius_ratio"]["p5"], 3),
        "radius_ratio_median": round(metrics["radius_ratio"]["median"], 3),
        "worst_volume_error_percent": round(100 * max((s["relative_error"] for s in strata), default=0), 4),
        "result": "pass" if report["passed"] else "fail: " + "; ".join(report["failures"]),
    }


def plot(rows, path):
    """Bars of radius ratio p5 and median (left axis, 0-1), a dot for the smallest dihedral (right, 0-30)."""
    width, height, left, bottom, top = max(600, 120 + 90 * len(rows)), 360, 60, 90, 30
    plot_h = height - bottom - top
    y = lambda v: top + plot_h * (1 - v)  # noqa: E731
    out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" font-family="sans-serif" font-size="12">',
           f'<text x="{left}" y="18">GeoTet ensemble: radius ratio p5 / median (bars), smallest dihedral angle (dots)</text>',
           f'<line x1="{left}" y1="{y(0)}" x2="{width - 50}" y2="{y(0)}" stroke="black"/>',
           f'<line x1="{left}" y1="{y(0)}" x2="{left}" y2="{y(1)}" stroke="black"/>']
    for v in (0, 0.25, 0.5, 0.75, 1):
        out.append(f'<text x="{left - 8}" y="{y(v) + 4}" text-anchor="end">{v:g}</text>')
        out.append(f'<text x="{width - 44}" y="{y(v) + 4}">{30 * v:g}°</text>')
    for i, r in enumerate(rows):
        x = left + 20 + 90 * i
        for j, (key, colour) in enumerate((("radius_ratio_p5", "#7fa7d9"), ("radius_ratio_median", "#2f5f9f"))):
            v = max(0.0, min(1.0, r[key]))
            out.append(f'<rect x="{x + 26 * j}" y="{y(v)}" width="24" height="{y(0) - y(v)}" fill="{colour}"/>')
        d = max(0.0, min(30.0, r["min_dihedral"])) / 30
        failed = not r["result"].startswith("pass")
        out.append(f'<circle cx="{x + 25}" cy="{y(d)}" r="5" fill="{"#d62728" if failed else "#2ca02c"}"/>')
        label = escape(f'{r["model"]}/{r["variant"]}')
        out.append(f'<text transform="translate({x + 25},{y(0) + 12}) rotate(35)">{label}{" (fail)" if failed else ""}</text>')
    out.append("</svg>")
    with open(path, "w") as f:
        f.write("\n".join(out) + "\n")


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("results")
    parser.add_argument("runs", nargs="+")
    parser.add_argument("--tsv", required=True)
    parser.add_argument("--md", required=True)
    parser.add_argument("--svg", required=True)
    args = parser.parse_args()
    rows = [row(args.results, run) for run in args.runs]
    with open(args.tsv, "w", newline="") as f:
        writer = csv.DictWriter(f, COLUMNS, delimiter="\t", lineterminator="\n")
        writer.writeheader()
        writer.writerows(rows)
    with open(args.md, "w") as f:
        f.write("| " + " | ".join(COLUMNS) + " |\n|" + "---|" * len(COLUMNS) + "\n")
        for r in rows:
            f.write("| " + " | ".join(str(r[c]) for c in COLUMNS) + " |\n")
    plot(rows, args.svg)
    print(open(args.md).read(), end="")
    return 0


if __name__ == "__main__":
    sys.exit(main())
