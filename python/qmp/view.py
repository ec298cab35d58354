"""qmp.view: the offline viewer's page of a partition or a fit."""

import os

from .fit import Model
from .partition import Partition


def view(result, path=None):
    """The offline HTML viewer's page (doc/viewer.md) of a partition (its paths coloured by cost,
    feature curves, extraordinary vertices, T-junctions, stage by stage with ``stages=True``) or of
    a fitted model (the surfaces coloured by their deviation): one self-contained file that any
    browser opens offline, the same page as ``qmp partition --html`` and ``qmp fit --html``.

    Args:
        result (Partition or Model): what to show.
        path (str or os.PathLike or None): where to write the page; None (default) returns it.

    Returns:
        str: the page when ``path`` is None, else ``path``.
    """
    if not isinstance(result, (Partition, Model)):
        raise TypeError(f"view shows a qmp.Partition or a qmp.Model, not {type(result).__name__}")
    page = result.html()
    if path is None:
        return page
    path = os.fspath(path)
    with open(path, "w", encoding="utf-8") as out:
        out.write(page)
    return path
