#include "geotet/mesh_io.hpp"

#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "geotet/error.hpp"
#include "geotet/gmsh.hpp"
#include "geotet/medit.hpp"
#include "geotet/text_reader.hpp"
#include "geotet/vtu.hpp"

namespace geotet {

namespace {

// In 64 KB pieces: through istreambuf_iterator, a byte at a time, it took a
// tenth of reading a .vtu.
std::string read_all(std::istream& in) {
  std::string content;
  char piece[1 << 16];
  while (in.read(piece, sizeof piece) || in.gcount() > 0) content.append(piece, static_cast<std::size_t>(in.gcount()));
  return content;
}

}  // namespace

TetMesh read_any_mesh(const std::string& path, MeshFormat format, const MeshReadOptions& options,
                      MeshReadReport* report) {
  if (format == MeshFormat::automatic) format = mesh_format_from_path(path);
  const bool from_stdin = path == "-";
  const std::string label = from_stdin ? "<stdin>" : path;
  std::ifstream file;
  std::istringstream buffered;
  std::istream* in = &std::cin;
  if (!from_stdin) {
    file.open(path, std::ios::binary);
    if (!file) throw Error(path, "cannot open the file (does it exist, and may you read it?)");
    in = &file;
  }
  if (format == MeshFormat::automatic) {
    // Sniff the first bytes; standard input cannot be rewound, so it is buffered.
    std::string head(256, '\0');
    if (from_stdin) {
      buffered.str(read_all(std::cin));
      in = &buffered;
    }
    in->read(head.data(), static_cast<std::streamsize>(head.size()));
    head.resize(static_cast<std::size_t>(in->gcount()));
    in->clear();
    in->seekg(0);
    if (head.empty()) {
      if (from_stdin) check_pipe_input(label, true);  // the command before failed and said why
      throw ParseError(label, "the file is empty; expected a mesh (.mesh, .msh or .vtu)");
    }
    format = mesh_format_from_content(head);
    if (format == MeshFormat::automatic)
      throw ParseError(label,
                       "cannot tell the mesh format (not Medit 'MeshVersionFormatted', Gmsh '$MeshFormat' or "
                       "VTK XML); name the file .mesh, .msh or .vtu, or give --input-format");
  }
  if (report) report->format = format;
  MeshReadOptions sized = options;
  if (!from_stdin && sized.input_bytes == 0) {
    std::error_code ignored;  // no size: no fraction to show
    const auto bytes = std::filesystem::file_size(path, ignored);
    if (!ignored) sized.input_bytes = bytes;
  }
  switch (format) {
    case MeshFormat::medit: return read_medit(*in, label, sized);
    case MeshFormat::gmsh: return read_gmsh(*in, label, sized, report);
    case MeshFormat::vtu: return read_vtu(read_all(*in), label, options, report);
    case MeshFormat::automatic: break;
  }
  throw Error(label, "internal error: no mesh format");
}

}  // namespace geotet
