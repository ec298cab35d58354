/// \file remove_flat_paths.h
/// \ingroup PkgQmpRemoval
/// Flat path removal (paper, section 5, "Removal of Flat Paths"), with the boundary smoothness
/// criterion.
///
/// Paths whose cost F(W) exceeds eta (default 0: paths that are mostly flat) are removed, the
/// costliest first. A removal is the PF operation at the first vertex after the path's feature-curve
/// part (the whole path for an ordinary one): the path loses its edges, and the paths that had
/// stopped on it are resumed by motorcycle tracing, so that none is left dangling. The removal is
/// refused, before it is applied, by the boundary smoothness criterion (default on, P = 25 degrees)
/// if at the first or at the last edge of the removed part the two boundary edges beside it, which
/// become one side of the merged patch, meet at an angle above P (a kink: geometry of the mesh
/// alone, so it is tested first). Applied, it is undone if
///  - G_W is then higher than before;
///  - a region next to the change is no longer an m x n grid disk. This covers the paper's rule
///    that no two consecutive edges at an extraordinary vertex be removed: that would leave three
///    faces of one patch around it, a concave corner.
/// Every path is tried once, in order of decreasing cost at the time it is tried. Feature-curve
/// edges are never removed, nor cut paths (they keep regions disks).
///
/// The remover is `internal::Flat_path_remover` (internal/Flat_path_remover.h), which applies and
/// undoes its removals with path flipping's PF operation and tests the kinks itself
/// (`internal::boundary_kink()`, on the mesh's points and the angle `smooth_angle` of its
/// parameters); `Motorcycle_graph::remove_flat_paths()` runs it. `Motorcycle_graph::remove_paths_if()`
/// runs it with another judge in place of G_W and eta (`internal::Removal_judge`): the tolerance
/// layout of the B-spline module (qmp/bspline/tolerance_layout.h) keeps a removal by the deviation
/// of the fitted surfaces. Its statistics are
/// `Removal_statistics` (partition_types.h).
#ifndef QMP_REMOVE_FLAT_PATHS_H
#define QMP_REMOVE_FLAT_PATHS_H

#include <qmp/internal/Flat_path_remover.h>
#include <qmp/partition_types.h>

#endif  // QMP_REMOVE_FLAT_PATHS_H
