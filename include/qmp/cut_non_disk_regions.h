/// \file cut_non_disk_regions.h
/// \ingroup PkgQmpCut
/// Cutting the regions that tracing leaves as non-disks.
///
/// The motorcycle graph of a mesh with handles, or with a border loop that no extraordinary vertex
/// touches, can leave regions that are annuli, closed tori (a mesh with no extraordinary vertex), or
/// disks whose boundary touches itself at a vertex. Such a region has no grid structure and cannot
/// carry a tensor-product surface. Each is cut by extra straight paths from regular seeds, traced in
/// both directions by the rules of the motorcycle graph against the paths already there, until every
/// region is an m x n grid disk.
///
/// Greedy: for a bad region, candidate cuts are tried in a canonical order (first the lines through
/// the vertices where the region touches itself or turns concave, then every interior vertex by
/// lexicographic order of its point, along each of its two lines, then single lines into the region
/// from its boundary); the first cut that lowers the region's defect
/// (`internal::Region_shape::defect()`: topology first, then the vertices where the region touches
/// itself) is kept, the others are undone. A cylinder needs two lines across (one leaves a patch
/// touching itself along the line), a torus a loop and then lines across.
///
/// A region that touches itself along a seam (the line of the first cut across an annulus, with the
/// region on both sides) is tried first with the line parallel to the seam through the vertex
/// farthest from it on a line round the region (`internal::Region_cutter::seam_halving_cut()`):
/// two patches of about the same size, at the same places on a midpoint refinement. The greedy
/// order would try the lines through every seam vertex first (each leaves two regions that touch
/// themselves) and then keep a line one quad beside the seam: a strip of width one, found after
/// about twice the seam's length of floods of the whole region.
///
/// Cost: the regions to analyse are found from the boundary loops of the paths
/// (`internal::regions_to_analyse()`): a loop with four convex corners and nothing else is a grid disk
/// without visiting its faces, so a partition whose regions are all grid disks costs its paths and one
/// pass over the vertices, not the faces of the mesh.
///
/// The cutter is `internal::cut_non_disk_regions()` (internal/Region_cutter.h), with the canonical
/// orders of the mesh's points (`internal::cut_non_disk_regions_in_point_order()`), run by
/// `Motorcycle_graph::cut_non_disk_regions()`.
#ifndef QMP_CUT_NON_DISK_REGIONS_H
#define QMP_CUT_NON_DISK_REGIONS_H

#include <qmp/internal/Region_cutter.h>

#endif  // QMP_CUT_NON_DISK_REGIONS_H
