// What path flipping reads besides the paths: its parameters from named parameters, the map of
// the vertices it watches, and the callback that ignores the applied operations (path_flipping.h
// says what and why).
#ifndef QMP_INTERNAL_FLIP_SUPPORT_H
#define QMP_INTERNAL_FLIP_SUPPORT_H

#include <qmp/internal/Path_cost.h>
#include <qmp/parameters.h>
#include <qmp/partition_types.h>

#include <CGAL/Named_function_parameters.h>

#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

namespace qmp {
namespace internal {

/// The parameters of path flipping, read from named parameters.
struct Flip_parameters {
  Path_cost cost;
  Flip_search search = defaults::flip_search;
  unsigned random_seed = 0;
  std::size_t max_iterations = std::numeric_limits<std::size_t>::max();

  template <typename NamedParameters>
  static Flip_parameters from(const NamedParameters& np) {
    using CGAL::parameters::choose_parameter;
    using CGAL::parameters::get_parameter;
    Flip_parameters p;
    p.cost = Path_cost::from(np);
    p.search = choose_parameter(get_parameter(np, internal_np::flip_search), p.search);
    p.random_seed = choose_parameter(get_parameter(np, CGAL::internal_np::random_seed), p.random_seed);
    p.max_iterations = choose_parameter(get_parameter(np, CGAL::internal_np::number_of_iterations), p.max_iterations);
    return p;
  }
};

/// A map from vertex to an int (the first entry of a chain, -1 if none), by open addressing with
/// linear probing. Path flipping watches the vertices near the candidates it evaluated: few next to
/// the mesh's, and often taken and set again. An array by vertex would cost memory at the peak of a
/// large run; a node per vertex (`std::unordered_map`) cost more than the evaluations it served.
class Vertex_heads {
 public:
  /// The value of `v`, -1 if it had none (it has one now).
  int& operator[](int v) {
    if (2 * (size_ + 1) > slots_.size()) grow();
    const std::size_t i = slot_of(v);
    if (slots_[i].vertex != v) {
      slots_[i] = Slot{v, -1};
      ++size_;
    }
    return slots_[i].value;
  }

  /// The value of `v` (-1 if none), which `v` has no more.
  int take(int v) {
    if (size_ == 0) return -1;
    std::size_t i = slot_of(v);
    if (slots_[i].vertex != v) return -1;
    const int value = slots_[i].value;
    // backward-shift deletion: the entries after the hole that may move into it do
    const std::size_t mask = slots_.size() - 1;
    for (std::size_t j = (i + 1) & mask; slots_[j].vertex != -1; j = (j + 1) & mask) {
      const std::size_t home = hash(slots_[j].vertex) & mask;
      // j stays if its home lies cyclically in (i, j]
      if (i <= j ? (i < home && home <= j) : (i < home || home <= j)) continue;
      slots_[i] = slots_[j];
      i = j;
    }
    slots_[i] = Slot{};
    --size_;
    return value;
  }

 private:
  struct Slot {
    int vertex = -1, value = -1;
  };
  static std::size_t hash(int v) {
    return static_cast<std::size_t>(
        (static_cast<std::uint64_t>(static_cast<std::uint32_t>(v)) * 0x9E3779B97F4A7C15ull) >> 32);
  }
  std::size_t slot_of(int v) const {
    const std::size_t mask = slots_.size() - 1;
    std::size_t i = hash(v) & mask;
    while (slots_[i].vertex != -1 && slots_[i].vertex != v) i = (i + 1) & mask;
    return i;
  }
  void grow() {
    std::vector<Slot> old = std::move(slots_);
    slots_.assign(std::max<std::size_t>(64, 2 * old.size()), Slot{});
    for (const Slot& s : old)
      if (s.vertex != -1) slots_[slot_of(s.vertex)] = s;
  }

  std::vector<Slot> slots_;  // a power of two of them, at most half used
  std::size_t size_ = 0;
};

/// A callback that ignores every applied operation.
struct Ignore_flips {
  void operator()(const Flip_step&) const {}
};

}  // namespace internal
}  // namespace qmp

#endif  // QMP_INTERNAL_FLIP_SUPPORT_H
