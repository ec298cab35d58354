"""The Python call against the C++ call (doc/python.md, "Overhead").

    PYTHONPATH=build/python /usr/bin/python3 python/benchmarks/overhead.py MESH [--repeat N]

For each method, ``qmp.partition(V, F)`` from arrays is timed whole, alternated with the two
calls of the compiled core that do the library's work for it: building the mesh from the arrays
(``_qmp.mesh_from_arrays``: the soup validation and the halfedge mesh, as ``read_quad_mesh``
does after parsing) and ``_qmp.partition`` (the staged algorithm, its stages, labels, the tool's
checker, path costs), whose results stay in C++. The difference is what the Python layer adds:
the argument checks, the results made numpy arrays and Python objects. Times are the process's
CPU time (the work is single-threaded: the figure does not move with the load that other
processes put on a shared machine), results freed outside the timed part, after one untimed run;
medians of N runs.
"""

import argparse
import statistics
import time

import qmp
from qmp import _qmp
from qmp._arrays import _faces, _vertices
from qmp.partition import DEFAULTS, _options


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("mesh")
    parser.add_argument("--repeat", type=int, default=7)
    parser.add_argument("--methods", default="mcg,fc")
    a = parser.parse_args()
    V, F = qmp.read(a.mesh)
    print(f"{a.mesh}: {len(F)} quads, medians of {a.repeat} runs, CPU ms")
    print("| method | Python call | C++ (mesh from arrays + partition) | overhead |")
    print("|---|---|---|---|")
    for method in a.methods.split(","):
        python, cpp = [], []
        options = _options(method, dict(DEFAULTS))
        qmp.partition(V, F, method=method)  # a first run, not timed: the allocator's first use of this size
        for _ in range(a.repeat):
            t = time.process_time()
            p = qmp.partition(V, F, method=method)
            python.append((time.process_time() - t) * 1e3)
            del p
            t = time.process_time()
            r = _qmp.partition(_qmp.mesh_from_arrays(_vertices(V), _faces(F, len(V))), method, options, False)
            cpp.append((time.process_time() - t) * 1e3)
            del r
        p, c = statistics.median(python), statistics.median(cpp)
        print(f"| {method} | {p:.1f} | {c:.1f} | {100 * (p - c) / c:+.1f} % |")


if __name__ == "__main__":
    main()
