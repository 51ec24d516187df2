#!/usr/bin/env python3
"""Writes settling-particles.csv: 308 disks (diameters uniform in 0.5-1.0 mm, seed 2026) on a
loose square grid above the saw-tooth floor of settling.toml. Rerun to regenerate the file."""
import random

random.seed(2026)
rows = ["id,x,y,radius,material"]
pid = 1
for j in range(11):
    for i in range(28):
        r = random.uniform(0.25e-3, 0.5e-3)
        x = 0.6e-3 + i * 1.05e-3 + random.uniform(-0.02e-3, 0.02e-3)
        y = 2.0e-3 + j * 1.05e-3
        rows.append(f"{pid},{x:.6e},{y:.6e},{r:.6e},sand")
        pid += 1
with open("settling-particles.csv", "w") as f:
    f.write("\n".join(rows) + "\n")
