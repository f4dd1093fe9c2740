// Reading surface models in any supported format, and our own complex format.
#pragma once

#include <istream>
#include <ostream>
#include <string>
#include <vector>

#include "geotet/model.hpp"

namespace geotet {

enum class ModelFormat { automatic, complex, gocad_tsurf, gocad_model3d, off, obj, stl, ply, vtp, vtk_legacy };
const char* to_string(ModelFormat format);
// From a name as given to --input-format ("ts", "ml", "off", ...).
ModelFormat model_format_from_name(const std::string& name);
// From the file name's extension; automatic when unknown.
ModelFormat model_format_from_path(const std::string& path);
// From the first bytes of the content; automatic when nothing matches.
ModelFormat model_format_from_content(std::string_view head);

struct ReadOptions {
  ModelFormat format = ModelFormat::automatic;
  // Guard against hostile or absurd files: more vertices or triangles than this is an error.
  std::size_t max_elements = 200'000'000;
};

// Reads one input ("-" is standard input) into `complex`, adding its surfaces
// (vertices are welded with those already there). Throws ParseError / Error.
void read_model(const std::string& path, SurfaceComplex& complex, const ReadOptions& options = {});
// Reads several inputs into one complex.
SurfaceComplex read_models(const std::vector<std::string>& paths, const ReadOptions& options = {});

// Reads from a stream; `label` names the source in messages and in Surface::source,
// `stem` names a surface when the format has no names.
void read_model_stream(std::istream& in, const std::string& label, const std::string& stem, ModelFormat format,
                       SurfaceComplex& complex, const ReadOptions& options);

// Our line-oriented complex format (man page geotet-complex(5)).
void write_complex(std::ostream& out, const SurfaceComplex& complex);
void read_complex(std::istream& in, const std::string& label, SurfaceComplex& complex, const ReadOptions& options = {});

// Individual readers (formats/*.cpp); each adds surfaces through a ComplexBuilder.
void read_gocad(std::istream& in, const std::string& label, SurfaceComplex& complex, const ReadOptions& options);
void read_off(std::istream& in, const std::string& label, const std::string& stem, SurfaceComplex& complex,
              const ReadOptions& options);
void read_obj(std::istream& in, const std::string& label, const std::string& stem, SurfaceComplex& complex,
              const ReadOptions& options);
void read_stl(std::istream& in, const std::string& label, const std::string& stem, SurfaceComplex& complex,
              const ReadOptions& options);
void read_ply(std::istream& in, const std::string& label, const std::string& stem, SurfaceComplex& complex,
              const ReadOptions& options);
// VTK PolyData, XML (.vtp) or legacy (.vtk); `content` is the whole file.
void read_vtk_polydata(const std::string& content, bool xml, const std::string& label, const std::string& stem,
                       SurfaceComplex& complex, const ReadOptions& options);

}  // namespace geotet
