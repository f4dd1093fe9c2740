// What VTK's array types mean to our VTK readers (formats/vtk_polydata.cpp,
// mesh_formats/vtu.cpp).
#pragma once

#include <vtkType.h>

namespace geotet {

// Whether an array of this VTK type holds integers (the id arrays: surfaces, materials).
inline bool is_integer_vtk_type(int vtk_type) {
  switch (vtk_type) {
    case VTK_CHAR:
    case VTK_SIGNED_CHAR:
    case VTK_UNSIGNED_CHAR:
    case VTK_SHORT:
    case VTK_UNSIGNED_SHORT:
    case VTK_INT:
    case VTK_UNSIGNED_INT:
    case VTK_LONG:
    case VTK_UNSIGNED_LONG:
    case VTK_LONG_LONG:
    case VTK_UNSIGNED_LONG_LONG:
    case VTK_ID_TYPE: return true;
    default: return false;
  }
}

}  // namespace geotet
