// Edge adjacency of triangle sets, shared by orientation, validation and labelling.
#pragma once

#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

#include "geotet/model.hpp"

namespace geotet {

// Where a triangle of the complex lives.
struct TriangleRef {
  std::uint32_t surface;
  std::uint32_t part;
  std::uint32_t index;  // within the part
};

// All triangles of the complex (or of one surface), in file order.
std::vector<TriangleRef> triangle_refs(const SurfaceComplex& complex);
std::vector<TriangleRef> triangle_refs(const SurfaceComplex& complex, std::uint32_t surface);
inline const Triangle& triangle_at(const SurfaceComplex& c, const TriangleRef& r) {
  return c.surfaces[r.surface].parts[r.part].triangles[r.index];
}

// One use of an undirected edge by a triangle: `forward` when the triangle
// runs the edge from its smaller to its larger vertex id.
struct EdgeUse {
  std::uint32_t lo, hi;    // vertex ids, lo < hi
  std::uint32_t triangle;  // index into the triangle list the map was built from
  bool forward;
};

// Edge uses sorted by (lo, hi, triangle): the uses of one edge are adjacent.
class EdgeMap {
 public:
  explicit EdgeMap(const std::vector<Triangle>& triangles);

  const std::vector<EdgeUse>& uses() const { return uses_; }
  // Calls f(first, last) for each distinct edge, with [first, last) its uses.
  template <class F>
  void for_each_edge(F&& f) const {
    for (std::size_t i = 0; i < uses_.size();) {
      std::size_t j = i + 1;
      while (j < uses_.size() && uses_[j].lo == uses_[i].lo && uses_[j].hi == uses_[i].hi) ++j;
      f(uses_.data() + i, uses_.data() + j);
      i = j;
    }
  }
  // The uses of edge (a, b), as a range into uses().
  std::pair<const EdgeUse*, const EdgeUse*> find(std::uint32_t a, std::uint32_t b) const;

 private:
  std::vector<EdgeUse> uses_;
};

// Items grouped by key in one array (a counting sort), in item order within a
// group: group g is items[start[g]] to items[start[g + 1] - 1]. keys_of(i,
// add) calls add(k) for each key k < groups of item i (the vertices of a
// triangle, the stratum of a tetrahedron).
struct Groups {
  struct View {
    const std::size_t* first;
    const std::size_t* last;
    const std::size_t* begin() const { return first; }
    const std::size_t* end() const { return last; }
    std::size_t size() const { return static_cast<std::size_t>(last - first); }
    bool empty() const { return first == last; }
    std::size_t operator[](std::size_t i) const { return first[i]; }
    std::size_t front() const { return *first; }
  };
  template <class KeysOf>
  Groups(std::size_t groups, std::size_t items_count, const KeysOf& keys_of) : start(groups + 1, 0) {
    for (std::size_t i = 0; i < items_count; ++i) keys_of(i, [&](std::size_t k) { ++start[k + 1]; });
    for (std::size_t g = 0; g < groups; ++g) start[g + 1] += start[g];
    items.resize(start.back());
    std::vector<std::size_t> next(start.begin(), start.end() - 1);
    for (std::size_t i = 0; i < items_count; ++i) keys_of(i, [&](std::size_t k) { items[next[k]++] = i; });
  }
  View operator[](std::size_t g) const { return {items.data() + start[g], items.data() + start[g + 1]}; }
  std::vector<std::size_t> start, items;
};

// Union-find over 0..n-1; each set is represented by its smallest member.
class DisjointSets {
 public:
  explicit DisjointSets(std::size_t n);
  std::uint32_t find(std::uint32_t x) {
    while (parent_[x] != x) x = parent_[x] = parent_[parent_[x]];
    return x;
  }
  void join(std::uint32_t a, std::uint32_t b) {
    a = find(a);
    b = find(b);
    if (a != b) parent_[a < b ? b : a] = a < b ? a : b;
  }

 private:
  std::vector<std::uint32_t> parent_;
};

// Edge-connected components over edges used by exactly two triangles (manifold
// edges); returns a component id per triangle, numbered from 0 in order of
// first triangle, and the count.
std::pair<std::vector<std::uint32_t>, std::uint32_t> manifold_components(const std::vector<Triangle>& triangles,
                                                                         const EdgeMap& edges);

// Where winding propagation reached a triangle that would have to be both
// kept and flipped: its surface cannot be oriented coherently (Moebius band).
struct OrientationConflict {
  std::uint32_t triangle;  // the triangle reached both ways (index into the triangle list)
  std::uint32_t vertex;    // a vertex of the edge it was last reached across
};

// Winding flips (1 = reverse the triangle) that make every edge-connected piece
// coherent with its first triangle, propagated across the edges used by
// exactly two triangles. On a conflict `flip` is incomplete.
struct CoherentWinding {
  std::vector<char> flip;
  std::optional<OrientationConflict> conflict;
};
CoherentWinding coherent_winding(const std::vector<Triangle>& triangles, const EdgeMap& edges);

}  // namespace geotet
