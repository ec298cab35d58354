"""The exceptions of qmp, with the library's messages.

The library names the first offending element of an invalid input ("face 12 refers to vertex 99,
but there are only 50 vertices (0 to 49)"); the exception keeps it as ``element`` ("mesh",
"vertex", "face", "edge" or "file") and ``index`` (0-based, in the order of the arrays or the
file; for "file", the line or record).
"""


class InvalidMeshError(ValueError):
    """The input is not a mesh qmp can partition: not a pure quad mesh, non-manifold, badly
    oriented, a coordinate that is not finite, empty, or an array of the wrong shape or dtype.

    Attributes:
        element (str): "mesh", "vertex", "face", "edge" or "file".
        index (int): the offending element's index (0-based), or the file's line or record.
    """

    def __init__(self, message, element="mesh", index=0):
        super().__init__(message)
        self.element = element
        self.index = index


class MeshFileError(InvalidMeshError, OSError):
    """A mesh file that cannot be read or parsed (its message gives the file, the line and what was
    expected). Both an ``OSError`` and an ``InvalidMeshError``: ``except OSError`` catches every
    failure of a file, ``except ValueError`` every bad input."""

    def __init__(self, message, element="file", index=0):
        InvalidMeshError.__init__(self, message, element, index)


class PartitionError(RuntimeError):
    """The library could not make a valid structured partition (it never returns an invalid one),
    or a fit found a patch that is not a grid of quads."""
