// The polygon soup that the readers fill: every face's indices in one flat array, no vector per
// face.
#ifndef QMP_IO_INTERNAL_FLAT_POLYGONS_H
#define QMP_IO_INTERNAL_FLAT_POLYGONS_H

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <iterator>
#include <utility>
#include <vector>

namespace qmp {
namespace IO {
namespace internal {

// A polygon soup with its faces in one flat array: face f is indices[ends[f-1] .. ends[f]). The
// indices are 32-bit; one that is not (an index far out of range, which the validation reports) is
// kept in `large`, by position, its slot holding `large_index`. A range of polygons, each with
// size() and operator[], as `validate_quad_soup()` reads them.
struct Flat_polygons {
  static constexpr std::uint32_t large_index = 0xffffffffu;
  std::vector<std::uint32_t> indices;
  std::vector<std::size_t> ends;
  std::vector<std::pair<std::size_t, std::size_t>> large;  // (position, index), by position

  void push_back(std::size_t index) {
    if (index >= large_index) {
      large.emplace_back(indices.size(), index);
      indices.push_back(large_index);
    } else {
      indices.push_back(static_cast<std::uint32_t>(index));
    }
  }
  std::size_t index(std::size_t position) const {
    const std::uint32_t i = indices[position];
    if (i != large_index) return i;
    return std::lower_bound(large.begin(), large.end(), std::make_pair(position, std::size_t(0)))->second;
  }

  struct Polygon {
    const Flat_polygons* soup;
    std::size_t first, n;
    std::size_t size() const { return n; }
    std::size_t operator[](std::size_t i) const { return soup->index(first + i); }
  };
  class const_iterator {
   public:
    using iterator_category = std::forward_iterator_tag;
    using value_type = Polygon;
    using difference_type = std::ptrdiff_t;
    using pointer = const Polygon*;
    using reference = Polygon;
    const_iterator(const Flat_polygons* s, std::size_t f) : s_(s), f_(f) {}
    Polygon operator*() const { return (*s_)[f_]; }
    const_iterator& operator++() {
      ++f_;
      return *this;
    }
    bool operator==(const const_iterator& o) const { return f_ == o.f_; }
    bool operator!=(const const_iterator& o) const { return f_ != o.f_; }

   private:
    const Flat_polygons* s_;
    std::size_t f_;
  };

  std::size_t size() const { return ends.size(); }
  Polygon operator[](std::size_t f) const {
    const std::size_t b = f == 0 ? 0 : ends[f - 1];
    return Polygon{this, b, ends[f] - b};
  }
  const_iterator begin() const { return const_iterator(this, 0); }
  const_iterator end() const { return const_iterator(this, size()); }
  void clear() {
    indices.clear();
    ends.clear();
    large.clear();
  }
  void end_polygon() { ends.push_back(indices.size()); }
};

}  // namespace internal
}  // namespace IO
}  // namespace qmp

#endif  // QMP_IO_INTERNAL_FLAT_POLYGONS_H
