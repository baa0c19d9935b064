"""The study's numbers as compact tables (max relative error in d / a, %),
from results/coordinates.json (coordinates.py).

    python research/s_interp/summary.py [--json research/s_interp/results/coordinates.json]
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path


def pct(x):
    return "-" if x is None else f"{100 * x:.2f}"


def da(e):
    return f"{pct(e['max_err_d'])}/{pct(e['max_err_a'])}" + (
        f" ({e['unanswered']} na)" if e.get("unanswered") else "")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--json", type=Path,
                    default=Path(__file__).parent / "results" / "coordinates.json")
    r = json.loads(ap.parse_args().json.read_text())["variants"]
    base = next(iter(r.values()))
    ho_s = list(base["held_out"]["per_s"])
    print("## held-out (shipped table), max |err| d/a in %")
    print("| variant | " + " | ".join(ho_s) + " | off seam | across seam | above seam |")
    for name, v in r.items():
        h = v["held_out"]
        print(f"| {name} | " + " | ".join(da(h["per_s"][s]) for s in ho_s)
              + f" | {da(h['off_seam'])} | {da(h['seam'])} | {da(h['above_seam'])} |")
    for key, title in (("loo_rolling", "leave one march out, rolling branch"),
                       ("loo_loading", "leave one march out, loading branch"),
                       ("direct", "direct marches at held-out s on the table's mesh"),
                       ("band", "band mesh (to 150-160 deg)")):
        cols = list(base[key])
        print(f"\n## {title}, max |err| d/a in %")
        print("| variant | " + " | ".join(cols) + " |")
        for name, v in r.items():
            print(f"| {name} | " + " | ".join(da(v[key][c]) for c in cols) + " |")
    print("\n## bead (s = 0.1, W/(mu R) = 0.3)")
    for name, v in r.items():
        b = v["bead"]
        print(f"| {name} | d/R {b['d_over_R']:.5f} | a/R {b['a_over_R']:.5f} |")


if __name__ == "__main__":
    main()
