// GOCAD TSurf (.ts) and Model3d (.ml) reader.
//
// A file is a sequence of objects, each "GOCAD <type> <version>" ... "END".
// TSurf objects become surfaces, each TFACE a part. A Model3d header object
// names the regions on the two sides of every TFACE; the TSurfs follow it, so
// the regions are resolved once the whole file is read. Other object types
// (PLine, VSet, Voxet, ...) are not surfaces and are skipped.
//
// GeoTet is z-up: an object stored with ZPOSITIVE Depth gets its z negated
// and keeps its winding. GOCAD orients a triangle by the right-hand rule on
// the physical points (its own frame is z-up); (b-a)x(c-a) computed in the
// left-handed depth frame is mirrored and means nothing. Keeping the winding
// keeps every normal on its physical side, so a model exported with Depth or
// with Elevation reads the same, and "+k = region on the normal side" holds
// as is (checked on the RING models: every region volume comes out positive;
// reversing the winding as well turns them all negative).
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <map>
#include <optional>
#include <unordered_map>

#include "../text_format.hpp"
#include "geotet/error.hpp"
#include "geotet/model_io.hpp"
#include "geotet/text_reader.hpp"

namespace geotet {
namespace {

enum class ZAxis { elevation, depth };

// A TFACE line of the Model3d header and the key vertices that identify it.
struct HeaderTface {
  long long id = 0;
  std::string type;                 // lower case: boundary, normal_fault, none, ...
  std::string tsurf;                // name of the TSurf it is a part of
  std::vector<Point> key_vertices;  // as stored, in the model's z axis
  std::uint32_t line = 0;
};

// A REGION of the Model3d header: +k = on the normal side of TFACE k, -k = behind it.
struct HeaderRegion {
  std::string name;
  std::vector<long long> signed_tfaces;
  std::uint32_t line = 0;
};

struct Model3dHeader {
  bool present = false;
  std::uint32_t line = 0;
  std::optional<ZAxis> z_axis;
  std::vector<HeaderTface> tfaces;
  std::vector<HeaderRegion> regions;
};

// One TFACE section of a TSurf object, kept to match the Model3d header.
struct TfaceSection {
  std::vector<std::uint32_t> defined_vertices;  // VRTX/ATOM inside it, for the key-vertex check
  int part = -1;                                // index in the surface's parts; -1 when it had no triangles (dropped)
};

struct TsurfObject {
  std::string name;
  std::string name_in_model_list;
  int surface = -1;  // index in complex.surfaces; -1 when it had no triangles (dropped)
  std::vector<TfaceSection> tfaces;
  std::uint32_t line = 0;
};

SurfaceKind kind_from_word(std::string_view word) {
  // GOCAD has more types than GeoTet kinds (intrusive, unconformity, ...); unknown ones are not an error.
  return surface_kind_from_string(to_lower(word)).value_or(SurfaceKind::unknown);
}

bool is_number(std::string_view word) {
  if (!word.empty() && word.front() == '+') word.remove_prefix(1);
  double value = 0;
  const auto [ptr, ec] = std::from_chars(word.data(), word.data() + word.size(), value);
  return !word.empty() && ec == std::errc() && ptr == word.data() + word.size();
}

std::string unquote(std::string_view text) {
  if (text.size() >= 2 && text.front() == '"' && text.back() == '"') text = text.substr(1, text.size() - 2);
  return std::string(text);
}

class GocadParser {
 public:
  GocadParser(std::istream& in, const std::string& label, SurfaceComplex& complex, const ReadOptions& options)
      : reader_(in, label), complex_(complex), options_(options), builder_(complex) {}

  void parse() {
    bool any_object = false;
    while (next()) {
      if (words_[0] != "GOCAD" || words_.size() < 2) {
        if (!any_object)
          reader_.fail("this is not a GOCAD file: it must start with 'GOCAD TSurf 1' or 'GOCAD Model3d 1', found " +
                       printable(trim(reader_.line())));
        reader_.fail("expected 'GOCAD <type> <version>' to start the next object after END, found " +
                     printable(trim(reader_.line())));
      }
      any_object = true;
      const std::string type = to_lower(words_[1]);
      if (type == "tsurf")
        parse_tsurf();
      else if (type == "model3d")
        parse_model3d_header();
      else
        skip_object();
    }
    if (!any_object)
      fail_at(std::max<std::uint32_t>(reader_.line_number(), 1),
              reader_.line_number() == 0 ? "the file is empty; expected GOCAD objects ('GOCAD TSurf 1' ... END)"
                                         : "the file has only blank or comment lines; expected GOCAD objects");
    if (model_.present) apply_model3d();
  }

 private:
  // ---- lines -------------------------------------------------------------

  // The next line that is neither blank nor a comment, split into words_. False at end of file.
  bool next() {
    if (replay_) {
      replay_ = false;
      return true;
    }
    while (reader_.next_line()) {
      const std::string_view line = trim(reader_.line());
      if (line.empty() || line.front() == '#') continue;
      words_ = split_words(line);
      return true;
    }
    return false;
  }
  // Makes next() return the current line again (used when a list ends without a marker).
  void unread() { replay_ = true; }

  // The current line from words_[index] to its end, for names that may contain blanks.
  std::string rest_of_line(std::size_t index) const {
    const std::string_view line = reader_.line();
    return std::string(trim(line.substr(static_cast<std::size_t>(words_[index].data() - line.data()))));
  }

  [[noreturn]] void fail_at(std::uint32_t line, const std::string& message) const {
    throw ParseError(reader_.file() + ":" + std::to_string(line), message);
  }
  [[noreturn]] void fail_truncated(const std::string& what, std::uint32_t start_line) const {
    fail_at(std::max<std::uint32_t>(reader_.line_number(), 1), "the file ends inside " + what + " started at line " +
                                                                   std::to_string(start_line) +
                                                                   ", which has no END (is the file truncated?)");
  }
  [[noreturn]] void fail_missing_end(const std::string& what, std::uint32_t start_line) const {
    reader_.fail("a new GOCAD object starts before " + what + " (line " + std::to_string(start_line) +
                 ") has ended; add END at the end of every object");
  }

  void count(std::size_t& counter, const char* what) const {
    if (++counter > options_.max_elements)
      reader_.fail(
          "more than " + std::to_string(options_.max_elements) + " " + what +
          ", the limit for one input (is the file corrupt? if the model is really this large, raise the limit)");
  }

  // ---- { ... } blocks ----------------------------------------------------

  bool opens_block() const { return reader_.line().find('{') != std::string_view::npos; }

  // Reads the block opened on the current line up to its '}', handing on_entry the text of each line inside.
  template <class OnEntry>
  void read_block(OnEntry&& on_entry) {
    const std::uint32_t start = reader_.line_number();
    std::string_view text = reader_.line();
    text.remove_prefix(text.find('{') + 1);
    for (;;) {
      const std::size_t close = text.find('}');
      on_entry(trim(text.substr(0, close)));
      if (close != std::string_view::npos) return;
      if (!reader_.next_line())
        fail_at(std::max<std::uint32_t>(reader_.line_number(), 1),
                "the file ends inside the { block opened at line " + std::to_string(start) +
                    ", which has no closing '}' (is the file truncated?)");
      text = reader_.line();
    }
  }
  void skip_block() {
    read_block([](std::string_view) {});
  }

  bool is_header_line() const {
    return (words_[0] == "HEADER" || words_[0].substr(0, 7) == "HEADER{") && opens_block();
  }

  ZAxis parse_z_axis() const {
    const std::string value = words_.size() > 1 ? to_lower(words_[1]) : std::string();
    if (value == "depth") return ZAxis::depth;
    if (value == "elevation") return ZAxis::elevation;
    reader_.fail("ZPOSITIVE must be Depth or Elevation, found " + printable(value));
  }

  long long vertex_id(std::size_t index) const {
    const long long id = parse_integer(reader_, words_[index], "a vertex id");
    if (id < 0)
      reader_.fail("vertex id " + std::to_string(id) + " is negative; GOCAD vertex ids are positive integers");
    return id;
  }

  // ---- objects -----------------------------------------------------------

  void skip_object() {
    const std::string what = "GOCAD " + std::string(words_[1]);
    const std::uint32_t start = reader_.line_number();
    while (next()) {
      if (words_[0] == "END") return;
      if (words_[0] == "GOCAD") fail_missing_end(what, start);
      if (opens_block()) skip_block();
    }
    fail_truncated(what, start);
  }

  void parse_tsurf() {
    TsurfObject object;
    object.line = reader_.line_number();
    // A TSurf inside a Model3d file inherits the model's axis unless it gives its own.
    ZAxis z_axis = model_.z_axis.value_or(ZAxis::elevation);
    const std::size_t surface_index = complex_.surfaces.size();
    builder_.begin_surface("", SurfaceKind::unknown, reader_.file());
    struct Defined {
      std::uint32_t global;
      std::uint32_t line;
    };
    std::unordered_map<long long, Defined> ids;  // this object's vertex ids (arbitrary, per object)
    std::vector<std::uint32_t> vertices_before_tface;

    auto start_tface = [&] {
      builder_.begin_part();
      object.tfaces.emplace_back();
      if (object.tfaces.size() == 1) object.tfaces.back().defined_vertices = std::move(vertices_before_tface);
    };
    auto define = [&](long long id, std::uint32_t global) {
      const auto [it, inserted] = ids.emplace(id, Defined{global, reader_.line_number()});
      if (!inserted)
        reader_.fail("vertex id " + std::to_string(id) + " is defined twice in this TSurf (first at line " +
                     std::to_string(it->second.line) + "); ids must be unique within one TSurf");
      (object.tfaces.empty() ? vertices_before_tface : object.tfaces.back().defined_vertices).push_back(global);
    };
    auto find = [&](long long id) -> const Defined* {
      const auto it = ids.find(id);
      return it == ids.end() ? nullptr : &it->second;
    };

    while (next()) {
      const std::string_view keyword = words_[0];
      if (keyword == "END") {
        finish_tsurf(std::move(object), surface_index);
        return;
      }
      if (keyword == "GOCAD") fail_missing_end(tsurf_label(object), object.line);
      if (keyword == "VRTX" || keyword == "PVRTX") {
        if (words_.size() < 5) reader_.fail("expected '" + std::string(keyword) + " <id> <x> <y> <z>'");
        const long long id = vertex_id(1);
        Point p = parse_point(reader_, words_, 2);      // properties after z are not needed
        if (z_axis == ZAxis::depth) p[2] = 0.0 - p[2];  // 0.0 - z: never -0.0
        count(vertex_count_, "vertices");
        define(id, builder_.add_vertex(p));
      } else if (keyword == "ATOM" || keyword == "PATOM") {
        if (words_.size() < 3) reader_.fail("expected '" + std::string(keyword) + " <id> <vertex id>'");
        const long long id = vertex_id(1);
        const long long target = vertex_id(2);
        const Defined* vertex = find(target);
        if (!vertex)
          reader_.fail(std::string(keyword) + " " + std::to_string(id) + " refers to vertex " + std::to_string(target) +
                       ", which is not defined in this TSurf; an ATOM must refer to an earlier VRTX or ATOM");
        count(vertex_count_, "vertices");
        define(id, vertex->global);
      } else if (keyword == "TRGL") {
        if (words_.size() < 4) reader_.fail("expected 'TRGL <v1> <v2> <v3>'");
        if (ids.empty())
          reader_.fail("TRGL before any VRTX: the vertices of a TSurf must be defined before its triangles");
        Triangle triangle{};
        for (std::size_t k = 0; k < 3; ++k) {
          const long long id = vertex_id(k + 1);
          const Defined* vertex = find(id);
          if (!vertex)
            reader_.fail("TRGL refers to vertex " + std::to_string(id) +
                         ", which is not defined in this TSurf; define it with VRTX, PVRTX or ATOM before the TRGL");
          triangle[k] = vertex->global;
        }
        count(triangle_count_, "triangles");
        if (object.tfaces.empty()) start_tface();  // a TSurf without TFACE lines has one part
        builder_.add_triangle(triangle, reader_.line_number());
      } else if (keyword == "TFACE") {
        start_tface();
      } else if (is_header_line()) {
        read_block([&](std::string_view entry) {
          const std::size_t colon = entry.find(':');
          if (colon == std::string_view::npos) return;
          const std::string_view key = trim(entry.substr(0, colon));
          if (key == "name") object.name = unquote(trim(entry.substr(colon + 1)));
          if (key == "name_in_model_list") object.name_in_model_list = unquote(trim(entry.substr(colon + 1)));
        });
      } else if (keyword == "ZPOSITIVE") {
        const ZAxis axis = parse_z_axis();
        // Vertices already read were welded in the old axis; flipping them now would be wrong.
        if (!ids.empty() && axis != z_axis)
          reader_.fail("ZPOSITIVE comes after vertices of this TSurf; put the coordinate system before the first VRTX");
        z_axis = axis;
      } else if (keyword == "GEOLOGICAL_TYPE") {
        complex_.surfaces[surface_index].kind = kind_from_word(words_.size() > 1 ? words_[1] : "");
      } else if (opens_block()) {
        skip_block();  // PROPERTY_CLASS_HEADER and the like
      }
      // Anything else (BSTONE, BORDER, PROPERTIES, the coordinate-system lines, ...) carries nothing we need.
    }
    fail_truncated(tsurf_label(object), object.line);
  }

  static std::string tsurf_label(const TsurfObject& object) {
    return "the GOCAD TSurf" + (object.name.empty() ? std::string() : " '" + object.name + "'");
  }

  void finish_tsurf(TsurfObject object, std::size_t surface_index) {
    Surface& surface = complex_.surfaces[surface_index];
    surface.name = !object.name.empty()                 ? object.name
                   : !object.name_in_model_list.empty() ? object.name_in_model_list
                                                        : "surface_" + std::to_string(surface_index + 1);
    // A TFACE without triangles is no use in the complex, but its place in the
    // TFACE order still counts for the Model3d header.
    std::vector<Part> kept;
    for (std::size_t i = 0; i < object.tfaces.size(); ++i) {
      if (surface.parts[i].triangles.empty()) continue;
      object.tfaces[i].part = static_cast<int>(kept.size());
      kept.push_back(std::move(surface.parts[i]));
    }
    surface.parts = std::move(kept);
    if (surface.parts.empty())
      complex_.surfaces.pop_back();  // its vertices stay in the complex for the validator
    else
      object.surface = static_cast<int>(surface_index);
    tsurfs_.push_back(std::move(object));
  }

  void parse_model3d_header() {
    const std::uint32_t start = reader_.line_number();
    if (model_.present)
      reader_.fail("a second GOCAD Model3d object in one file (the first is at line " + std::to_string(model_.line) +
                   "); GeoTet reads one model per file");
    model_.present = true;
    model_.line = start;
    while (next()) {
      const std::string_view keyword = words_[0];
      if (keyword == "END") return;
      if (keyword == "GOCAD") fail_missing_end("the GOCAD Model3d", start);
      if (keyword == "TFACE")
        parse_header_tface();
      else if (keyword == "REGION")
        parse_header_region();
      else if (keyword == "ZPOSITIVE")
        model_.z_axis = parse_z_axis();
      else if (opens_block())
        skip_block();
      // TSURF lines, and SURFACE/LAYER/FAULT_BLOCK/MODEL_REGION with their id lists, are not needed:
      // the lists are lines of numbers, which no keyword above matches.
    }
    fail_truncated("the GOCAD Model3d", start);
  }

  void parse_header_tface() {
    if (words_.size() < 4) reader_.fail("expected 'TFACE <id> <type> <TSurf name>' in the Model3d header");
    HeaderTface tface;
    tface.id = parse_integer(reader_, words_[1], "the TFACE id");
    tface.type = to_lower(words_[2]);
    tface.tsurf = rest_of_line(3);
    tface.line = reader_.line_number();
    for (const HeaderTface& other : model_.tfaces)
      if (other.id == tface.id)
        reader_.fail("TFACE " + std::to_string(tface.id) + " is defined twice (first at line " +
                     std::to_string(other.line) + ")");
    count(header_entries_, "Model3d header entries");
    // Three key-vertex lines follow; fewer are tolerated since they only serve as a check.
    while (tface.key_vertices.size() < 3 && next()) {
      if (!is_number(words_[0])) {
        unread();
        break;
      }
      tface.key_vertices.push_back(parse_point(reader_, words_, 0));
    }
    model_.tfaces.push_back(std::move(tface));
  }

  void parse_header_region() {
    if (words_.size() < 3) reader_.fail("expected 'REGION <id> <name>' followed by signed TFACE ids ending with 0");
    parse_integer(reader_, words_[1], "the REGION id");
    HeaderRegion region;
    region.name = std::string(words_[2]);
    region.line = reader_.line_number();
    const std::string what = "a signed TFACE id of REGION '" + region.name + "' (the list ends with 0)";
    for (std::size_t first = 3;; first = 0) {
      for (std::size_t i = first; i < words_.size(); ++i) {
        const long long signed_id = parse_integer(reader_, words_[i], what.c_str());
        if (signed_id == 0) {
          model_.regions.push_back(std::move(region));
          return;
        }
        count(header_entries_, "Model3d header entries");
        region.signed_tfaces.push_back(signed_id);
      }
      if (!next()) fail_truncated("the TFACE list of REGION '" + region.name + "'", region.line);
    }
  }

  // ---- the Model3d, once every TSurf is read -----------------------------

  struct PartRef {
    int surface = -1;
    int part = -1;  // -1: the TFACE has no triangles
  };

  void apply_model3d() {
    std::unordered_map<long long, PartRef> parts_by_tface;
    std::unordered_map<const TsurfObject*, std::size_t> matched;  // header TFACEs matched so far, per TSurf
    for (const HeaderTface& tface : model_.tfaces) {
      const TsurfObject& object = tsurf_named(tface);
      // The header lists each TSurf's TFACEs in the order they appear in that TSurf.
      std::size_t& ordinal = matched[&object];
      if (ordinal >= object.tfaces.size())
        fail_at(tface.line, "TFACE " + std::to_string(tface.id) + " is TFACE number " + std::to_string(ordinal + 1) +
                                " of TSurf '" + tface.tsurf + "' in the Model3d header, but that TSurf (line " +
                                std::to_string(object.line) + ") has only " + std::to_string(object.tfaces.size()) +
                                " TFACE parts");
      const TfaceSection& section = object.tfaces[ordinal++];
      check_key_vertices(tface, object, section, ordinal);
      if (object.surface >= 0) {
        // The header's type (boundary, normal_fault, top, ...) serves when GEOLOGICAL_TYPE gave no kind.
        Surface& surface = complex_.surfaces[static_cast<std::size_t>(object.surface)];
        if (surface.kind == SurfaceKind::unknown) surface.kind = kind_from_word(tface.type);
      }
      parts_by_tface[tface.id] = {object.surface, section.part};
    }
    assign_regions(parts_by_tface);
  }

  const TsurfObject& tsurf_named(const HeaderTface& tface) const {
    for (auto field : {&TsurfObject::name, &TsurfObject::name_in_model_list}) {
      const TsurfObject* found = nullptr;
      for (const TsurfObject& object : tsurfs_) {
        if (object.*field != tface.tsurf) continue;
        if (found)
          fail_at(tface.line, "the TSurf objects at lines " + std::to_string(found->line) + " and " +
                                  std::to_string(object.line) + " are both named '" + tface.tsurf +
                                  "'; the Model3d cannot tell their TFACEs apart (rename one)");
        found = &object;
      }
      if (found) return *found;
    }
    fail_at(tface.line, "TFACE " + std::to_string(tface.id) + " belongs to TSurf '" + tface.tsurf +
                            "', which is not in this file; the TSurf objects must follow the Model3d header");
  }

  void check_key_vertices(const HeaderTface& tface, const TsurfObject& object, const TfaceSection& section,
                          std::size_t ordinal) const {
    std::vector<std::uint32_t> vertices = section.defined_vertices;
    if (object.surface >= 0 && section.part >= 0)
      for (const Triangle& t : complex_.surfaces[static_cast<std::size_t>(object.surface)]
                                   .parts[static_cast<std::size_t>(section.part)]
                                   .triangles)
        vertices.insert(vertices.end(), t.begin(), t.end());
    for (Point key : tface.key_vertices) {
      if (model_.z_axis == ZAxis::depth) key[2] = 0.0 - key[2];
      // Some writers print key vertices with fewer digits than the VRTX lines.
      const double tolerance = 1e-6 * std::max({1.0, std::abs(key[0]), std::abs(key[1]), std::abs(key[2])});
      const bool found = std::any_of(vertices.begin(), vertices.end(), [&](std::uint32_t v) {
        const Point& p = complex_.vertices[v];
        return std::abs(p[0] - key[0]) <= tolerance && std::abs(p[1] - key[1]) <= tolerance &&
               std::abs(p[2] - key[2]) <= tolerance;
      });
      if (!found)
        fail_at(tface.line,
                "key vertex (" + text_format::format_coordinates(key, 6, text_format::NonFinite::c_style, " ") +
                    ") of TFACE " + std::to_string(tface.id) + " is not a vertex of TFACE number " +
                    std::to_string(ordinal) + " of TSurf '" + tface.tsurf + "' (line " + std::to_string(object.line) +
                    "); the Model3d header must list each TSurf's TFACEs in the order they appear in it");
    }
  }

  void assign_regions(const std::unordered_map<long long, PartRef>& parts_by_tface) {
    int last_id = 0;
    for (const Subdomain& s : complex_.subdomains) last_id = std::max(last_id, s.id);  // several inputs: no clash
    std::vector<int> subdomain_of_region;
    for (const HeaderRegion& region : model_.regions) {
      if (to_lower(region.name) == "universe") {
        subdomain_of_region.push_back(0);
        continue;
      }
      Subdomain subdomain;
      subdomain.id = ++last_id;
      subdomain.name = region.name;
      complex_.subdomains.push_back(subdomain);
      subdomain_of_region.push_back(subdomain.id);
    }

    // Which region claimed each side of each part, to name it in messages.
    struct Claims {
      long long tface = 0;
      const HeaderRegion* front = nullptr;
      const HeaderRegion* back = nullptr;
    };
    std::map<std::pair<int, int>, Claims> claims;  // ordered: the first error is reproducible
    for (std::size_t r = 0; r < model_.regions.size(); ++r) {
      const HeaderRegion& region = model_.regions[r];
      for (const long long signed_id : region.signed_tfaces) {
        const long long id = std::llabs(signed_id);
        const auto ref = parts_by_tface.find(id);
        if (ref == parts_by_tface.end())
          fail_at(region.line, "REGION '" + region.name + "' lists TFACE " + std::to_string(id) +
                                   ", which the Model3d header does not define");
        if (ref->second.part < 0) continue;  // a TFACE without triangles bounds nothing we keep
        Part& part = complex_.surfaces[static_cast<std::size_t>(ref->second.surface)]
                         .parts[static_cast<std::size_t>(ref->second.part)];
        Claims& claim = claims[{ref->second.surface, ref->second.part}];
        claim.tface = id;
        const HeaderRegion*& owner = signed_id > 0 ? claim.front : claim.back;
        if (owner && owner != &region)
          fail_at(region.line, "TFACE " + std::to_string(id) + " is listed as " + (signed_id > 0 ? "+" : "-") +
                                   std::to_string(id) + " by both REGION '" + owner->name + "' and REGION '" +
                                   region.name + "'; a TFACE has one region on each side, so one of them should list " +
                                   (signed_id > 0 ? "-" : "+") + std::to_string(id));
        owner = &region;
        (signed_id > 0 ? part.sides.front : part.sides.back) = subdomain_of_region[r];
      }
    }
    for (const auto& [key, claim] : claims) {
      if ((claim.front == nullptr) == (claim.back == nullptr)) continue;
      const HeaderRegion& region = claim.front ? *claim.front : *claim.back;
      const char* known = claim.front ? "+" : "-";
      const char* missing = claim.front ? "-" : "+";
      fail_at(region.line, "TFACE " + std::to_string(claim.tface) + " has REGION '" + region.name + "' on its " +
                               known + " side but no region on its " + missing + " side; list " + missing +
                               std::to_string(claim.tface) +
                               " in the region on the other side (Universe for the outside)");
    }
  }

  TextReader reader_;
  SurfaceComplex& complex_;
  const ReadOptions& options_;
  ComplexBuilder builder_;
  std::vector<std::string_view> words_;
  bool replay_ = false;
  std::size_t vertex_count_ = 0;
  std::size_t triangle_count_ = 0;
  std::size_t header_entries_ = 0;
  Model3dHeader model_;
  std::vector<TsurfObject> tsurfs_;
};

}  // namespace

void read_gocad(std::istream& in, const std::string& label, SurfaceComplex& complex, const ReadOptions& options) {
  GocadParser(in, label, complex, options).parse();
}

}  // namespace geotet
