// The topology of a tetrahedral mesh that its writers share: the orientation
// of a tetrahedron and the outer boundary (the skin) split into sides. mesh2vtu
// writes the sides as surfaces, mesh2flac3d as face groups.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "geotet/tet_mesh.hpp"

namespace geotet {

// The sign of a tetrahedron's volume. `flat` also covers volumes that are zero
// up to rounding: |det| <= 1e-13 |a||b||c| for its edge vectors a, b, c from p0.
enum class TetSign { positive, negative, flat };
TetSign tetrahedron_sign(const TetMesh& mesh, const Tetrahedron& t);
// The tetrahedron with vertices 1 and 2 swapped when `sign` is negative.
inline Tetrahedron right_handed(const Tetrahedron& t, TetSign sign) {
  return sign == TetSign::negative ? Tetrahedron{t[0], t[2], t[1], t[3]} : t;
}

// A boundary face (a face of exactly one tetrahedron), wound so that its
// normal (b-a)x(c-a) points out of the mesh.
struct SkinFace {
  std::uint32_t tetrahedron = 0;  // index into TetMesh::tetrahedra
  std::uint8_t face = 0;          // the face opposite this local vertex (0..3)
  Triangle vertices{};
};

// One side of the outer boundary: boundary faces joined across edges where
// the normal turns by less than the break angle.
struct BoundarySide {
  std::string name;  // East, West, North, South, Top, Bottom; repeated names get 2, 3, ...
  Point normal{};    // the unit mean (area-weighted) outward normal
  double area = 0.0;
  std::vector<SkinFace> faces;  // in tetrahedron order
};

// The sides of the mesh's outer boundary. Naming follows `zone face skin`:
// East/West when |x| of the mean normal is larger than |y| and |z|, else
// North/South when |y| is larger than |z|, else Top/Bottom. Sides are listed
// by decreasing area, so the largest side of a direction has the plain name.
// Throws RejectedError when a face is shared by more than two tetrahedra.
std::vector<BoundarySide> classify_skin(const TetMesh& mesh, double break_angle_deg = 45.0);

}  // namespace geotet
