"""Where a march's time goes, before and after: stacked bars from
benchmarks/march.py results.

    python benchmarks/plot_march_profile.py LABEL=RESULT.json [LABEL=RESULT.json ...] \
        --out docs/figures/march-profile.png

Each bar is one run's wall time split into the profiled parts
(factorisation with its symbolic analysis, back-substitution, tangent and
residual assembly) and the rest (Python glue, predictors, bookkeeping).
"""

from __future__ import annotations

import argparse
import json

PARTS = (("factorisation", ("factorisation", "symbolic analysis (PARDISO)")),
         ("back-substitution", ("back-substitution",)),
         ("tangent assembly", ("tangent assembly",)),
         ("residual assembly", ("residual assembly",)))


def split(report: dict) -> dict:
    """Seconds per part of one run, and the rest of its wall time."""
    out = {name: sum((report.get(k) or {}).get("total_s", 0.0) for k in keys)
           for name, keys in PARTS}
    out["rest"] = max(report["wall_s"] - sum(out.values()), 0.0)
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("runs", nargs="+", help="LABEL=RESULT.json")
    ap.add_argument("--out", required=True)
    args = ap.parse_args()
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    labels, splits, reports = [], [], []
    for item in args.runs:
        label, path = item.split("=", 1)
        with open(path) as fh:
            report = json.load(fh)
        labels.append(label)
        splits.append(split(report))
        reports.append(report)
    fig, ax = plt.subplots(figsize=(8, 1.5 + 0.7 * len(labels)))
    left = [0.0] * len(labels)
    for k, name in enumerate([p for p, _ in PARTS] + ["rest"]):
        widths = [s[name] for s in splits]
        ax.barh(range(len(labels)), widths, left=left, color=f"C{k}", label=name)
        left = [a + b for a, b in zip(left, widths)]
    for i, r in enumerate(reports):
        ax.text(left[i] + 1, i, f"{r['wall_s']:.0f} s, {r['unknowns']:,} unknowns, "
                f"{r['newton_iterations']} Newton its, {r['factorisations']} LU",
                va="center", fontsize=8)
    ax.set_yticks(range(len(labels)), labels, fontsize=8)
    ax.invert_yaxis()
    ax.set_xlim(0, max(left) * 2.4)
    ax.set_xlabel("wall time of one march, s (one core)")
    r0 = reports[0]
    ax.set_title(f"One march: s = {r0['s']:g}, q = {r0['q']:g}, "
                 f"{r0['contact_sizes']} contact sizes", fontsize=9)
    ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.3), ncol=5)
    fig.tight_layout()
    fig.savefig(args.out, dpi=110)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
