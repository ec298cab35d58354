"""Partitions every mesh of a folder with every method on a Dask cluster and writes the table.

    python3 examples/python/batch_folder.py FOLDER OUT.csv [SCHEDULER_ADDRESS]

Without an address, a local cluster on this machine; with one (tcp://head:8786), that cluster.
"""

import sys

import qmp.batch


def main(folder, out, address=None):
    rows = qmp.batch.run(folder, methods=["mcg", "sc", "pf", "fc"], client=address, frame=True)
    rows.to_csv(out, index=False)
    failed = rows["error"].notna().sum() if "error" in rows else 0
    print(f"wrote {out}: {len(rows)} rows, {failed} failed")
    print(rows[["mesh", "method", "patches", "t_junctions", "cost", "feature_coverage"]].to_string(index=False))


if __name__ == "__main__":
    if len(sys.argv) not in (3, 4):
        sys.exit(__doc__)
    main(*sys.argv[1:])
