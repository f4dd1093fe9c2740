// PLY (Stanford polygon file format): ascii, binary_little_endian and
// binary_big_endian. The `vertex` element gives x, y, z (any numeric type, any
// other properties alongside); the `face` element gives a list property
// `vertex_indices` (or `vertex_index`). Every other element and property is
// skipped by its declared size, and elements may come in any order. One
// surface named after the file.
//
// Our own reader rather than OpenMesh's or CGAL's: those silently drop faces
// they cannot use and give no location in their errors.
#include <cmath>
#include <iterator>
#include <optional>

#include "geotet/model_io.hpp"
#include "reader_support.hpp"

namespace geotet {

using namespace formats;

namespace {

enum class Encoding { ascii, binary_little_endian, binary_big_endian };

enum class ScalarType { int8, uint8, int16, uint16, int32, uint32, float32, float64 };

std::optional<ScalarType> scalar_type_from_name(std::string_view name) {
  if (name == "char" || name == "int8") return ScalarType::int8;
  if (name == "uchar" || name == "uint8") return ScalarType::uint8;
  if (name == "short" || name == "int16") return ScalarType::int16;
  if (name == "ushort" || name == "uint16") return ScalarType::uint16;
  if (name == "int" || name == "int32") return ScalarType::int32;
  if (name == "uint" || name == "uint32") return ScalarType::uint32;
  if (name == "float" || name == "float32") return ScalarType::float32;
  if (name == "double" || name == "float64") return ScalarType::float64;
  return std::nullopt;
}

std::size_t size_of(ScalarType type) {
  switch (type) {
    case ScalarType::int8:
    case ScalarType::uint8: return 1;
    case ScalarType::int16:
    case ScalarType::uint16: return 2;
    case ScalarType::int32:
    case ScalarType::uint32:
    case ScalarType::float32: return 4;
    case ScalarType::float64: break;
  }
  return 8;
}

bool is_integer(ScalarType type) { return type != ScalarType::float32 && type != ScalarType::float64; }

// The value of a binary scalar whose bits were read as an unsigned number.
double as_double(ScalarType type, std::uint64_t bits) {
  switch (type) {
    case ScalarType::float32: return ByteCursor::float_from_bits(bits);
    case ScalarType::float64: return ByteCursor::double_from_bits(bits);
    case ScalarType::int8: return static_cast<std::int8_t>(bits);
    case ScalarType::int16: return static_cast<std::int16_t>(bits);
    case ScalarType::int32: return static_cast<std::int32_t>(bits);
    case ScalarType::uint8:
    case ScalarType::uint16:
    case ScalarType::uint32: break;
  }
  return static_cast<double>(bits);
}

long long as_integer(ScalarType type, std::uint64_t bits) {
  switch (type) {
    case ScalarType::int8: return static_cast<std::int8_t>(bits);
    case ScalarType::int16: return static_cast<std::int16_t>(bits);
    case ScalarType::int32: return static_cast<std::int32_t>(bits);
    default: break;  // unsigned (integer types only reach here: the header checks)
  }
  return static_cast<long long>(bits);
}

// What a property is to us.
enum class Role { skipped, x, y, z, face_corners };

struct Property {
  std::string name;
  ScalarType type = ScalarType::float32;  // of the items, for a list
  bool is_list = false;
  ScalarType count_type = ScalarType::uint8;
  Role role = Role::skipped;
  std::string description;  // "property 'x' of element 'vertex'", made once for messages
};

struct Element {
  std::string name;
  std::size_t count = 0;
  std::vector<Property> properties;
  std::uint32_t line = 0;  // of its header line, for messages
};

// The faces as the file gives them: corner indices (checked, from 0) and the
// line each face was read from (ascii only).
struct FileFaces {
  std::vector<std::uint32_t> corners;
  std::vector<std::uint32_t> sizes;
  std::vector<std::uint32_t> lines;
};

class PlyReader {
 public:
  PlyReader(std::istream& in, const std::string& label, const ReadOptions& options)
      : in_(in), reader_(in, label), label_(label), options_(options) {}

  void read(const std::string& stem, SurfaceComplex& complex) {
    read_header();
    if (encoding_ == Encoding::ascii)
      read_ascii_body();
    else
      read_binary_body();

    ComplexBuilder builder(complex);
    FileVertices vertices(builder, options_.max_elements, 0);
    vertices.reserve(points_.size());
    const FixedLocation at_file(label_);
    for (const Point& p : points_) vertices.add(at_file, p);
    SurfaceFaces faces(builder, label_, options_.max_elements);
    faces.select(stem);
    std::vector<std::uint32_t> ids;
    std::size_t first = 0;
    for (std::size_t f = 0; f < faces_.sizes.size(); ++f) {
      ids.clear();
      for (std::size_t k = first; k < first + faces_.sizes[f]; ++k)
        ids.push_back(vertices.id(at_file, faces_.corners[k]));
      first += faces_.sizes[f];
      faces.add_polygon(at_file, ids.data(), ids.size(), faces_.lines.empty() ? 0 : faces_.lines[f]);
    }
    faces.finish(at_file);
  }

 private:
  void read_header() {
    if (!reader_.next_line()) fail_empty_file(label_, "a PLY file");
    if (trim(reader_.line()) != "ply") reader_.fail("not a PLY file: the first line must be 'ply'");
    bool has_format = false;
    while (true) {
      std::string_view line;
      if (!next_content_line(reader_, line, '\0')) fail_truncated(reader_, "'end_header' to close the PLY header");
      const std::vector<std::string_view> words = split_words(line);
      const std::string_view keyword = words.front();
      if (keyword == "end_header") break;
      if (keyword == "comment" || keyword == "obj_info") continue;
      if (keyword == "format") {
        if (words.size() != 3) reader_.fail("expected 'format <ascii|binary_little_endian|binary_big_endian> 1.0'");
        if (words[1] == "ascii")
          encoding_ = Encoding::ascii;
        else if (words[1] == "binary_little_endian")
          encoding_ = Encoding::binary_little_endian;
        else if (words[1] == "binary_big_endian")
          encoding_ = Encoding::binary_big_endian;
        else
          reader_.fail("unknown PLY format " + printable(words[1]) +
                       "; expected ascii, binary_little_endian or binary_big_endian");
        has_format = true;
      } else if (keyword == "element") {
        if (words.size() != 3) reader_.fail("expected 'element <name> <count>'");
        Element element;
        element.name = std::string(words[1]);
        element.count = checked_count(reader_, parse_integer(reader_, words[2], "the element count"),
                                      "element '" + element.name + "'", options_.max_elements);
        element.line = reader_.line_number();
        elements_.push_back(std::move(element));
      } else if (keyword == "property") {
        if (elements_.empty()) reader_.fail("a property before any element");
        Property property = parse_property(words);
        property.description = "property '" + property.name + "' of element '" + elements_.back().name + "'";
        elements_.back().properties.push_back(std::move(property));
      } else {
        reader_.fail("unexpected " + printable(keyword) + " in the PLY header");
      }
    }
    if (!has_format) reader_.fail("the PLY header has no 'format' line");
    assign_roles();
  }

  Property parse_property(const std::vector<std::string_view>& words) {
    auto type = [&](std::string_view name) {
      const std::optional<ScalarType> t = scalar_type_from_name(name);
      if (!t)
        reader_.fail("unknown property type " + printable(name) +
                     "; expected char, uchar, short, ushort, int, uint, float, double (or int8 ... float64)");
      return *t;
    };
    Property property;
    if (words.size() == 5 && words[1] == "list") {
      property.is_list = true;
      property.count_type = type(words[2]);
      property.type = type(words[3]);
      if (!is_integer(property.count_type)) reader_.fail("a list's count type must be an integer type");
      property.name = std::string(words[4]);
    } else if (words.size() == 3 && words[1] != "list") {
      property.type = type(words[1]);
      property.name = std::string(words[2]);
    } else {
      reader_.fail("expected 'property <type> <name>' or 'property list <count type> <item type> <name>'");
    }
    return property;
  }

  // Finds the vertex coordinates and the face corners among the properties.
  void assign_roles() {
    const FixedLocation at_header(reader_.where());
    for (Element& element : elements_) {
      const FixedLocation at_element(label_ + ":" + std::to_string(element.line));
      if (element.name == "vertex") {
        if (vertex_element_) at_element.fail("a second 'vertex' element");
        vertex_element_ = &element;
        for (const Role role : {Role::x, Role::y, Role::z}) {
          const char* name = role == Role::x ? "x" : role == Role::y ? "y" : "z";
          Property* property = find_property(element, [&](const Property& p) { return p.name == name; });
          if (!property || property->is_list)
            at_element.fail(std::string("the vertex element has no scalar property '") + name + "'");
          property->role = role;
        }
      } else if (element.name == "face") {
        if (face_element_) at_element.fail("a second 'face' element");
        face_element_ = &element;
        Property* property = find_property(
            element, [](const Property& p) { return p.name == "vertex_indices" || p.name == "vertex_index"; });
        if (!property || !property->is_list)
          at_element.fail("the face element has no list property 'vertex_indices' (or 'vertex_index')");
        if (!is_integer(property->type)) at_element.fail("the face's vertex indices must have an integer type");
        property->role = Role::face_corners;
      }
    }
    if (!vertex_element_) at_header.fail("the PLY header declares no 'vertex' element");
  }

  template <class Match>
  static Property* find_property(Element& element, Match match) {
    auto it = std::find_if(element.properties.begin(), element.properties.end(), match);
    return it == element.properties.end() ? nullptr : &*it;
  }

  void start_element(const Element& element) {
    if (&element == vertex_element_) points_.reserve(reserve_hint(element.count));
    if (&element == face_element_) faces_.sizes.reserve(reserve_hint(element.count));
  }

  // A face's corner index, checked against the vertex count the header declares
  // (the vertices may come after the faces).
  template <class Location>
  void add_corner(const Location& at, long long index) {
    faces_.corners.push_back(static_cast<std::uint32_t>(checked_vertex_index(at, index, vertex_element_->count, 0)));
  }

  void read_ascii_body() {
    for (const Element& element : elements_) {
      if (element.properties.empty()) continue;  // its lines would be blank, and blank lines are skipped
      start_element(element);
      for (std::size_t i = 0; i < element.count; ++i) {
        std::string_view line;
        if (!next_content_line(reader_, line, '\0'))
          fail_truncated(reader_,
                         std::to_string(element.count) + " '" + element.name + "' lines, found " + std::to_string(i));
        read_ascii_instance(element, split_words(line));
      }
    }
  }

  void read_ascii_instance(const Element& element, const std::vector<std::string_view>& words) {
    std::size_t next = 0;
    auto take = [&](const Property& property) {
      if (next >= words.size()) reader_.fail("the line ends before " + property.description);
      return words[next++];
    };
    Point point{};
    for (const Property& property : element.properties) {
      if (!property.is_list) {
        const std::string_view word = take(property);
        if (property.role != Role::skipped)
          point[static_cast<int>(property.role) - static_cast<int>(Role::x)] =
              parse_double(reader_, word, property.name.c_str());
        continue;
      }
      const long long count = parse_integer(reader_, take(property), "a list count");
      if (count < 0 || static_cast<unsigned long long>(count) > words.size() - next)
        reader_.fail("list '" + property.name + "' declares " + std::to_string(count) + " values, the line has " +
                     std::to_string(words.size() - next) + " more");
      if (property.role == Role::face_corners) {
        check_polygon_size(reader_, count);
        for (long long k = 0; k < count; ++k)
          add_corner(reader_, parse_integer(reader_, words[next + k], "a vertex index"));
        faces_.sizes.push_back(static_cast<std::uint32_t>(count));
        faces_.lines.push_back(reader_.line_number());
      }
      next += static_cast<std::size_t>(count);
    }
    if (next != words.size())
      reader_.fail("the line has " + std::to_string(words.size() - next) + " values more than element '" +
                   element.name + "' declares");
    if (&element == vertex_element_) points_.push_back(point);
  }

  void read_binary_body() {
    // The header was read line by line; the data start right after it.
    const std::streamoff header_size = in_.tellg();
    const std::string data((std::istreambuf_iterator<char>(in_)), std::istreambuf_iterator<char>());
    ByteCursor cursor(data, label_, header_size > 0 ? static_cast<std::size_t>(header_size) : 0);
    const bool big_endian = encoding_ == Encoding::binary_big_endian;
    for (const Element& element : elements_) {
      if (element.properties.empty()) continue;
      // Lists may be empty, so each instance needs at least its scalars and list counts.
      std::size_t least_size = 0;
      for (const Property& p : element.properties) least_size += size_of(p.is_list ? p.count_type : p.type);
      if (element.count > cursor.remaining() / least_size)
        cursor.fail("element '" + element.name + "' declares " + std::to_string(element.count) +
                    " entries of at least " + std::to_string(least_size) + " bytes, but only " +
                    std::to_string(cursor.remaining()) + " bytes remain (is the file truncated?)");
      start_element(element);
      for (std::size_t i = 0; i < element.count; ++i) read_binary_instance(element, cursor, big_endian);
    }
  }

  void read_binary_instance(const Element& element, ByteCursor& cursor, bool big_endian) {
    Point point{};
    for (const Property& property : element.properties) {
      const std::size_t item_size = size_of(property.type);
      const std::string& what = property.description;
      if (!property.is_list) {
        if (property.role == Role::skipped) {
          cursor.skip(item_size, what);
          continue;
        }
        const std::size_t at = cursor.offset();
        const double value = as_double(property.type, cursor.read_bits(item_size, big_endian, what));
        if (!std::isfinite(value)) cursor.fail_at(at, property.name + " is not a finite number (NaN or infinite)");
        point[static_cast<int>(property.role) - static_cast<int>(Role::x)] = value;
        continue;
      }
      const std::size_t at = cursor.offset();
      const long long count =
          as_integer(property.count_type, cursor.read_bits(size_of(property.count_type), big_endian, what));
      if (count < 0) cursor.fail_at(at, "list '" + property.name + "' has a negative count " + std::to_string(count));
      if (static_cast<unsigned long long>(count) > cursor.remaining() / item_size)
        cursor.fail_at(at, "list '" + property.name + "' declares " + std::to_string(count) + " values of " +
                               std::to_string(item_size) + " bytes, only " + std::to_string(cursor.remaining()) +
                               " bytes remain (is the file truncated?)");
      if (property.role != Role::face_corners) {
        cursor.skip(static_cast<std::size_t>(count) * item_size, what);
        continue;
      }
      check_polygon_size(cursor.at(at), count);
      for (long long k = 0; k < count; ++k) {
        const std::size_t corner_at = cursor.offset();
        const long long index = as_integer(property.type, cursor.read_bits(item_size, big_endian, what));
        add_corner(cursor.at(corner_at), index);
      }
      faces_.sizes.push_back(static_cast<std::uint32_t>(count));
    }
    if (&element == vertex_element_) points_.push_back(point);
  }

  std::istream& in_;
  TextReader reader_;
  std::string label_;
  const ReadOptions& options_;
  Encoding encoding_ = Encoding::ascii;
  std::vector<Element> elements_;
  const Element* vertex_element_ = nullptr;
  const Element* face_element_ = nullptr;
  std::vector<Point> points_;
  FileFaces faces_;
};

}  // namespace

void read_ply(std::istream& in, const std::string& label, const std::string& stem, SurfaceComplex& complex,
              const ReadOptions& options) {
  PlyReader(in, label, options).read(stem, complex);
}

}  // namespace geotet
