"""Partitions a quad mesh with every method and plots the patch and T-junction counts per method.

    python3 examples/python/partition_and_plot.py MESH [PLOT.png]
"""

import sys

import matplotlib

matplotlib.use("Agg")  # no display needed: the plot goes to a file
import matplotlib.pyplot as plt

import qmp


def main(mesh, plot="patches.png"):
    V, F = qmp.read(mesh)
    print(f"{mesh}: {len(V)} vertices, {len(F)} quads")
    counts = {}
    for method in qmp.METHODS:
        p = qmp.partition(V, F, method=method)
        s = p.statistics
        counts[method] = (s.patches, s.t_junctions)
        print(f"  {method:4} {s.patches:5} patches {s.t_junctions:5} T-junctions  G_W {s.cost:10.2f}  "
              f"feature coverage {s.feature_coverage:.3f}  ({p.ms:.0f} ms)")
    figure, axes = plt.subplots(figsize=(6, 3.5))
    x = range(len(counts))
    axes.bar([i - 0.2 for i in x], [c[0] for c in counts.values()], width=0.4, label="patches")
    axes.bar([i + 0.2 for i in x], [c[1] for c in counts.values()], width=0.4, label="T-junctions")
    axes.set_xticks(list(x), list(counts))
    axes.set_title(mesh)
    axes.legend()
    figure.tight_layout()
    figure.savefig(plot, dpi=120)
    print(f"wrote {plot}")


if __name__ == "__main__":
    if len(sys.argv) not in (2, 3):
        sys.exit(__doc__)
    main(*sys.argv[1:])
