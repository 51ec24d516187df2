#!/usr/bin/python3
"""Writes the three synthetic 'measured' surface profiles of sweep group 5.

No stylus-profilometer traces of coextruded geomembranes (the paper's Group 5) are available
here, so these stand in for them: a flat sheet carrying isolated triangular asperities, the
texture of a coextruded (spiked) geomembrane. Along the 88 mm rough section of the box:

  gaps between asperities   exponential, mean `spacing` mm (at least 0.1 mm)
  asperity base width       uniform in [0.5, 1.5] x `width` mm
  asperity height           lognormal, median `height` mm, log-standard deviation 0.4
  apex position             uniform in [0.3, 0.7] of the base

Each profile is x,y in metres (the format the scene key interface_shear.surface.profile reads,
docs/reference/scene-keys.md), the sheet at y = 0, seeded and reproducible: rerunning this
script rewrites the same files.
"""
import math
import os
import random

PROFILES = {
    # name: (height mm, width mm, spacing mm, seed)
    "geomembrane-low": (0.20, 0.6, 2.0, 11),
    "geomembrane-medium": (0.45, 0.8, 1.5, 12),
    "geomembrane-high": (0.80, 1.0, 1.0, 13),
}
LENGTH_MM = 88.0


def profile(height, width, spacing, seed):
    rng = random.Random(seed)
    pts = [(0.0, 0.0)]
    x = 0.0
    while True:
        x += max(0.1, rng.expovariate(1.0 / spacing))
        w = width * rng.uniform(0.5, 1.5)
        if x + w > LENGTH_MM:
            break
        h = height * math.exp(rng.gauss(0.0, 0.4))
        apex = rng.uniform(0.3, 0.7)
        pts += [(x, 0.0), (x + apex * w, h), (x + w, 0.0)]
        x += w
    pts.append((LENGTH_MM, 0.0))
    return pts


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    for name, (height, width, spacing, seed) in PROFILES.items():
        pts = profile(height, width, spacing, seed)
        with open(os.path.join(here, name + ".csv"), "w") as f:
            f.write("x,y\n")
            for x, y in pts:
                f.write(f"{x * 1e-3:.6e},{y * 1e-3:.6e}\n")
        peaks = [y for _, y in pts if y > 0]
        print(f"{name}: {len(peaks)} asperities, mean height {sum(peaks) / len(peaks):.3f} mm, "
              f"highest {max(peaks):.3f} mm")


if __name__ == "__main__":
    main()
