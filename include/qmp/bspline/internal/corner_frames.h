// Step 6 of the watertight fitting (qmp/bspline/fit_watertight.h), at the patch corners: proper
// corner frames. A patch's corner frame (its two side tangents there) must turn like the mesh (u x
// v along the normal of the patch's corner quad, or the junction's prescribed plane) by at least
// `min_cross_angle`: otherwise the surface folds over within the corner's edges (a reflex or nearly
// flat corner quad, its one-sided differences running along the mesh edges). At a junction with
// such a corner, the chain end tangents of the free sides (smooth inner chains) are turned about
// the normal so that every corner there turns by 30 to 150 degrees, by one common shift of the
// corner angles between the tangents that stay (feature and border chains); the chain curves are
// built after this, so both patches of a chain still share its curve.
#ifndef QMP_BSPLINE_INTERNAL_CORNER_FRAMES_H
#define QMP_BSPLINE_INTERNAL_CORNER_FRAMES_H

#include <qmp/bspline/Watertight_model.h>
#include <qmp/bspline/internal/chain_tangents.h>
#include <qmp/bspline/internal/watertight_frame.h>
#include <qmp/partition_layout.h>
#include <boost/math/constants/constants.hpp>

#include <CGAL/boost/graph/helpers.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <map>
#include <vector>

namespace qmp {
namespace bspline {
namespace internal {

// Turns the chain end tangents (`tangents`) at every junction with an improper patch corner.
template <typename FaceGraph, typename VIM>
class Corner_frames {
 public:
  using Vertex = typename boost::graph_traits<FaceGraph>::vertex_descriptor;

  Corner_frames(const FaceGraph& g, VIM vim, const Partition_layout<FaceGraph>& layout, const Watertight_model& model,
                const Watertight_frame& frame, const std::vector<Vertex>& vertex_of, Chain_tangents& tangents)
      : g(g),
        vim(vim),
        layout(layout),
        model(model),
        frame(frame),
        P(frame.points),
        vertex_of(vertex_of),
        d0(tangents.start),
        d1(tangents.end) {}

  void run() {
    std::map<std::size_t, std::vector<Corner_ref>> corners_at;
    for (std::size_t p = 0; p < model.patches.size(); ++p)
      for (int k = 0; k < 4; ++k) corners_at[model.patches[p].corners[k]].push_back({p, k});
    for (const auto& entry : corners_at) turn_junction(entry.first, entry.second);
  }

 private:
  struct Corner_ref {
    std::size_t patch;
    int corner;
  };
  // A chain tangent end of a corner, with the sign that makes it point along +u or +v (or, once
  // ordered around the junction, away from it).
  struct End_ref {
    Point_3* d;
    double sign;
    std::size_t chain;
  };
  // A run of corners around a junction, as the segments between its fixed ends need it.
  struct Corner_run {
    std::size_t v;
    const std::vector<Corner_ref>* cs;
    std::vector<std::size_t> run;
    std::vector<End_ref> ends;
    std::vector<double> gap;
    std::vector<char> fixed;
    std::size_t start;
    bool local;
    Point_3 normal;
  };

  static constexpr double lo = min_cross_angle;
  const double two_pi = 2 * boost::math::constants::pi<double>();

  // The chain tangent ends of a corner (u side first), with the sign that makes them point
  // along +u and +v.
  void corner_ends(const Corner_ref& c, End_ref& eu, End_ref& ev) const {
    Corner_tangent tu{}, tv{};
    corner_tangents(model.patches[c.patch], c.corner, tu, tv);
    eu = End_ref{&(tu.end ? d1 : d0)[tu.chain], tu.sign, tu.chain};
    ev = End_ref{&(tv.end ? d1 : d0)[tv.chain], tv.sign, tv.chain};
  }

  // The normal a corner turns about: the prescribed plane's, else its corner quad's.
  Point_3 corner_normal(const Corner_ref& c, std::size_t v) const {
    if (frame.plane[v].squaredNorm() > 0) return frame.plane[v];
    const Patch_grid<FaceGraph>& grid = layout.grids[c.patch];
    const int i = c.corner == 0 || c.corner == 3 ? 0 : grid.cols - 1;
    const int j = c.corner < 2 ? 0 : grid.rows - 1;
    auto at = [&](int a, int b) -> const Point_3& { return P[get(vim, grid.vertex(a, b))]; };
    Point_3 nq = internal::quad_normal(at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1));
    if (!(nq.norm() > 0)) nq = frame.normals[v];
    return nq.norm() > 0 ? Point_3(nq.normalized()) : nq;
  }

  bool improper(const Corner_ref& c, std::size_t v) const {
    End_ref eu{}, ev{};
    corner_ends(c, eu, ev);
    const Point_3 tu = eu.sign * *eu.d, tv = ev.sign * *ev.d, nq = corner_normal(c, v);
    return !(tu.cross(tv).dot(nq) >= std::sin(internal::min_cross_angle) * 0.999 * tu.norm() * tv.norm());
  }

  // A smooth inner chain, whose end tangent may turn.
  bool free_end(const End_ref& e) const { return !model.chains[e.chain].feature && !model.chains[e.chain].on_border(); }

  // The corners at junction v, in runs around it.
  void turn_junction(std::size_t v, const std::vector<Corner_ref>& cs) {
    bool any = false;
    for (const Corner_ref& c : cs) any = any || improper(c, v);
    if (!any) return;
    Point_3 normal = frame.plane[v];
    if (!(normal.squaredNorm() > 0)) {
      normal = Point_3::Zero();
      for (const Corner_ref& c : cs) normal += corner_normal(c, v);
      if (!(normal.norm() > 0)) return;
      normal.normalize();
    }
    // The corners in counter-clockwise order: the next corner's u end is this one's v end.
    // In directions away from v (signs `away`), counter-clockwise: corners 0 and 2 turn from
    // their u side to their v side, corners 1 and 3 from v to u.
    const std::size_t k = cs.size();
    std::vector<End_ref> eu(k), ev(k);
    for (std::size_t i = 0; i < k; ++i) {
      End_ref a{}, b{};
      corner_ends(cs[i], a, b);
      a.sign = a.d == &d0[a.chain] ? 1.0 : -1.0;
      b.sign = b.d == &d0[b.chain] ? 1.0 : -1.0;
      if (cs[i].corner % 2 == 0)
        eu[i] = a, ev[i] = b;
      else
        eu[i] = b, ev[i] = a;
    }
    std::vector<int> next(k, -1), previous(k, -1);
    for (std::size_t i = 0; i < k; ++i)
      for (std::size_t j = 0; j < k; ++j)
        if (i != j && ev[i].d == eu[j].d) next[i] = static_cast<int>(j), previous[j] = static_cast<int>(i);
    std::vector<char> done(k, 0);
    for (std::size_t first = 0; first < k; ++first) {
      if (done[first]) continue;
      // A run of corners: a closed cycle, or an open one (a T-junction, the border) from a
      // corner without a previous one.
      std::size_t s0 = first;
      for (std::size_t step = 0; step < k && previous[s0] >= 0 && static_cast<std::size_t>(previous[s0]) != first;
           ++step)
        s0 = previous[s0];
      std::vector<std::size_t> run;
      for (int c = static_cast<int>(s0); c >= 0 && !done[c]; c = next[c]) {
        done[c] = 1;
        run.push_back(c);
      }
      bool closed = next[run.back()] == static_cast<int>(run.front());
      turn_run(v, cs, normal, eu, ev, run, closed);
    }
  }

  // The turns of one run of corners `run` (indices into `cs`, `eu`, `ev`) around v.
  void turn_run(std::size_t v, const std::vector<Corner_ref>& cs, const Point_3& normal, const std::vector<End_ref>& eu,
                const std::vector<End_ref>& ev, const std::vector<std::size_t>& run, bool closed) {
    // The run's ends: u end of each corner, then the v end of the last (open runs).
    std::vector<End_ref> ends;
    for (std::size_t c : run) ends.push_back(eu[c]);
    if (!closed) ends.push_back(ev[run.back()]);
    Point_3 e1 = internal::project_out(ends[0].sign * *ends[0].d, normal);
    if (!(e1.norm() > 0)) return;
    e1.normalize();
    const Point_3 e2 = normal.cross(e1);
    std::vector<double> phi;
    for (const End_ref& e : ends) {
      const Point_3 d = e.sign * *e.d;
      phi.push_back(std::atan2(d.dot(e2), d.dot(e1)));
    }
    std::vector<double> gap;
    double total = 0;
    for (std::size_t i = 0; i < run.size(); ++i) {
      const double to = closed && i + 1 == run.size() ? phi[0] : phi[i + 1];
      gap.push_back(std::fmod(to - phi[i] + 2 * two_pi, two_pi));
      total += gap.back();
    }
    const bool t_junction = !closed && !CGAL::is_border(vertex_of[v], g) && ends.front().d != ends.back().d &&
                            (free_end(ends.front()) || free_end(ends.back()));
    {
      // An inverted corner (u x v against the normal, its side tangents swapped) shows as a
      // turn of over pi: taken as the negative turn that it is, largest first, until the
      // turns around v make at most one turn. The bounds then turn it back.
      std::vector<std::size_t> order(gap.size());
      for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
      std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return gap[a] > gap[b]; });
      for (std::size_t i : order) {
        if (total < two_pi + (closed ? 1e-6 : 0.0) || gap[i] <= 0.5 * two_pi) break;
        gap[i] -= two_pi;
        total -= two_pi;
      }
    }
    if (t_junction && total < two_pi) {
      // A T-junction: the patch whose side runs through v closes the turn, its side may bend
      // there by half the angle limit.
      gap.push_back(two_pi - total);
      total = two_pi;
      closed = true;
    }
    if (closed && std::abs(total - two_pi) > 1e-6) return;  // not one turn around v
    // Fixed directions: feature and border chains, the ends of an open run; between two
    // fixed ones, the gaps keep their sum and are brought into their bounds by one shift.
    std::vector<char> fixed(ends.size(), 0);
    for (std::size_t i = 0; i < ends.size(); ++i) fixed[i] = !free_end(ends[i]);
    if (!closed && !fixed.empty()) fixed.front() = fixed.back() = 1;  // (never empty: GCC 12 cannot tell)
    std::size_t start = 0;
    while (start < ends.size() && !fixed[start]) ++start;
    if (start == ends.size()) start = 0;  // all free: keep the first end's direction
    const std::size_t g_count = gap.size(), e_count = ends.size();
    std::size_t fixed_count = 0;
    for (char f : fixed) fixed_count += f ? 1 : 0;
    // Between two fixed ends (a feature curve through v, the border) the corners lie on one
    // side of it: they turn in the plane of their own corner quads, not in the junction's
    // mean plane, which is far from both sides of a sharp feature (their tangents turned in
    // it leave the corners inverted in their own planes).
    const bool local = fixed_count >= 2;
    for (std::size_t i0 = 0; i0 < g_count;) {
      // The gaps from fixed end (start + i0) to the next fixed end.
      std::size_t i1 = i0 + 1;
      while (i1 < g_count && !fixed[(start + i1) % e_count]) ++i1;
      if (!closed && start + i1 > g_count) break;
      const std::size_t first_gap = i0;
      i0 = i1;
      turn_segment(Corner_run{v, &cs, run, ends, gap, fixed, start, local, normal}, first_gap, i1);
    }
  }

  // The corners between fixed end (start + first_gap) and the next fixed end (start + i1),
  // turned in the junction's plane or (`local`) in the plane of their own corner quads.
  void turn_segment(const Corner_run& cr, std::size_t first_gap, std::size_t i1) {
    const std::size_t v = cr.v;
    const std::vector<Corner_ref>& cs = *cr.cs;
    const std::vector<std::size_t>& run = cr.run;
    const std::vector<End_ref>& ends = cr.ends;
    const std::vector<double>& gap = cr.gap;
    const std::vector<char>& fixed = cr.fixed;
    const std::size_t start = cr.start, g_count = gap.size(), e_count = ends.size();
    const bool local = cr.local;
    const Point_3& normal = cr.normal;
    Point_3 plane = normal;
    if (local) {
      Point_3 sum_normal = Point_3::Zero();
      for (std::size_t i = first_gap; i < i1; ++i) {
        const std::size_t q = (start + i) % g_count;
        if (q < run.size()) sum_normal += corner_normal(cs[run[q]], v);
      }
      if (sum_normal.norm() > 0) plane = sum_normal.normalized();
    }
    Point_3 f1 =
        internal::project_out(ends[(start + first_gap) % e_count].sign * *ends[(start + first_gap) % e_count].d, plane);
    if (!(f1.norm() > 0)) return;
    f1.normalize();
    const Point_3 f2 = plane.cross(f1);
    std::vector<double> seg_phi, seg_gap;
    for (std::size_t i = first_gap; i <= i1; ++i) {
      const End_ref& e = ends[(start + i) % e_count];
      const Point_3 d = e.sign * *e.d;
      seg_phi.push_back(std::atan2(d.dot(f2), d.dot(f1)));
    }
    double sum = 0, seg_sum = 0;
    for (std::size_t i = first_gap; i < i1; ++i) {
      const std::size_t q = (start + i) % g_count;
      sum += gap[q];
      const std::size_t k = i - first_gap;
      seg_gap.push_back(local ? std::fmod(seg_phi[k + 1] - seg_phi[k] + 2 * two_pi, two_pi) : gap[q]);
      seg_sum += seg_gap.back();
    }
    if (local) {
      // The segment turns as in the junction's plane, up to the inverted corners.
      while (seg_sum > sum + 0.5 * two_pi) {
        const auto largest = std::max_element(seg_gap.begin(), seg_gap.end());
        if (*largest <= 0.5 * two_pi) break;
        *largest -= two_pi;
        seg_sum -= two_pi;
      }
      sum = seg_sum;
    }
    std::vector<double> new_phi(i1 - first_gap + 1, seg_phi[0]);
    if (!bounded_turns(cr, first_gap, i1, seg_phi, seg_gap, sum, new_phi)) return;
    for (std::size_t i = first_gap + 1; i <= i1; ++i) {
      const End_ref& e = ends[(start + i) % e_count];
      if (fixed[(start + i) % e_count]) continue;
      const double angle = new_phi[i - first_gap];
      const Point_3 d = e.sign * *e.d;
      const double along = d.dot(plane);
      const double r = internal::project_out(d, plane).norm();
      const Point_3 turned = r * (std::cos(angle) * f1 + std::sin(angle) * f2) + along * plane;
      *e.d = e.sign * turned;
    }
  }

  // The new directions `new_phi` of a segment's ends, its corners' turns `seg_gap` (summing to
  // `sum`) shifted into their bounds. A tangent turned far from its chain's chord makes the curve
  // hook within its end edge: then the corners may get thinner (down to a sixth of the angle limit,
  // the surface's sides then unfold within their cells, `unfold_sides()`); false if even that
  // turns a tangent by over 90 degrees (the segment is then left as it was).
  bool bounded_turns(const Corner_run& cr, std::size_t first_gap, std::size_t i1, const std::vector<double>& seg_phi,
                     const std::vector<double>& seg_gap, double sum, std::vector<double>& new_phi) const {
    const std::vector<char>& fixed = cr.fixed;
    const std::size_t start = cr.start, g_count = cr.gap.size(), e_count = cr.ends.size();
    const std::size_t run_size = cr.run.size();
    const double max_corner_turn = boost::math::constants::pi<double>() / 2;
    bool moderate = false;
    for (double thinner : {1.0, 0.5, 1.0 / 6}) {
      const double lo_t = thinner * lo;
      auto bound_hi = [&](std::size_t q) {
        return q < run_size ? boost::math::constants::pi<double>() - lo_t
                            : boost::math::constants::pi<double>() + 0.5 * lo_t;
      };
      double b_lo = 0, b_hi = 0;
      for (std::size_t i = first_gap; i < i1; ++i) {
        const std::size_t q = (start + i) % g_count;
        b_lo += lo_t, b_hi += bound_hi(q);
      }
      auto shifted = [&](double lambda, std::size_t i) {
        const std::size_t q = (start + i) % g_count;
        return std::min(bound_hi(q), std::max(lo_t, seg_gap[i - first_gap] + lambda));
      };
      double lambda = 0;
      if (b_lo <= sum && sum <= b_hi) {
        double lo_l = -two_pi, hi_l = two_pi;
        for (int it = 0; it < 100; ++it) {
          double r = 0;
          for (std::size_t i = first_gap; i < i1; ++i) r += shifted(0.5 * (lo_l + hi_l), i);
          (r < sum ? lo_l : hi_l) = 0.5 * (lo_l + hi_l);
        }
        lambda = 0.5 * (lo_l + hi_l);
      }
      const double rest = sum < b_lo   ? (sum - b_lo) / (i1 - first_gap)
                          : sum > b_hi ? (sum - b_hi) / (i1 - first_gap)
                                       : 0;
      moderate = true;
      for (std::size_t i = first_gap; i < i1; ++i) {
        const std::size_t q = (start + i) % g_count, k = i - first_gap;
        const double g_new = sum < b_lo ? lo_t + rest : sum > b_hi ? bound_hi(q) + rest : shifted(lambda, i);
        new_phi[k + 1] = new_phi[k] + g_new;
        if ((i + 1 < i1 || !fixed[(start + i1) % e_count]) &&
            std::abs(std::remainder(new_phi[k + 1] - seg_phi[k + 1], two_pi)) > max_corner_turn)
          moderate = false;
      }
      if (moderate) break;
    }
    return moderate;
  }

  const FaceGraph& g;
  VIM vim;
  const Partition_layout<FaceGraph>& layout;
  const Watertight_model& model;
  const Watertight_frame& frame;
  const std::vector<Point_3>& P;
  const std::vector<Vertex>& vertex_of;
  std::vector<Point_3>&d0, &d1;
};

}  // namespace internal
}  // namespace bspline
}  // namespace qmp

#endif  // QMP_BSPLINE_INTERNAL_CORNER_FRAMES_H
