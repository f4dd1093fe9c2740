// The face table of a tetrahedral mesh and its skin, for the writers that need
// more than classify_skin (mesh_topology.hpp): mesh2flac3d numbers the faces of
// the surfaces and of the skin in one table. Private to the library.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "geotet/mesh_topology.hpp"

namespace geotet::mesh_faces {

using FaceKey = std::array<std::uint32_t, 3>;

inline FaceKey sorted_key(std::uint32_t a, std::uint32_t b, std::uint32_t c) {
  if (a > b) std::swap(a, b);
  if (b > c) std::swap(b, c);
  if (a > b) std::swap(a, b);
  return {a, b, c};
}

// Element-wise (std::array's operators go through memcmp, a third of the run time).
inline bool same_key(const FaceKey& x, const FaceKey& y) { return x[0] == y[0] && x[1] == y[1] && x[2] == y[2]; }
inline bool key_less(const FaceKey& x, const FaceKey& y) {
  if (x[0] != y[0]) return x[0] < y[0];
  if (x[1] != y[1]) return x[1] < y[1];
  return x[2] < y[2];
}

// Every face of every tetrahedron, sorted by its vertex set, so that the uses
// of one face are adjacent: a face used once is on the boundary.
class FaceTable {
 public:
  struct Entry {
    FaceKey key;
    std::uint32_t code;  // tetrahedron * 4 + local face (the vertex opposite)
  };

  // Throws RejectedError when three or more tetrahedra share a face.
  FaceTable(const TetMesh& mesh, const std::string& source);

  const std::vector<Entry>& entries() const { return entries_; }
  // How many entries from i on share entries_[i]'s key (i is the first of them).
  std::size_t uses(std::size_t i) const {
    std::size_t j = i + 1;
    while (j < entries_.size() && same_key(entries_[j].key, entries_[i].key)) ++j;
    return j - i;
  }
  // The first entry of the face with these vertices, or npos.
  std::size_t find(const Triangle& t) const {
    const FaceKey key = sorted_key(t[0], t[1], t[2]);
    auto it = std::lower_bound(entries_.begin(), entries_.end(), key,
                               [](const Entry& e, const FaceKey& k) { return key_less(e.key, k); });
    if (it == entries_.end() || !same_key(it->key, key)) return npos;
    return static_cast<std::size_t>(it - entries_.begin());
  }
  static constexpr std::size_t npos = static_cast<std::size_t>(-1);

 private:
  std::vector<Entry> entries_;
};

// The boundary faces of the table (faces used once), in tetrahedron order,
// each with its entry index so callers can find it in the table.
struct BoundaryFace {
  SkinFace face;
  std::size_t entry;
};

// Every tetrahedron's sign. Throws RejectedError ("<source>: zone 7") for a
// vertex index out of range.
std::vector<TetSign> tetrahedron_signs(const TetMesh& mesh, const std::string& source);

std::vector<BoundaryFace> boundary_faces(const TetMesh& mesh, const FaceTable& table,
                                         const std::vector<TetSign>& signs);

// Splits the boundary faces into sides; side_of[k] is the side of faces[k].
std::vector<BoundarySide> split_skin(const TetMesh& mesh, const std::vector<BoundaryFace>& faces,
                                     double break_angle_deg, std::vector<std::uint32_t>* side_of = nullptr);

}  // namespace geotet::mesh_faces
