#include "geotet/mesh_format.hpp"

#include "geotet/error.hpp"
#include "geotet/text_reader.hpp"

namespace geotet {

const char* to_string(MeshFormat format) {
  switch (format) {
    case MeshFormat::automatic: return "auto";
    case MeshFormat::medit: return "mesh";
    case MeshFormat::gmsh: return "msh";
    case MeshFormat::vtu: return "vtu";
  }
  return "?";
}

namespace {

// --input-format names and file extensions alike.
constexpr std::pair<const char*, MeshFormat> kFormatNames[] = {{"mesh", MeshFormat::medit},
                                                               {"medit", MeshFormat::medit},
                                                               {"msh", MeshFormat::gmsh},
                                                               {"gmsh", MeshFormat::gmsh},
                                                               {"vtu", MeshFormat::vtu}};

MeshFormat format_named(const std::string& lower_name) {
  for (const auto& [name, format] : kFormatNames)
    if (lower_name == name) return format;
  return MeshFormat::automatic;
}

}  // namespace

MeshFormat mesh_format_from_name(const std::string& name) {
  const std::string n = to_lower(name);
  const MeshFormat format = format_named(n);
  if (format == MeshFormat::automatic && n != "auto")
    throw Error("--input-format", "unknown mesh format " + quote(name) + "; expected auto, mesh, msh or vtu");
  return format;
}

MeshFormat mesh_format_from_path(const std::string& path) {
  const std::string name = path.substr(path.find_last_of('/') + 1);  // npos + 1 is 0
  const auto dot = name.find_last_of('.');
  return dot == std::string::npos ? MeshFormat::automatic : format_named(to_lower(name.substr(dot + 1)));
}

MeshFormat mesh_format_from_content(std::string_view head) {
  if (head.substr(0, 3) == "\xEF\xBB\xBF") head.remove_prefix(3);
  while (!head.empty() && (head.front() == ' ' || head.front() == '\t' || head.front() == '\r' || head.front() == '\n'))
    head.remove_prefix(1);
  if (head.substr(0, 20) == "MeshVersionFormatted") return MeshFormat::medit;
  if (head.substr(0, 11) == "$MeshFormat") return MeshFormat::gmsh;
  if (head.substr(0, 5) == "<?xml" || head.substr(0, 8) == "<VTKFile") return MeshFormat::vtu;
  return MeshFormat::automatic;
}

}  // namespace geotet
