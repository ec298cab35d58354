"""qmp.batch: a suite of meshes on a Dask cluster, one task per mesh, the rows of ``qmp_bench``.

    import qmp.batch
    rows = qmp.batch.run("meshes/", methods=["mcg", "fc"])             # a local cluster
    rows = qmp.batch.run(files, client="tcp://scheduler:8786")          # a running cluster
"""

import os

from .partition import _FC_ONLY, _FLIPPING, METHODS

MESH_EXTENSIONS = (".off", ".obj", ".ply")


def mesh_files(suite):
    """The mesh files of ``suite``: a folder (searched recursively for .off, .obj and .ply files,
    sorted, as ``qmp_bench`` searches it), a file, or a list of either."""
    if isinstance(suite, (str, os.PathLike)):
        suite = [suite]
    files = []
    for entry in suite:
        entry = os.fspath(entry)
        if os.path.isdir(entry):
            found = []
            for folder, _, names in os.walk(entry):
                found += [os.path.join(folder, n) for n in names if n.lower().endswith(MESH_EXTENSIONS)]
            files += sorted(found)
        else:
            files.append(entry)
    return files


def _parameters_for(method, parameters):
    # the parameters of the suite that apply to this method (fc's only to fc, flipping's to pf and fc)
    drop = set()
    if method != "fc":
        drop |= set(_FC_ONLY) | {"remove_flat_paths"}
    if method in ("mcg", "sc"):
        drop |= set(_FLIPPING)
    if method == "mcg":
        drop.add("min_speed")
    return {k: v for k, v in parameters.items() if k not in drop}


def _deviation(partition, samples_per_quad):
    # as qmp_bench's "deviation" of a method: the paper's surfaces, and the watertight ones
    from .fit import fit

    out = {}
    try:
        m = fit(partition, surface="patches", samples_per_quad=samples_per_quad)
        d = m.deviation
        out = {k: d[k] for k in ("max", "rms", "max_relative", "rms_relative", "samples_per_quad")}
        out["thin_patches"] = sum(min(p["rows"], p["cols"]) <= 2 for p in d["patches"])
        out["ms"] = m.ms
        out["continuity"] = m.continuity
    except Exception as e:  # a fit that fails is reported, as qmp_bench does
        out["error"] = str(e)
    try:
        w = fit(partition, surface="watertight", samples_per_quad=samples_per_quad)
        out["watertight"] = {
            "max_relative": w.deviation["max_relative"],
            "rms_relative": w.deviation["rms_relative"],
            "ms": w.ms,
            "continuity": w.continuity,
        }
    except Exception as e:
        out["watertight"] = {"error": str(e)}
    return out


def run_mesh(path, methods=METHODS, fit=False, fit_samples=8, **parameters):
    """The rows of one mesh, one per method (what a task of ``run`` computes). A mesh that cannot
    be read gives one row with its ``error``; a method that fails, its row with its ``error``."""
    from . import _arrays
    from .partition import partition

    head = {"mesh": os.fspath(path), "file": os.fspath(path)}
    try:
        mesh = _arrays.read_mesh(path)
    except (OSError, ValueError, MemoryError) as e:
        return [dict(head, error=str(e))]
    head["vertices"] = mesh.number_of_vertices
    head["faces"] = mesh.number_of_faces
    rows = []
    for method in methods:
        row = dict(head, method=method)
        try:
            p = partition(mesh, method=method, **_parameters_for(method, parameters))
        except Exception as e:
            rows.append(dict(row, error=str(e)))
            continue
        s = p.statistics
        row["extraordinary_vertices"] = s.extraordinary_vertices
        row.update(
            patches=s.patches,
            t_junctions=s.t_junctions,
            plus_junctions=s.plus_junctions,
            paths=s.paths,
            cut_paths=s.cut_paths,
            traced_edges=s.traced_edges,
            cost=s.cost,
            feature_coverage=s.feature_coverage,
            feature_edges=s.feature_edges,
            covered_feature_edges=s.covered_feature_edges,
            valid=True,  # checked before it was returned
        )
        if method in ("pf", "fc"):
            row["flip_iterations"] = p.flips["iterations"]
            row["flip_candidates_evaluated"] = p.flips["candidates_evaluated"]
        if p.removal is not None:
            row["removed_paths"] = p.removal["removed"]
        row["ms"] = sum(p.timings_ms.values())
        if fit:
            row["deviation"] = _deviation(p, fit_samples)
        rows.append(row)
    return rows


def run(files, methods=METHODS, fit=False, client=None, frame=None, fit_samples=8, **parameters):
    """Partitions every mesh of ``files`` with every method of ``methods`` on a Dask cluster, one
    task per mesh, and returns one row per mesh and method with what ``qmp_bench --format json``
    reports for them (``mesh``, ``vertices``, ``faces``, ``extraordinary_vertices``, ``method``,
    ``patches``, ``t_junctions``, ``plus_junctions``, ``paths``, ``cut_paths``, ``traced_edges``,
    ``cost`` (G_W), ``feature_coverage``, ``feature_edges``, ``covered_feature_edges``, ``valid``,
    ``ms``, ``flip_iterations``, ``flip_candidates_evaluated``, ``removed_paths``; with ``fit``,
    ``deviation``), so that the same suite gives the same table from either.

    A mesh that fails (unreadable, invalid, a worker lost) has its ``error`` in its row; the
    others are kept.

    Args:
        files: a folder (searched recursively for .off, .obj, .ply), a file, or a list of either.
        methods (sequence of str): among "mcg", "sc", "pf", "fc"; default all four.
        fit (bool): also fit B-spline surfaces (the paper's and the watertight ones) and report
            their deviation and continuity, as qmp_bench does; default False.
        client: a ``dask.distributed.Client``, or a scheduler address ("tcp://host:8786"), or
            None (default): a ``LocalCluster`` on this machine, closed at the end.
        frame (bool or None): return a pandas DataFrame; default None: a DataFrame where pandas
            is installed, else a list of dict.
        fit_samples (int): samples per quad along u and v for the deviation; default 8.
        **parameters: the parameters of ``qmp.partition`` (alpha, epsilon, rho, tau, ...), each
            given to the methods it applies to.

    Returns:
        list of dict, or pandas.DataFrame: the rows, in the order of the files and the methods.
    """
    from distributed import Client, LocalCluster

    for m in methods:
        if m not in METHODS:
            raise ValueError(f"unknown method {m!r} (available: mcg, sc, pf, fc)")
    paths = mesh_files(files)
    own_client = own_cluster = None
    if client is None:
        own_cluster = LocalCluster(threads_per_worker=1, dashboard_address=None)
        own_client = client = Client(own_cluster)
    elif isinstance(client, str):
        own_client = client = Client(client)
    try:
        futures = [
            client.submit(run_mesh, p, list(methods), fit, fit_samples, pure=False, **parameters)
            for p in paths
        ]
        rows = []
        for path, future in zip(paths, futures):
            try:
                rows += future.result()
            except Exception as e:  # the worker was lost, or the task could not run
                rows.append({"mesh": path, "file": path, "error": f"{type(e).__name__}: {e}"})
    finally:
        if own_client is not None:
            own_client.close()
        if own_cluster is not None:
            own_cluster.close()
    if frame is None:
        try:
            import pandas  # noqa: F401

            frame = True
        except ImportError:
            frame = False
    if frame:
        import pandas

        return pandas.DataFrame(rows)
    return rows
