// Feeds bytes to one reader, chosen by its --input-format name. Shared by the
// libFuzzer harness and the regression test (tests/unit/test_regression.cpp),
// so a crash input replays through exactly the code that was fuzzed.
#pragma once

#include <sstream>
#include <string>

#include "geotet/error.hpp"
#include "geotet/gmsh.hpp"
#include "geotet/medit.hpp"
#include "geotet/model_io.hpp"
#include "geotet/vtu.hpp"

namespace geotet::fuzz {

inline bool is_mesh_format(const std::string& format) { return format == "mesh" || format == "msh" || format == "vtu"; }

// The surface formats by their --input-format names (gtc, ts, ...) and the mesh formats.
inline bool is_known_format(const std::string& format) {
  if (is_mesh_format(format)) return true;
  try {
    return model_format_from_name(format) != ModelFormat::automatic;
  } catch (const Error&) {
    return false;
  }
}

inline void read_input(const std::string& format, const std::string& bytes, const std::string& label) {
  if (format == "mesh" || format == "msh") {
    std::istringstream in(bytes);
    if (format == "mesh")
      read_medit(in, label);
    else
      read_gmsh(in, label);
  } else if (format == "vtu") {
    read_vtu(bytes, label);
  } else {
    std::istringstream in(bytes);
    SurfaceComplex complex;
    read_model_stream(in, label, "fuzz", model_format_from_name(format), complex, ReadOptions{});
  }
}

}  // namespace geotet::fuzz
