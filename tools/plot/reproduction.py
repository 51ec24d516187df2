#!/usr/bin/python3
"""REPRODUCTION.md: the paper's findings beside this engine's results (interphase sweep --report).

DIR holds sweep output directories (each with sweep.json and summary.csv, as
`interphase sweep SWEEP.toml --out DIR/NAME` writes them), found by the names of the shipped
sweeps: group-1 ... group-5 and height. Writes DIR/REPRODUCTION.md with one section per finding
(the paper's statement and numbers, the engine's numbers, and whether they agree), linking
each sweep's figures, which it draws first with sweep.py, and DIR/figures/table31_peaks.png (the
peak against the geometry, one panel per group of Table 3.1). A finding whose sweep has not
been run says which command runs it.

Definitions used here:
  peak             first_peak_stress_ratio (the paper's peak: the first maximum followed by
                   softening), the largest value beside it
  onset of         the shear displacement where the stress ratio's slope, over 0.2 mm windows
  nonlinearity     from where it passes a tenth of its largest value, first falls below half
                   the steepest slope before it
  localised        at a snapshot whose strain-field band (bands.json) stands at least twice
                   above the far field
Usage: reproduction.py DIR
"""
import csv
import json
import os
import subprocess
import sys

PAPER = {
    "saturation": 0.63,
    "B": 0.215,
    "E": 0.3,
    "thickness": (8.0, 10.0),
    "height_d50": 40.0,
}


def number(text):
    try:
        return float(text)
    except (TypeError, ValueError):
        return None


def fmt(v, digits=2):
    return "n/a" if v is None else f"{v:.{digits}f}"


class SweepResult:
    def __init__(self, directory):
        self.dir = directory
        with open(os.path.join(directory, "sweep.json")) as f:
            self.sweep = json.load(f)
        path = os.path.join(directory, "summary.csv")
        self.rows = []
        if os.path.isfile(path):
            with open(path) as f:
                self.rows = [r for r in csv.DictReader(f)]
        self.finished = [r for r in self.rows if r["status"] == "finished"]

    def key(self, suffix):
        for k in self.sweep["varied"]:
            if k.endswith(suffix):
                return k
        return None

    def case(self, **values):
        """The finished row whose varied keys (by their last component) have these values."""
        for r in self.finished:
            if all(number(r[self.key("." + k)]) == v for k, v in values.items() if self.key("." + k)):
                return r
        return None

    def case_dir(self, row):
        return os.path.join(self.dir, "cases", row["case"])


def onset_of_nonlinearity(series_path, window=0.2):
    """Where the stress ratio's slope over `window` mm first falls below half the largest
    slope seen before it (the end of the stiff, nearly linear rise), or None."""
    rows = list(csv.DictReader(open(series_path)))
    u = [float(r["shear_displacement_mm"]) for r in rows]
    s = [float(r["stress_ratio"]) for r in rows]

    def slope(a, b):
        idx = [i for i in range(len(u)) if a <= u[i] <= b]
        if len(idx) < 2:
            return None
        n = len(idx)
        mu = sum(u[i] for i in idx) / n
        ms = sum(s[i] for i in idx) / n
        den = sum((u[i] - mu) ** 2 for i in idx)
        return sum((u[i] - mu) * (s[i] - ms) for i in idx) / den if den > 0 else None

    steepest = 0.0
    top = max(s) if s else 0.0
    a = next((u[i] for i in range(len(s)) if s[i] >= 0.1 * top), 0.0)  # past the seating jump
    while a + window <= u[-1]:
        k = slope(a, a + window)
        if k is not None:
            if steepest > 0 and k < 0.5 * steepest:
                return a
            steepest = max(steepest, k)
        a += window / 2
    return None


def localisation_snapshots(bands_path):
    with open(bands_path) as f:
        bands = json.load(f)
    out = []
    for s in bands.get("snapshots", []):
        st = s.get("strain", {})
        band, far = st.get("band_value"), st.get("far_field")
        out.append((s["snapshot_mm"], band is not None and far is not None and far > 0 and band >= 2 * far))
    return out


def draw_table31(directory, results, panels):
    """figures/table31_peaks.png: first peak against the varied geometry, one panel per group of
    Table 3.1, the paper's material strength dashed; returns the Markdown image link."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    labels = {".rt_d50": "$R_t/D_{50}$ (group 1)", ".sr_d50": "$S_r/D_{50}$ (group 2)", ".sw_d50": "$S_w/D_{50}$ (group 3)"}
    fig, axes = plt.subplots(1, len(panels), figsize=(4.2 * len(panels), 3.6), squeeze=False, sharey=True)
    for ax, (name, suffix) in zip(axes[0], panels):
        r = results[name]
        k = r.key(suffix)
        pts = sorted((number(row[k]), number(row["first_peak_stress_ratio"])) for row in r.finished)
        pts = [p for p in pts if p[1] is not None]
        ax.plot([p[0] for p in pts], [p[1] for p in pts], "o-", color="C0", label="engine, first peak")
        ax.axhline(PAPER["saturation"], color="0.4", ls="--", lw=1, label="paper: material strength")
        ax.set_xscale("log")
        ax.set_xlabel(labels[suffix])
        ax.grid(True, alpha=0.3)
    axes[0][0].set_ylabel("peak stress ratio")
    axes[0][0].legend(fontsize=8)
    fig.tight_layout()
    os.makedirs(os.path.join(directory, "figures"), exist_ok=True)
    fig.savefig(os.path.join(directory, "figures", "table31_peaks.png"), dpi=150)
    plt.close(fig)
    return "![table31_peaks.png](figures/table31_peaks.png)"


def main(directory):
    results = {}
    for name in sorted(os.listdir(directory)):
        sub = os.path.join(directory, name)
        if os.path.isfile(os.path.join(sub, "sweep.json")):
            r = SweepResult(sub)
            results[r.sweep["name"]] = r
            here = os.path.dirname(os.path.abspath(__file__))
            subprocess.run([sys.executable, os.path.join(here, "sweep.py"), sub], check=False)

    lines = ["# Reproducing the paper's findings", "",
             "Generated by `interphase sweep --report " + directory + "` from the sweeps below. Each finding of "
             "the paper (its section 3.4) is set beside this engine's numbers; where they disagree "
             "the text says so.", ""]
    lines += ["| sweep | cases finished | title |", "|---|---|---|"]
    for name, r in results.items():
        lines.append(f"| `{name}` | {len(r.finished)} of {len(r.rows)} | {r.sweep.get('title', '')} |")
    lines.append("")

    def missing(name):
        return f"Not run: `interphase sweep tools/scenes/sweeps/{name}.toml --out {directory}/{name} --jobs 2`."

    def figure(r, png):
        path = os.path.join(os.path.relpath(r.dir, directory), "figures", png)
        return f"![{png}]({path})" if os.path.isfile(os.path.join(directory, path)) else ""

    # 1. Localisation begins with the onset of nonlinearity.
    lines += ["## 1. Localisation begins with the onset of nonlinearity, before the peak", "",
              "Paper: strain localisation appears at about 0.5 mm, before the peak at 1 mm, with the onset of "
              "nonlinear stress-displacement behaviour (Figures 3.4, 3.6).", ""]
    g1 = results.get("group-1")
    a = g1.case(rt_d50=1.0) if g1 else None
    if a is None:
        lines += [missing("group-1") if g1 is None else "Simulation A (R_t = 1 D50) has not finished in group-1.", ""]
    else:
        onset = onset_of_nonlinearity(os.path.join(g1.case_dir(a), "series.csv"))
        snaps = localisation_snapshots(os.path.join(g1.case_dir(a), "bands.json"))
        first = next((u for u, loc in snaps if loc), None)
        peak = number(a["shear_displacement_at_first_peak_mm"])
        lines += [f"Engine (Simulation A): onset of nonlinearity at {fmt(onset)} mm, first localised snapshot at "
                  f"{fmt(first)} mm, first peak at {fmt(peak)} mm "
                  f"(snapshots: {', '.join(f'{u:g} mm ' + ('localised' if loc else 'diffuse') for u, loc in snaps)}).", ""]
        if onset is not None and first is not None and peak is not None:
            agrees = first <= peak
            lines += ["Agrees: localisation is seen before the peak, after the stiff rise ends." if agrees and first >= onset else
                      "Agrees that localisation precedes the peak; it is seen before the stiff rise ends." if agrees else
                      "Disagrees: the first localised snapshot comes after the peak.", ""]

    # 2. Peak stress ratio against roughness.
    lines += ["## 2. The peak stress ratio rises with roughness and saturates at the material strength", "",
              f"Paper: the peak rises with R_t and saturates near {PAPER['saturation']}; surfaces B (S_w = 10 D50) and "
              f"E (irregular) mobilise {PAPER['B']} and {PAPER['E']}.", ""]
    if g1 is None or not g1.finished:
        lines += [missing("group-1"), ""]
    else:
        k = g1.key(".rt_d50")
        pts = sorted((number(r[k]), number(r["first_peak_stress_ratio"]), number(r["peak_stress_ratio"])) for r in g1.finished)
        lines += ["| R_t/D50 | first peak | largest |", "|---|---|---|"]
        lines += [f"| {x:g} | {fmt(p)} | {fmt(m)} |" for x, p, m in pts]
        top = [p for _, p, _ in pts if p is not None][-3:]
        sat = sum(top) / len(top) if top else None
        verdict = ("agrees" if sat is not None and abs(sat - PAPER["saturation"]) <= 0.05 else
                   f"disagrees by {fmt(sat - PAPER['saturation'])}" if sat is not None else "n/a")
        rising = [f"{number(r[k]):g}" for r in g1.finished[-3:]
                  if number(r["residual_stress_ratio"]) and number(r["first_peak_stress_ratio"])
                  and number(r["residual_stress_ratio"]) > number(r["first_peak_stress_ratio"])]
        if verdict.startswith("disagrees") and rising:
            verdict += (f" (on R_t/D50 = {', '.join(rising)} the ratio ends above its first peak: it hardens instead of "
                        "softening, which the paper does not report)")
        lines += ["", f"Engine: saturation (mean of the three roughest) {fmt(sat)} against the paper's {PAPER['saturation']}: "
                  f"{verdict}.", "",
                  figure(g1, "sweep_peak.png"), ""]
    for label, name, values in (("B", "group-3", {"sw_d50": 10.0}), ("E", "group-4", {"rt_d50": 0.5, "seed": 5})):
        r = results.get(name)
        row = r.case(**values) if r else None
        if r is not None and row:
            p = number(row["first_peak_stress_ratio"])
            text = (f"first peak {fmt(p)} against the paper's {PAPER[label]}: " +
                    ("agrees." if p is not None and abs(p - PAPER[label]) <= 0.05 else "disagrees."))
        else:
            text = missing(name) if r is None else f"its case has not finished in {name}."
        lines += [f"Surface {label}: " + text, ""]

    panels = [(name, key) for name, key in (("group-1", ".rt_d50"), ("group-2", ".sr_d50"), ("group-3", ".sw_d50"))
              if name in results and results[name].finished]
    if panels:
        lines += [draw_table31(directory, results, panels), ""]

    # 3. Band thickness against roughness.
    lines += ["## 3. The band thickens with roughness, to 8 to 10 D50 where the material strength is mobilised", "",
              "Paper: thin bands on smooth surfaces; about 8 to 10 D50 on surfaces A and C (Figures 3.10, 3.12).", ""]
    if g1 is None or not g1.finished:
        lines += [missing("group-1"), ""]
    else:
        k = g1.key(".rt_d50")
        lines += ["| R_t/D50 | first peak | thickness, column 9 (D50) | thickness, strain (D50) |", "|---|---|---|---|"]
        for r in sorted(g1.finished, key=lambda r: number(r[k])):
            lines.append(f"| {number(r[k]):g} | {fmt(number(r['first_peak_stress_ratio']))} | "
                         f"{fmt(number(r['band_thickness_profile_d50']), 1)} | {fmt(number(r['band_thickness_strain_d50']), 1)} |")
        thick = [number(r["band_thickness_profile_d50"]) for r in g1.finished if number(r["band_thickness_profile_d50"])]
        if thick:
            lo, hi = PAPER["thickness"]
            m = max(thick)
            lines += ["", f"Engine: thickest band {fmt(m, 1)} D50 (column 9); the paper's {lo:g} to {hi:g} D50: " +
                      ("agrees." if lo - 1 <= m <= hi + 1 else "disagrees.")]
        lines += ["", figure(g1, "sweep_thickness.png"), ""]

    # 4. Sample height.
    lines += ["## 4. Below about 40 D50 of sample height the band does not reach full thickness", "",
              "Paper: the band reaches its full thickness (about 7 mm, 10 D50) once the sample is taller than 28 mm "
              "(40 D50) (Figure 3.8).", ""]
    h = results.get("height")
    if h is None or not h.finished:
        lines += [missing("height"), ""]
    else:
        k = h.key(".height")
        lines += ["| height (mm) | height (D50) | thickness, column 9 (D50) | thickness, strain (D50) |", "|---|---|---|---|"]
        for r in sorted(h.finished, key=lambda r: number(r[k])):
            hm = 1e3 * number(r[k])
            with open(os.path.join(h.case_dir(r), "summary.json")) as f:
                d50_mm = 1e3 * json.load(f)["d50_m"]
            lines.append(f"| {hm:g} | {hm / d50_mm:.0f} | {fmt(number(r['band_thickness_profile_d50']), 1)} | "
                         f"{fmt(number(r['band_thickness_strain_d50']), 1)} |")
        pts = []
        for r in sorted(h.finished, key=lambda r: number(r[k])):
            with open(os.path.join(h.case_dir(r), "summary.json")) as f:
                d50_mm = 1e3 * json.load(f)["d50_m"]
            pts.append((1e3 * number(r[k]) / d50_mm, number(r["band_thickness_profile_d50"])))
        tallest = pts[-1][1] if pts else None
        full = next((hd for hd, th in pts if th is not None and tallest and th >= 0.8 * tallest), None)
        if full is not None:
            lines += ["", f"Engine: the column-9 band is within 20 % of the tallest sample's ({fmt(tallest, 1)} D50) from a "
                      f"height of {full:.0f} D50 on; the paper: 40 D50. " +
                      ("Agrees." if abs(full - PAPER["height_d50"]) <= 10 else "Disagrees.")]
        lines += ["", figure(h, "sweep_column9.png"), ""]

    # 5. Orientations.
    lines += ["## 5. Roscoe's solution predicts the S2 orientation best", "",
              "Paper: S2 lies along the surface (theta_b = 0) and theta_R is the closest of the four solutions "
              "(Table 3.2).", ""]
    rows = [(name, r) for name, res in results.items() for r in res.finished]
    if not rows:
        lines += ["No sweep has finished a case yet.", ""]
    else:
        wins = {"theta_C": 0, "theta_R": 0, "theta_V": 0, "theta_A": 0}
        lines += ["| sweep | case | S2 | theta_C | theta_R | theta_V | theta_A | closest |", "|---|---|---|---|---|---|---|---|"]
        for name, r in rows:
            s2 = number(r["s2_theta_deg"])
            th = {t: number(r[t]) for t in wins}
            if s2 is None or any(v is None for v in th.values()):
                continue
            best = min(th, key=lambda t: abs(th[t] - s2))
            wins[best] += 1
            lines.append(f"| {name} | {r['case']} | {s2:.1f} | " + " | ".join(f"{th[t]:.1f}" for t in wins) + f" | {best} |")
        total = sum(wins.values())
        if total:
            lines += ["", "Engine: closest solution in " + ", ".join(f"{t} {n} of {total}" for t, n in wins.items()) + ".",
                      "Agrees." if max(wins, key=wins.get) == "theta_R" else "Disagrees: Roscoe's is not the most often closest."]
        lines.append("")

    lines += ["## Known differences from the paper's model", "",
              "- Contacts: the paper's PFC2D model is reproduced with its unit-thickness disks (forces 1/D50 times those "
              "of disks one D50 thick, disk masses) and Hertz-Mindlin contacts with G = 29 GPa; its rolling resistance "
              "(Wang et al. 2004) is replaced by the EPSD model (Ai et al. 2011) with mu_r = 0.15, calibrated on "
              "Simulation A's peak because the paper gives no value.",
              "- Irregular surfaces (group 4, surfaces E and F): heights, widths and gaps uniform about their means "
              "(core/scene/surface.hpp), not the analytical method of the paper's Chapter 5, so a seed does not give "
              "the paper's surface E.",
              "- Measured surfaces (group 5): three synthetic profiles of a spiked geomembrane texture "
              "(tools/scenes/profiles/make_profiles.py) stand in for the paper's stylus-profilometer traces.",
              "- Band thickness: measured by a stated half-way rule on column 9 and on the strain field "
              "(core/analysis/shear_band.hpp) at the first snapshot past twice the peak displacement; the paper reads "
              "it from the figures.",
              ""]
    path = os.path.join(directory, "REPRODUCTION.md")
    with open(path, "w") as f:
        f.write("\n".join(lines).replace("\n\n\n", "\n\n"))
    print("wrote", path)


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: reproduction.py DIR")
    main(sys.argv[1])
