"""Partitions a quad mesh, fits watertight B-spline surfaces and exports them to STEP.

    python3 examples/python/fit_and_export.py MESH OUT.step
"""

import sys

import qmp


def main(mesh, step):
    V, F = qmp.read(mesh)
    p = qmp.partition(V, F, method="fc")
    model = qmp.fit(V, F, p, surface="watertight")
    d, c = model.deviation, model.continuity
    print(f"{p.statistics.patches} surfaces, deviation max {d['max_relative']:.2e} rms {d['rms_relative']:.2e} "
          f"of the diagonal, gaps {c['max_gap']:.1e}, smooth normal jumps {c['max_normal_jump_smooth']:.2f} deg")
    summary = model.to_step(step)
    print(f"wrote {step}: {summary['faces']} faces, {summary['edges']} edges, {summary['solids']} solids, "
          f"{'valid' if summary['valid'] else 'INVALID'}")


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(*sys.argv[1:])
