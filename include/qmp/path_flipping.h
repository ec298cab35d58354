/// \file path_flipping.h
/// \ingroup PkgQmpFlipping
/// Path flipping (paper, section 4.2): local changes of the blocking relations at junctions.
///
/// The PF operation at the k-th vertex v_k (k >= 1) of a path W = <v_0, ..., v_m> whose end vertex is
/// not extraordinary truncates W to <v_0, ..., v_k> and resumes the particles of the paths that had
/// stopped on the removed part {v_k, ..., v_m}, under the same rules and speeds, until they stop
/// again. The truncated end does not block (the paper's "infinitesimally truncated" end, Fig. 6):
/// a path that had stopped at v_k may now pass through it, and W then ends on it.
///
/// Resuming a particle replays its last step: a particle that stopped at a vertex crosses its last
/// edge again, arriving at the same time, so that simultaneous arrivals, head-on meetings and the
/// right-hand rule are decided again among the freed particles; a particle that stopped inside an
/// edge the other particle kept re-enters that edge. The paths that are not freed are complete and
/// block wherever they are. This covers every junction of the paper: a T or + junction at an
/// intermediate vertex (two freed paths colliding head-on at v_k collide again and stay), the
/// coincident T at the end vertex (k = m: the others meet again without W), and four paths meeting at
/// the end vertex, where the three others all stop again: a no-op.
///
/// The engine is `internal::Path_flipper` (internal/Path_flipper.h), run by
/// `Motorcycle_graph::flip_paths()` and `Motorcycle_graph::flip()`; the public types (`Flip_search`,
/// `Flip_step`, `Flip_statistics`) are in partition_types.h.
///
/// Greedy search (the paper's choice) enumerates every PF operation at every junction, evaluates
/// each by applying it locally (only the truncated tail and the freed paths change, and only they are
/// re-traced and re-costed) and undoing it, applies the one that lowers G_W most, and repeats until
/// none lowers it. Between two applied operations only the operations near what the last one
/// changed are listed and evaluated again (those on the paths it changed, at the vertices where a
/// path's end came or went, and those whose cached evaluation it read), so that a step costs what
/// it changed rather than the whole partition; the order of the others, and so the result, is that
/// of enumerating them all again. Random search tries operations in a seeded random order and
/// keeps the first that lowers G_W. Either way G_W never rises, and an operation whose result would not be a structured
/// partition (checked on the regions it touched) is not applied.
#ifndef QMP_PATH_FLIPPING_H
#define QMP_PATH_FLIPPING_H

#include <qmp/internal/Path_flipper.h>
#include <qmp/partition_types.h>

#endif  // QMP_PATH_FLIPPING_H
