#!/usr/bin/env python3
"""Writes the circle-in-the-square CSVs used by the `ftskill fam` CLI tests (Carpenter et al. 1992):
a circle of area 1/2 centred in the unit square, label 1 inside, 0 outside.
  circle_train_100.csv  100 uniform random points (random.seed(1992))
  circle_test_grid.csv  a 50 x 50 grid of cell centres
Run from this folder: python3 make_circle.py"""
import math
import random

R2 = 1.0 / (2.0 * math.pi)


def label(x, y):
    return 1 if (x - 0.5) ** 2 + (y - 0.5) ** 2 < R2 else 0


random.seed(1992)
with open("circle_train_100.csv", "w") as f:
    f.write("# x,y,label: circle-in-the-square training set, 100 random points\n")
    for _ in range(100):
        x, y = random.random(), random.random()
        f.write(f"{x:.6f},{y:.6f},{label(x, y)}\n")
with open("circle_test_grid.csv", "w") as f:
    f.write("# x,y,label: circle-in-the-square test grid, 50 x 50 cell centres\n")
    for i in range(50):
        for j in range(50):
            x, y = (i + 0.5) / 50, (j + 0.5) / 50
            f.write(f"{x:.4f},{y:.4f},{label(x, y)}\n")
