// Checks a VTK file before VTK reads it. VTK trusts the sizes a file declares:
// it allocates (and often fills) what they ask for before it reads the data,
// and VTK 9.1's legacy reader crashes after a cell list or an allocation that
// fails. So the declared sizes are checked against the file's size and
// options.max_elements first, and legacy cell lists against their own
// declarations, each failure a ParseError at "file:line".
#include "vtk_size_checks.hpp"

#include <vtkLZ4DataCompressor.h>
#include <vtkLZMADataCompressor.h>
#include <vtkNew.h>
#include <vtkSmartPointer.h>
#include <vtkXMLDataElement.h>
#include <vtkXMLDataParser.h>
#include <vtkZLibDataCompressor.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "reader_support.hpp"

namespace geotet::formats {

namespace {

// A byte offset in the file, told as "file:line" when a check fails there
// (the line is counted only then).
struct LineAt {
  const std::string& label;
  std::string_view content;
  std::size_t offset;

  [[noreturn]] void fail(const std::string& message) const {
    const auto end = content.begin() + static_cast<std::ptrdiff_t>(std::min(offset, content.size()));
    throw ParseError(label + ":" + std::to_string(std::count(content.begin(), end, '\n') + 1), message);
  }
};

// A declared count of values: within the limit, and no more than the file can
// hold at `values_per_byte` (a zlib stream expands about 1032 times at most;
// an uncompressed bit array holds 8 values a byte).
template <class Location>
void check_declared_count(const Location& at, long long count, const std::string& what, std::size_t file_size,
                          std::size_t values_per_byte, std::size_t max_elements) {
  checked_count(at, count, what, max_elements);
  if (static_cast<unsigned long long>(count) / values_per_byte > file_size)
    at.fail(what + " count " + std::to_string(count) + " is more than a file of " + std::to_string(file_size) +
            " bytes can hold (is the file corrupt?)");
}

// The integer `text` starts with, as `>>` reads it (VTK reads counts so), and
// whether it is all of `text`. Too large a value reads as the largest.
inline std::optional<long long> leading_integer(std::string_view text, bool* whole = nullptr) {
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  long long value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error == std::errc::invalid_argument) return std::nullopt;
  if (whole) *whole = end == text.data() + text.size();
  return error == std::errc::result_out_of_range ? std::numeric_limits<long long>::max() : value;
}

inline std::optional<long long> whole_integer(std::string_view text) {
  bool whole = false;
  const std::optional<long long> value = leading_integer(text, &whole);
  return whole ? value : std::nullopt;
}

inline bool is_number(std::string_view text) {
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  double value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  return error == std::errc() && end == text.data() + text.size() && !text.empty();
}

// XML files, parsed by VTK's own XML parser (which does not read the arrays),
// for what vtkXMLPolyDataReader and vtkXMLUnstructuredGridReader size before
// they read the data: the NumberOf... counts of each Piece; each array's
// components times tuples; the block count of each compressed array (VTK
// fills a table that long); and the connectivity lengths the last cell
// offsets give.
class XmlCountCheck {
 public:
  XmlCountCheck(const std::string& content, const std::string& label, std::size_t max_elements)
      : content_(content), label_(label), max_elements_(max_elements) {}

  void run() {
    std::istringstream stream(content_);
    vtkNew<vtkXMLDataParser> parser;
    parser->SetStream(&stream);
    if (!parser->Parse()) return;  // the reader reports it
    vtkXMLDataElement* root = parser->GetRootElement();
    if (!root || !use_compressor(*parser, root->GetAttribute("compressor"))) return;
    parser_ = parser;
    root_ = root;
    check_children(*root, 1);
  }

 private:
  static constexpr std::size_t kZlibExpansion = 1032;  // what a zlib stream expands at most

  // False for a compressor VTK does not know (the reader reports it).
  static bool use_compressor(vtkXMLDataParser& parser, const char* name) {
    vtkSmartPointer<vtkDataCompressor> compressor;
    if (!name) return true;
    if (std::strcmp(name, "vtkZLibDataCompressor") == 0) compressor = vtkSmartPointer<vtkZLibDataCompressor>::New();
    if (std::strcmp(name, "vtkLZ4DataCompressor") == 0) compressor = vtkSmartPointer<vtkLZ4DataCompressor>::New();
    if (std::strcmp(name, "vtkLZMADataCompressor") == 0) compressor = vtkSmartPointer<vtkLZMADataCompressor>::New();
    parser.SetCompressor(compressor);
    return compressor != nullptr;
  }

  LineAt at(vtkXMLDataElement& element) const {
    return {label_, content_, static_cast<std::size_t>(std::max<vtkTypeInt64>(element.GetXMLByteIndex(), 0))};
  }

  void check(vtkXMLDataElement& element, long long count, const std::string& what) const {
    check_declared_count(at(element), count, what, content_.size(), kZlibExpansion, max_elements_);
  }

  // `items`: the most points or cells of the enclosing Piece, the tuples its arrays may have.
  void check_children(vtkXMLDataElement& element, long long items) const {
    for (int i = 0; i < element.GetNumberOfNestedElements(); ++i) {
      vtkXMLDataElement& child = *element.GetNestedElement(i);
      if (std::strcmp(child.GetName(), "Piece") == 0) {
        const long long piece_items = check_piece_counts(child);
        check_children(child, piece_items);  // before the offsets are read: their headers are checked there
        check_blocks_present(child);
        check_ascii_cell_data(child);
        check_connectivity_lengths(child);
        continue;
      }
      if (std::strcmp(child.GetName(), "DataArray") == 0) {
        check_array(child, items);
        if (std::strcmp(element.GetName(), "Points") == 0) check_points_array(child);
      }
      check_children(child, items);
    }
  }

  long long check_piece_counts(vtkXMLDataElement& piece) const {
    long long most = 1;
    for (const char* kind : {"Points", "Verts", "Lines", "Strips", "Polys", "Cells"}) {
      const std::string attribute = std::string("NumberOf") + kind;
      long long count = 0;
      if (!piece.GetScalarAttribute(attribute.c_str(), count)) continue;
      check(piece, count, attribute);
      most = std::max(most, count);
    }
    return most;
  }

  // VTK 9.1 dereferences a null block table when a compressed array that must
  // hold values (the points, the cell arrays of a piece with cells, point and
  // cell data) declares no blocks.
  void check_blocks_present(vtkXMLDataElement& piece) const {
    if (!root_->GetAttribute("compressor")) return;
    long long points = 0, cells = 0;
    piece.GetScalarAttribute("NumberOfPoints", points);
    for (const char* kind : {"Verts", "Lines", "Strips", "Polys", "Cells"}) {
      long long n = 0;
      piece.GetScalarAttribute((std::string("NumberOf") + kind).c_str(), n);
      cells += std::max(n, 0LL);
      if (vtkXMLDataElement* arrays = piece.FindNestedElementWithName(kind); arrays && n > 0) require_blocks(*arrays);
    }
    const std::pair<const char*, long long> holders[] = {
        {"Points", points}, {"PointData", points}, {"CellData", cells}};
    for (const auto& [name, count] : holders)
      if (vtkXMLDataElement* arrays = piece.FindNestedElementWithName(name); arrays && count > 0)
        require_blocks(*arrays);
  }

  // VTK 9.1 also dereferences a null when it cannot read a cell data array
  // (too few values, or one that is not a number of its type), and leaks the
  // array when it cannot read a cell list's offsets or types: the ASCII ones
  // are read here first. (Binary ones are not; see docs/RELIABILITY.md.)
  void check_ascii_cell_data(vtkXMLDataElement& piece) const {
    long long cells = 0;
    for (const char* kind : {"Verts", "Lines", "Strips", "Polys", "Cells"}) {
      long long n = 0;
      piece.GetScalarAttribute((std::string("NumberOf") + kind).c_str(), n);
      cells += std::max(n, 0LL);
      vtkXMLDataElement* list = n > 0 ? piece.FindNestedElementWithName(kind) : nullptr;
      for (int i = 0; list && i < list->GetNumberOfNestedElements(); ++i) {
        vtkXMLDataElement& array = *list->GetNestedElement(i);
        const char* name = array.GetAttribute("Name");
        // Offsets and types: one a cell; connectivity: as many as the offsets say (checked elsewhere).
        const bool per_cell = name && (std::strcmp(name, "offsets") == 0 || std::strcmp(name, "types") == 0);
        check_ascii_values(array, n, per_cell ? n : 0, std::string(kind) + " array");
      }
    }
    vtkXMLDataElement* data = piece.FindNestedElementWithName("CellData");
    for (int i = 0; data && cells > 0 && i < data->GetNumberOfNestedElements(); ++i) {
      vtkXMLDataElement& array = *data->GetNestedElement(i);
      long long components = 1;
      array.GetScalarAttribute("NumberOfComponents", components);
      check_ascii_values(array, cells, cells * std::max(components, 1LL), "cell data array");
    }
  }

  // An ASCII DataArray of numbers: every word a value of its type, and at
  // least `needed` of them (for a piece of `cells` cells). Other arrays are left to VTK.
  void check_ascii_values(vtkXMLDataElement& array, long long cells, long long needed, const std::string& what) const {
    const char* format = array.GetAttribute("format");
    const char* type = array.GetAttribute("type");
    if (std::strcmp(array.GetName(), "DataArray") != 0 || !format || std::strcmp(format, "ascii") != 0 || !type ||
        std::strcmp(type, "String") == 0)
      return;
    const std::string name = what + " " + printable(array.GetAttribute("Name") ? array.GetAttribute("Name") : "");
    const std::size_t start = element_data_start(array);
    const std::string_view text = start == std::string::npos
                                      ? std::string_view()
                                      : std::string_view(content_).substr(start, content_.find('<', start) - start);
    long long values = 0;
    for (std::size_t pos = 0; pos < text.size();) {
      pos = text.find_first_not_of(" \t\r\n", pos);
      if (pos == std::string_view::npos) break;
      const std::size_t end = std::min(text.find_first_of(" \t\r\n", pos), text.size());
      if (!fits_type(text.substr(pos, end - pos), type))
        at(array).fail(name + ": " + printable(text.substr(pos, end - pos)) + " is not a value of type " + type);
      ++values;
      pos = end;
    }
    if (values < needed)
      at(array).fail(name + " has " + std::to_string(values) + " values; the piece's " + std::to_string(cells) +
                     " cells need " + std::to_string(needed));
  }

  // Whether an ASCII word reads as a value of the named VTK XML type.
  static bool fits_type(std::string_view word, const char* type) {
    if (std::strncmp(type, "Float", 5) == 0) {  // VTK reads with >>, which takes no nan or inf
      double value = 0;
      const auto [end, error] = std::from_chars(word.data(), word.data() + word.size(), value);
      return error == std::errc() && end == word.data() + word.size() && std::isfinite(value);
    }
    if (std::strncmp(type, "Int", 3) != 0 && std::strncmp(type, "UInt", 4) != 0) return true;  // Bit
    const bool is_unsigned = type[0] == 'U';
    const int bits = std::atoi(type + (is_unsigned ? 4 : 3));
    if (is_unsigned) {
      unsigned long long value = 0;
      const auto [end, error] = std::from_chars(word.data(), word.data() + word.size(), value);
      return error == std::errc() && end == word.data() + word.size() && (bits == 64 || value < (1ULL << bits));
    }
    long long value = 0;
    const auto [end, error] = std::from_chars(word.data(), word.data() + word.size(), value);
    return error == std::errc() && end == word.data() + word.size() &&
           (bits == 64 || (value >= -(1LL << (bits - 1)) && value < (1LL << (bits - 1))));
  }

  void require_blocks(vtkXMLDataElement& arrays) const {
    for (int i = 0; i < arrays.GetNumberOfNestedElements(); ++i) {
      vtkXMLDataElement& array = *arrays.GetNestedElement(i);
      if (std::strcmp(array.GetName(), "DataArray") != 0) continue;
      const std::vector<std::uint64_t> header = header_start(array);
      if (!header.empty() && header[0] == 0)
        at(array).fail("compressed array " + printable(array.GetAttribute("Name") ? array.GetAttribute("Name") : "") +
                       " declares no blocks, but its " + arrays.GetName() + " must hold values (is the file corrupt?)");
    }
  }

  void check_connectivity_lengths(vtkXMLDataElement& piece) const {
    for (const char* kind : {"Verts", "Lines", "Strips", "Polys", "Cells"}) {  // Cells: an UnstructuredGrid
      long long cells = 0;
      vtkXMLDataElement* cell_arrays = piece.FindNestedElementWithName(kind);
      vtkXMLDataElement* offsets =
          cell_arrays ? cell_arrays->FindNestedElementWithNameAndAttribute("DataArray", "Name", "offsets") : nullptr;
      if (!offsets || !piece.GetScalarAttribute((std::string("NumberOf") + kind).c_str(), cells) || cells <= 0)
        continue;
      if (const std::optional<long long> last = last_value(*offsets, cells))
        check(*offsets, *last, std::string(kind) + " connectivity");
    }
  }

  // VTK 9.1 leaks the array (and its vtkPoints) when it cannot set points of
  // another width, and its message does not say where: say it first.
  void check_points_array(vtkXMLDataElement& array) const {
    long long components = 1;  // VTK's default
    array.GetScalarAttribute("NumberOfComponents", components);
    if (components != 3)
      at(array).fail("the Points array has NumberOfComponents=\"" + std::to_string(components) +
                     "\"; points need 3 (x y z)");
  }

  void check_array(vtkXMLDataElement& array, long long items) const {
    // VTK 9.1 dereferences the null array it makes of an unknown type (in FieldData).
    static constexpr std::array<std::string_view, 12> kTypes = {"Int8",    "Int16",   "Int32",  "Int64",
                                                                "UInt8",   "UInt16",  "UInt32", "UInt64",
                                                                "Float32", "Float64", "String", "Bit"};
    const char* type = array.GetAttribute("type");
    if (!type || std::find(kTypes.begin(), kTypes.end(), std::string_view(type)) == kTypes.end())
      at(array).fail("unknown DataArray type " + printable(type ? type : "") +
                     "; expected Int8 ... Int64, UInt8 ... UInt64, Float32, Float64, String or Bit");
    // VTK 9.1 reads no data for an unknown format and then dereferences it (fuzz finding).
    const char* format = array.GetAttribute("format");
    if (format && std::strcmp(format, "ascii") != 0 && std::strcmp(format, "binary") != 0 &&
        std::strcmp(format, "appended") != 0)
      at(array).fail("unknown DataArray format " + printable(format) + "; expected ascii, binary or appended");
    long long components = 1, tuples = items;
    array.GetScalarAttribute("NumberOfComponents", components);
    array.GetScalarAttribute("NumberOfTuples", tuples);
    check(array, components, "NumberOfComponents");
    check(array, tuples, "NumberOfTuples");
    // A product too large for long long is clamped rather than overflowed.
    const long long values = components > 0 && tuples > std::numeric_limits<long long>::max() / components
                                 ? std::numeric_limits<long long>::max()
                                 : components * tuples;
    check(array, values, "array value");
    if (!root_->GetAttribute("compressor")) return;
    // VTK sizes a table by the block count, buffers by the block sizes, and divides by the block size.
    const std::vector<std::uint64_t> header = header_start(array);
    const char* name = array.GetAttribute("Name");
    const std::string what = "compressed array " + printable(name ? name : "");
    auto fail = [&](const std::string& problem) { at(array).fail(what + " " + problem + " (is the file corrupt?)"); };
    if (header.size() > 0 && header[0] > content_.size() / header_word_size())
      fail("declares " + std::to_string(header[0]) + " blocks, more than a file of " + std::to_string(content_.size()) +
           " bytes can hold");
    if (header.size() > 1 && header[0] > 0 && (header[1] == 0 || header[1] / kZlibExpansion > content_.size()))
      fail("declares blocks of " + std::to_string(header[1]) + " bytes");
    if (header.size() > 2 && header[2] > header[1])
      fail("declares a last block of " + std::to_string(header[2]) + " bytes, more than its blocks of " +
           std::to_string(header[1]));
  }

  // A compressed array's header: words (UInt32 or UInt64) giving its block
  // count, the block sizes, then one compressed size a block.
  std::size_t header_word_size() const {
    const char* type = root_->GetAttribute("header_type");
    return type && std::strcmp(type, "UInt64") == 0 ? 8 : 4;
  }

  // The first words of the header of a binary or appended array, as many of
  // the block count, the block size and the last block's size as can be found.
  std::vector<std::uint64_t> header_start(vtkXMLDataElement& array) const {
    const char* format = array.GetAttribute("format");
    std::size_t start = 0;
    bool base64 = true;
    if (format && std::strcmp(format, "binary") == 0) {
      start = element_data_start(array);
    } else if (format && std::strcmp(format, "appended") == 0) {
      vtkXMLDataElement* appended = root_->FindNestedElementWithName("AppendedData");
      vtkTypeInt64 offset = 0;
      if (!appended || !array.GetScalarAttribute("offset", offset) || offset < 0) return {};
      const char* encoding = appended->GetAttribute("encoding");
      base64 = !encoding || std::strcmp(encoding, "raw") != 0;
      start = element_data_start(*appended);  // VTK skips one character there, the '_' by convention
      start = start == std::string::npos ? start : start + 1 + static_cast<std::size_t>(offset);
    } else {
      return {};
    }
    const std::size_t word_size = header_word_size();
    if (start == std::string::npos || start >= content_.size()) return {};
    const std::string bytes = base64 ? decode_base64(std::string_view(content_).substr(start, 4 * word_size))
                                     : content_.substr(start, 3 * word_size);
    const char* byte_order = root_->GetAttribute("byte_order");
    const bool big_endian = byte_order && std::strcmp(byte_order, "BigEndian") == 0;
    ByteCursor cursor(bytes, label_);
    std::vector<std::uint64_t> words;
    while (words.size() < 3 && cursor.remaining() >= word_size)
      words.push_back(cursor.read_bits(word_size, big_endian, "a header word"));
    return words;
  }

  // Where VTK's parser finds an element's data: after the '>' of its tag and any white space.
  std::size_t element_data_start(vtkXMLDataElement& element) const {
    const std::size_t tag_end =
        content_.find('>', static_cast<std::size_t>(std::max<vtkTypeInt64>(element.GetXMLByteIndex(), 0)));
    return tag_end == std::string::npos ? tag_end : content_.find_first_not_of(" \t\r\n", tag_end + 1);
  }

  // Decodes groups of four base64 characters as VTK does: '=' counts as a
  // zero digit, and cuts its group short only in the group's last two places.
  static std::string decode_base64(std::string_view text) {
    auto digit = [](char c) -> int {
      if (c >= 'A' && c <= 'Z') return c - 'A';
      if (c >= 'a' && c <= 'z') return c - 'a' + 26;
      if (c >= '0' && c <= '9') return c - '0' + 52;
      return c == '+' ? 62 : c == '/' ? 63 : c == '=' ? 0 : -1;
    };
    std::string out;
    for (std::size_t i = 0; i + 4 <= text.size(); i += 4) {
      std::uint32_t group = 0;
      for (std::size_t k = 0; k < 4; ++k) {
        const int d = digit(text[i + k]);
        if (d < 0) return out;
        group = group << 6 | static_cast<std::uint32_t>(d);
      }
      const int bytes = text[i + 2] == '=' ? 1 : text[i + 3] == '=' ? 2 : 3;
      for (int b = 0; b < bytes; ++b) out += static_cast<char>((group >> (16 - 8 * b)) & 0xff);
    }
    return out;
  }

  // Whether a compressed array's header declares at least `bytes` of data.
  bool compressed_holds(vtkXMLDataElement& array, std::uint64_t bytes) const {
    const std::vector<std::uint64_t> header = header_start(array);
    if (header.size() < 3 || header[0] == 0) return false;
    const std::uint64_t last_block = header[2] != 0 ? header[2] : header[1];
    return bytes <= (header[0] - 1) * header[1] + last_block;
  }

  // The last of the `count` values of an integer array, when it can be read.
  std::optional<long long> last_value(vtkXMLDataElement& array, long long count) const {
    int type = 0;
    if (!array.GetWordTypeAttribute("type", type)) return std::nullopt;
    std::array<unsigned char, 8> word{};
    if (parser_->GetWordTypeSize(type) > word.size()) return std::nullopt;
    const char* format = array.GetAttribute("format");
    const auto last = static_cast<vtkTypeUInt64>(count - 1);
    // VTK 9.1 dereferences a null block table reading past what a compressed
    // header declares: read only what it holds (else the reader reports it).
    if (root_->GetAttribute("compressor") && !compressed_holds(array, (last + 1) * parser_->GetWordTypeSize(type)))
      return std::nullopt;
    std::size_t read = 0;
    vtkTypeInt64 offset = 0;
    if (format && std::strcmp(format, "appended") == 0) {
      if (array.GetScalarAttribute("offset", offset))
        read = parser_->ReadAppendedData(offset, word.data(), last, 1, type);
    } else {
      read = parser_->ReadInlineData(&array, format && std::strcmp(format, "ascii") == 0, word.data(), last, 1, type);
    }
    if (read != 1) return std::nullopt;
    switch (type) {
      case VTK_TYPE_INT8: return as<std::int8_t>(word);
      case VTK_TYPE_UINT8: return as<std::uint8_t>(word);
      case VTK_TYPE_INT16: return as<std::int16_t>(word);
      case VTK_TYPE_UINT16: return as<std::uint16_t>(word);
      case VTK_TYPE_INT32: return as<std::int32_t>(word);
      case VTK_TYPE_UINT32: return as<std::uint32_t>(word);
      case VTK_TYPE_INT64: return as<std::int64_t>(word);
      case VTK_TYPE_UINT64: return static_cast<long long>(std::min<std::uint64_t>(as<std::uint64_t>(word), INT64_MAX));
      default: return std::nullopt;  // the reader refuses other offset types
    }
  }

  // The parser has put the word in this machine's byte order.
  template <class T>
  static T as(const std::array<unsigned char, 8>& word) {
    T value;
    std::memcpy(&value, word.data(), sizeof value);
    return value;
  }

  const std::string& content_;
  const std::string& label_;
  std::size_t max_elements_;
  vtkXMLDataParser* parser_ = nullptr;
  vtkXMLDataElement* root_ = nullptr;
};

// Legacy files. The geometry is walked as vtkPolyDataReader reads it (words
// separated by white space, keywords matched by their start, binary blocks
// after the end of their keyword line): every count is checked, and for
// versions before 5 each cell list is checked whole and well formed (per cell
// a point count, then that many ids), as VTK 9.1 reads past a cell that runs
// beyond its list and crashes after a list it cannot read. In the attribute
// data after CELL_DATA / POINT_DATA, the counts on every keyword line are checked.
class LegacyLayoutCheck {
 public:
  LegacyLayoutCheck(std::string_view content, const std::string& label, std::size_t max_elements)
      : content_(content), label_(label), max_elements_(max_elements) {}

  void run() {
    const std::string_view version = rest_of_line();
    rest_of_line();  // the title
    binary_ = to_lower(word()) == "binary";
    int major = 0, minor = 0;  // parsed as VTK does, which reads counted cell lists unless it finds 5 or later
    counted_cells_ =
        std::sscanf(std::string(version).c_str(), "# vtk DataFile Version %d.%d", &major, &minor) != 2 || major < 5;
    if (!starts_with(to_lower(word()), "dataset") || !starts_with(to_lower(word()), "polydata")) return;  // VTK says so
    if (check_geometry()) check_attribute_lines();
  }

 private:
  static bool starts_with(std::string_view text, std::string_view prefix) {
    return text.substr(0, prefix.size()) == prefix;
  }
  static bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f'; }

  // True when the rest is left for check_attribute_lines(): at CELL_DATA or
  // POINT_DATA, or at field data this walk does not follow.
  bool check_geometry() {
    while (true) {
      const std::size_t keyword_at = skip_blanks();
      const std::string keyword = to_lower(word());
      const LineAt at{label_, content_, keyword_at};
      if (starts_with(keyword, "points")) {
        const std::size_t points = count(at, "points");
        skip_values(at, "points", points * 3, value_size(at, "points"));
      } else if (starts_with(keyword, "vertices") || starts_with(keyword, "lines") ||
                 starts_with(keyword, "polygons") || starts_with(keyword, "triangle_strips")) {
        const std::string what = keyword.substr(0, keyword.find_first_of("0123456789"));
        const std::size_t cells = count(at, what), values = count(at, what);
        if (counted_cells_)
          check_cell_shape(at, what, cells, cell_values(at, what, values));
        else
          skip_offsets_and_connectivity(at, what, cells, values);
      } else if (starts_with(keyword, "field")) {
        if (!skip_numeric_field(at)) return true;
      } else {
        pos_ = keyword_at;
        return starts_with(keyword, "cell_data") || starts_with(keyword, "point_data");  // anything else VTK reports
      }
    }
  }

  // Lines that start with a word (not data): the product of their integers is
  // what VTK allocates, times the CELL_DATA / POINT_DATA count for some.
  void check_attribute_lines() {
    unsigned long long section_count = 1;
    std::string previous;  // the keyword of the last keyword line
    while (pos_ < content_.size()) {
      const std::size_t line_start = pos_;
      const std::vector<std::string_view> words = split_words(trim(rest_of_line()));
      if (words.empty() || !std::isalpha(static_cast<unsigned char>(words[0][0]))) continue;
      const std::string keyword = to_lower(words[0]);
      const LineAt at{label_, content_, line_start};
      // LOOKUP_TABLE after SCALARS names a table; anywhere else it is one,
      // LOOKUP_TABLE <name> <size> and size RGBA values. VTK 9.1 leaks the
      // table when it cannot read them, so they are checked here. VTK reads
      // words, and a number ends where a letter starts ("0LOOKUP_TABLE"), so
      // the keyword is looked for in every word of the line.
      for (std::size_t k = 0; k < words.size(); ++k) {
        std::string_view w = words[k];
        bool whole = false;
        if (leading_integer(w, &whole) && !whole) w.remove_prefix(w.find_first_not_of("+-0123456789"));
        if (to_lower(w) != "lookup_table" || (k == 0 && previous == "scalars")) continue;
        check_lookup_table(at,
                           std::vector<std::string_view>(words.begin() + static_cast<std::ptrdiff_t>(k), words.end()));
        break;
      }
      previous = keyword;
      unsigned long long values = 1;
      for (std::size_t k = 1; k < words.size(); ++k) {
        const std::optional<long long> n = leading_integer(words[k]);
        if (!n) continue;
        check_declared_count(at, *n, keyword, content_.size(), 8, max_elements_);
        values = std::min<unsigned long long>(values * static_cast<unsigned long long>(std::max(*n, 1LL)), 1ULL << 62);
      }
      if (keyword == "cell_data" || keyword == "point_data") section_count = values;
      if (keyword == "scalars" || keyword == "color_scalars" || keyword == "texture_coordinates")
        values = std::min(values * section_count, 1ULL << 62);
      check_declared_count(at, static_cast<long long>(values), keyword + " value", content_.size(), 8, max_elements_);
    }
  }

  void check_lookup_table(const LineAt& at, const std::vector<std::string_view>& words) const {
    const std::optional<long long> size = words.size() >= 3 ? whole_integer(words[2]) : std::nullopt;
    if (!size || *size < 0)
      at.fail("expected LOOKUP_TABLE <name> <size>, found " + printable(std::string(words.size() > 1 ? words[1] : "")) +
              (words.size() > 2 ? " " + printable(std::string(words[2])) : std::string()));
    // Binary: four bytes (RGBA) an entry after the line; ASCII: at least four characters.
    const unsigned long long needed = 4ULL * static_cast<unsigned long long>(*size);
    if (needed > content_.size() - pos_)
      at.fail("the lookup table declares " + std::to_string(*size) + " entries (" + std::to_string(needed) +
              " bytes at least), the file ends " + std::to_string(content_.size() - pos_) + " bytes after it");
  }

  std::size_t skip_blanks() {
    while (pos_ < content_.size() && is_blank(content_[pos_])) ++pos_;
    return pos_;
  }
  std::string_view word() {
    const std::size_t start = skip_blanks();
    while (pos_ < content_.size() && !is_blank(content_[pos_])) ++pos_;
    return content_.substr(start, pos_ - start);
  }
  std::string_view rest_of_line() {
    const std::size_t end = std::min(content_.find('\n', pos_), content_.size());
    const std::string_view line = content_.substr(pos_, end - pos_);
    pos_ = std::min(end + 1, content_.size());
    return line;
  }

  std::size_t count(const LineAt& at, const std::string& what) {
    const std::string_view text = word();
    const std::optional<long long> n = whole_integer(text);
    if (!n) at.fail("expected a count after " + what + ", found " + printable(text));
    check_declared_count(at, *n, what, content_.size(), 8, max_elements_);
    return static_cast<std::size_t>(*n);
  }

  // FIELD <name> <arrays>, then per array: <name> <components> <tuples> <type> and its values.
  // False at an array of strings or other non-numbers (left to the line checks).
  bool skip_numeric_field(const LineAt& at) {
    word();  // the field's name
    const std::size_t arrays = count(at, "field arrays");
    for (std::size_t a = 0; a < arrays; ++a) {
      const std::size_t array_at = skip_blanks();
      const LineAt at_array{label_, content_, array_at};
      word();  // the array's name
      const std::size_t components = count(at_array, "components"), tuples = count(at_array, "tuples");
      const std::size_t type_at = pos_;
      const std::string_view type_name = word();
      const std::size_t size = numeric_size(type_name);
      if (size == 0) {
        // VTK 9.1's polydata reader crashes (a null field data) when a FIELD
        // before the cell data cannot be read: a type it does not read stops here.
        if (!is_other_array_type(type_name))
          at_array.fail("unknown data type " + printable(type_name) +
                        " for a field array; expected a numeric type (float, double, int, ...), string or bit");
        pos_ = type_at;
        return false;
      }
      const unsigned long long values = static_cast<unsigned long long>(components) * tuples;  // both below 2^32
      check_declared_count(at_array, static_cast<long long>(values), "field array value", content_.size(), 8,
                           max_elements_);
      skip_values(at_array, "field array", static_cast<std::size_t>(values), size);
    }
    return true;
  }

  // Bytes of a value of a numeric legacy type; 0 for another.
  static std::size_t numeric_size(std::string_view type_name) {
    const std::string type = to_lower(type_name);
    if (type == "char" || type == "signed_char" || type == "unsigned_char") return 1;
    if (type == "short" || type == "unsigned_short") return 2;
    if (type == "int" || type == "unsigned_int" || type == "float" || type == "vtktypeint32" || type == "vtktypeuint32")
      return 4;
    if (type == "long" || type == "unsigned_long" || type == "double" || type == "vtkidtype" ||
        type == "vtktypeint64" || type == "vtktypeuint64")
      return 8;
    return 0;
  }

  // The legacy array types other than the numeric ones that VTK reads.
  static bool is_other_array_type(std::string_view type_name) {
    const std::string type = to_lower(type_name);
    return type == "string" || type == "utf8_string" || type == "bit" || type == "variant";
  }

  // Bytes of a value of the numeric type named by the next word. (A type VTK
  // does not know stops here: VTK 9.1 crashes after refusing one.)
  std::size_t value_size(const LineAt& at, const std::string& what) {
    const std::string_view type_name = word();
    if (const std::size_t size = numeric_size(type_name)) return size;
    at.fail("unknown data type " + printable(type_name) + " for " + what +
            "; expected float, double, int, long, vtktypeint64 or another numeric type");
  }

  // Steps over `count` values: numbers in ASCII, a block of `value_size`
  // bytes each after the end of the line in binary.
  void skip_values(const LineAt& at, const std::string& what, std::size_t count, std::size_t value_size) {
    if (binary_) {
      rest_of_line();
      if (count > (content_.size() - pos_) / value_size)
        at.fail(what + " needs " + std::to_string(count * value_size) + " bytes, only " +
                std::to_string(content_.size() - pos_) + " follow (is the file truncated?)");
      pos_ += count * value_size;
      return;
    }
    for (std::size_t v = 0; v < count; ++v) {
      const std::string_view text = list_word(at, what, count, v);
      if (!is_number(text)) fail_list_word(what, text, "a number");
    }
  }

  // The v-th of the `count` words of an ASCII list.
  std::string_view list_word(const LineAt& at, const std::string& what, std::size_t count, std::size_t v) {
    const std::string_view text = word();
    if (text.empty())
      at.fail(what + " declares " + std::to_string(count) + " values, the file ends after " + std::to_string(v) +
              " (is the file truncated?)");
    return text;
  }

  [[noreturn]] void fail_list_word(const std::string& what, std::string_view text, const char* expected) const {
    LineAt{label_, content_, static_cast<std::size_t>(text.data() - content_.data())}.fail(
        std::string("expected ") + expected + " in the " + what + " list, found " + printable(text) +
        " (does the list have as many values as its keyword line declares?)");
  }

  // Version 5 cells: OFFSETS <type> and CONNECTIVITY <type>, each with its values.
  void skip_offsets_and_connectivity(const LineAt& at, const std::string& what, std::size_t offsets,
                                     std::size_t connectivity) {
    for (const auto& [array, values] : {std::pair{"OFFSETS", offsets}, std::pair{"CONNECTIVITY", connectivity}}) {
      const std::string_view keyword = word();
      if (to_lower(keyword) != to_lower(array))
        at.fail(std::string("expected ") + array + " <type> in the " + what + " cells, found " + printable(keyword));
      skip_values(at, what + " " + array, values, value_size(at, what + " " + array));
    }
  }

  // The `count` integers of a counted cell list: ASCII words, or big-endian
  // int32 after the end of the line in binary.
  std::vector<long long> cell_values(const LineAt& at, const std::string& what, std::size_t count) {
    std::vector<long long> values;
    values.reserve(reserve_hint(count));
    if (binary_) {
      skip_values(at, what, count, 4);
      const std::size_t block_start = pos_ - count * 4;
      ByteCursor cursor(content_.substr(block_start, count * 4), label_, block_start);
      for (std::size_t v = 0; v < count; ++v)
        values.push_back(static_cast<std::int32_t>(cursor.read_bits(4, true, what + " values")));
      return values;
    }
    for (std::size_t v = 0; v < count; ++v) {
      const std::string_view text = list_word(at, what, count, v);
      const std::optional<long long> value = whole_integer(text);
      if (!value || *value != static_cast<std::int32_t>(*value)) fail_list_word(what, text, "an integer");
      values.push_back(*value);
    }
    return values;
  }

  static void check_cell_shape(const LineAt& at, const std::string& what, std::size_t cells,
                               const std::vector<long long>& values) {
    std::size_t next = 0;
    for (std::size_t cell = 0; cell < cells; ++cell) {
      const long long points = next < values.size() ? values[next] : -1;
      if (points < 0 || static_cast<unsigned long long>(points) >= values.size() - next)
        at.fail(what + " cell " + std::to_string(cell) + " does not fit in the list of " +
                std::to_string(values.size()) + " integers the line declares");
      next += static_cast<std::size_t>(points) + 1;
    }
    if (next != values.size())
      at.fail(what + " declares " + std::to_string(values.size()) + " integers, its " + std::to_string(cells) +
              " cells use " + std::to_string(next));
  }

  std::string_view content_;
  const std::string& label_;
  std::size_t max_elements_;
  std::size_t pos_ = 0;
  bool binary_ = false;
  bool counted_cells_ = true;
};

}  // namespace

void check_xml_vtk_sizes(const std::string& content, const std::string& label, std::size_t max_elements) {
  XmlCountCheck(content, label, max_elements).run();
}

void check_legacy_vtk_sizes(std::string_view content, const std::string& label, std::size_t max_elements) {
  LegacyLayoutCheck(content, label, max_elements).run();
}

}  // namespace geotet::formats
