#include "geotet/gmsh.hpp"

#include <cmath>
#include <map>
#include <unordered_map>

#include "geotet/error.hpp"
#include "geotet/text_reader.hpp"

namespace geotet {

namespace {

enum class ElementKind { skip, triangle, tetrahedron, surface_other, volume_other, unknown };

struct ElementType {
  ElementKind kind;
  bool higher_order;
  const char* name;
};

// Gmsh element types (gmsh's GmshDefines.h numbering).
ElementType element_type(long long type) {
  switch (type) {
    case 15: return {ElementKind::skip, false, "point"};
    case 1:
    case 8:
    case 26:
    case 27:
    case 28: return {ElementKind::skip, false, "line"};
    case 2: return {ElementKind::triangle, false, "triangle"};
    case 9:
    case 20:
    case 21:
    case 22:
    case 23:
    case 24:
    case 25: return {ElementKind::triangle, true, "triangle"};
    case 4: return {ElementKind::tetrahedron, false, "tetrahedron"};
    case 11:
    case 29:
    case 30:
    case 31: return {ElementKind::tetrahedron, true, "tetrahedron"};
    case 3:
    case 10:
    case 16: return {ElementKind::surface_other, false, "quadrangle"};
    case 5:
    case 12:
    case 17:
    case 92:
    case 93: return {ElementKind::volume_other, false, "hexahedron"};
    case 6:
    case 13:
    case 18: return {ElementKind::volume_other, false, "prism"};
    case 7:
    case 14:
    case 19: return {ElementKind::volume_other, false, "pyramid"};
    default: return {ElementKind::unknown, false, "unknown"};
  }
}

class GmshReader {
 public:
  GmshReader(std::istream& in, const std::string& label, const MeshReadOptions& options, MeshReadReport* report)
      : reader_(in, label), label_(label), options_(options), report_(report) {
    reader_.show_progress(options.progress, "reading", options.input_bytes);
  }

  TetMesh read() {
    bool any = false;
    while (reader_.next_line()) {
      const std::string_view line = trim(reader_.line());
      if (line.empty()) continue;
      any = true;
      if (version_ == 0 && line != "$MeshFormat")
        reader_.fail("not a Gmsh mesh: the file must start with $MeshFormat, found " + printable(line));
      if (line.front() != '$') reader_.fail("expected a section such as $Nodes, found " + printable(line));
      const std::string section(line.substr(1));
      if (section == "MeshFormat")
        read_format();
      else if (section == "PhysicalNames")
        read_physical_names();
      else if (section == "Entities")
        read_entities();
      else if (section == "Nodes")
        version_ < 4 ? read_nodes_2() : read_nodes_4();
      else if (section == "Elements")
        version_ < 4 ? read_elements_2() : read_elements_4();
      else if (section == "PartitionedEntities")
        reader_.fail("partitioned Gmsh meshes are not supported; save the mesh unpartitioned");
      else
        skip_section(section);
    }
    if (!any) throw ParseError(label_, "the file is empty; expected a Gmsh mesh ($MeshFormat)");
    if (mesh_.vertices.empty())
      throw ParseError(reader_.where(), "no $Nodes section; the file is truncated or not a mesh");
    finish();
    return std::move(mesh_);
  }

 private:
  // The words of the next line that has any; fails at end of file.
  const std::vector<std::string_view>& words(const char* expected) {
    do {
      if (!reader_.next_line())
        reader_.fail(std::string("unexpected end of file; expected ") + expected + " (is the file truncated?)");
      line_ = std::string(reader_.line());
      words_ = split_words(line_);
    } while (words_.empty());
    return words_;
  }
  long long integer(std::string_view word, const char* what) const { return parse_integer(reader_, word, what); }
  void need(std::size_t count, const char* what) const {
    if (words_.size() < count)
      reader_.fail(std::string("expected ") + what + " (" + std::to_string(count) + " numbers), found " +
                   std::to_string(words_.size()));
  }
  std::size_t count(std::string_view word, const char* what) const {
    const long long n = integer(word, what);
    if (n < 0) reader_.fail(std::string(what) + " is negative");
    if (static_cast<unsigned long long>(n) > options_.max_elements)
      reader_.fail(std::string(what) + " " + std::to_string(n) + " exceeds the limit of " +
                   std::to_string(options_.max_elements) + " (--max-elements; is the file corrupt?)");
    return static_cast<std::size_t>(n);
  }
  void end_of(const std::string& section) {
    const auto& w = words(("$End" + section).c_str());
    if (w.size() != 1 || w[0] != "$End" + section)
      reader_.fail("expected $End" + section + ", found " + printable(reader_.line()) +
                   " (does a count at the start of the section disagree with its contents?)");
  }
  void skip_section(const std::string& section) {
    const std::string end = "$End" + section;
    while (reader_.next_line())
      if (trim(reader_.line()) == end) return;
    reader_.fail("unexpected end of file in section $" + section + " (no " + end + ")");
  }

  void read_format() {
    const auto& w = words("the format version");
    need(3, "version, file type and data size");
    const double version = parse_double(reader_, w[0], "the format version");
    if (integer(w[1], "the file type") != 0)
      reader_.fail(
          "binary Gmsh files are not supported; save the mesh as ASCII (gmsh: -format msh41 or msh22, "
          "Mesh.Binary = 0)");
    if (version >= 2.0 && version < 3.0)
      version_ = 2;
    else if (version == 4.1)
      version_ = 4;
    else
      reader_.fail("Gmsh format version " + std::string(w[0]) +
                   " is not supported; save the mesh as version 4.1 or 2.2 "
                   "(gmsh -format msh41 or -format msh22)");
    end_of("MeshFormat");
  }

  void read_physical_names() {
    const std::size_t n = count(words("the number of names")[0], "the number of physical names");
    for (std::size_t i = 0; i < n; ++i) {
      const auto& w = words("a physical name");
      need(3, "dimension, tag and name");
      const long long dim = integer(w[0], "the dimension");
      const long long tag = integer(w[1], "the physical tag");
      std::size_t pos = static_cast<std::size_t>(w[2].data() - line_.data());
      const std::string name = parse_quoted(reader_, line_, pos);
      if (dim == 3) names_[3][static_cast<int>(tag)] = name;
      if (dim == 2) names_[2][static_cast<int>(tag)] = name;
    }
    end_of("PhysicalNames");
  }

  // 4.1: which physical groups each entity belongs to.
  void read_entities() {
    const auto& header = words("the entity counts");
    need(4, "the numbers of points, curves, surfaces and volumes");
    std::size_t counts[4];
    for (int d = 0; d < 4; ++d) counts[d] = count(header[static_cast<std::size_t>(d)], "the entity count");
    for (int dim = 0; dim < 4; ++dim) {
      for (std::size_t i = 0; i < counts[dim]; ++i) {
        const auto& w = words("an entity");
        const std::size_t first = dim == 0 ? 4 : 7;  // tag, then a point or a bounding box
        need(first + 1, "an entity's tag, coordinates and physical tag count");
        const int tag = static_cast<int>(integer(w[0], "the entity tag"));
        const std::size_t n = count(w[first], "the physical tag count");
        need(first + 1 + n, "the entity's physical tags");
        std::vector<int>& physicals = physicals_[{dim, tag}];
        for (std::size_t k = 0; k < n; ++k)
          physicals.push_back(static_cast<int>(integer(w[first + 1 + k], "a physical tag")));
        any_physical_ = any_physical_ || n > 0;
      }
    }
    end_of("Entities");
  }

  void add_node(std::string_view tag_word, std::string_view x, std::string_view y, std::string_view z) {
    const long long tag = integer(tag_word, "a node tag");
    const Point p{parse_double(reader_, x, "x"), parse_double(reader_, y, "y"), parse_double(reader_, z, "z")};
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
      reader_.fail("a coordinate is not finite");
    if (!node_index_.emplace(tag, static_cast<std::uint32_t>(mesh_.vertices.size())).second)
      reader_.fail("node " + std::to_string(tag) + " is defined twice");
    mesh_.vertices.push_back(p);
    mesh_.vertex_refs.push_back(0);
  }

  void read_nodes_2() {
    const std::size_t n = count(words("the number of nodes")[0], "the number of nodes");
    // Capped like the vertices: a hostile count must not reserve gigabytes of buckets.
    node_index_.reserve(std::min<std::size_t>(n, 1u << 20));
    mesh_.vertices.reserve(std::min<std::size_t>(n, 1u << 20));
    for (std::size_t i = 0; i < n; ++i) {
      const auto& w = words("a node");
      need(4, "a node tag and x y z");
      add_node(w[0], w[1], w[2], w[3]);
    }
    end_of("Nodes");
  }

  void read_nodes_4() {
    const auto& header = words("the node counts");
    need(4, "numEntityBlocks numNodes minNodeTag maxNodeTag");
    const std::size_t blocks = count(header[0], "the number of node blocks");
    const std::size_t total = count(header[1], "the number of nodes");
    node_index_.reserve(std::min<std::size_t>(total, 1u << 20));
    mesh_.vertices.reserve(std::min<std::size_t>(total, 1u << 20));
    for (std::size_t b = 0; b < blocks; ++b) {
      const auto& w = words("a node block");
      need(4, "entityDim entityTag parametric numNodesInBlock");
      const bool parametric = integer(w[2], "the parametric flag") != 0;
      const std::size_t n = count(w[3], "the number of nodes in the block");
      std::vector<std::string> tags;
      tags.reserve(std::min<std::size_t>(n, 1u << 20));
      for (std::size_t i = 0; i < n; ++i) tags.emplace_back(words("a node tag")[0]);
      for (std::size_t i = 0; i < n; ++i) {
        const auto& c = words("node coordinates");
        need(parametric ? 4 : 3, "x y z");
        add_node(tags[i], c[0], c[1], c[2]);
      }
    }
    if (mesh_.vertices.size() != total)
      reader_.fail("the $Nodes header says " + std::to_string(total) + " nodes, the blocks hold " +
                   std::to_string(mesh_.vertices.size()));
    end_of("Nodes");
  }

  std::uint32_t node(std::string_view word) const {
    const long long tag = integer(word, "a node tag");
    const auto it = node_index_.find(tag);
    if (it == node_index_.end())
      reader_.fail("element refers to node " + std::to_string(tag) + ", which $Nodes does not define");
    return it->second;
  }

  // One element: its type, the refs it gets, and the words holding its nodes.
  void add_element(long long type, const std::vector<int>& refs, const std::string_view* nodes,
                   std::size_t node_count) {
    const ElementType info = element_type(type);
    switch (info.kind) {
      case ElementKind::skip: return;
      case ElementKind::unknown: ++unknown_; return;
      case ElementKind::surface_other: ++quadrangles_; return;
      case ElementKind::volume_other:
        reader_.fail(std::string("element type ") + std::to_string(type) + " (" + info.name +
                     ") is not supported: FLAC3D zones from GeoTet are tetrahedra; mesh the volumes with "
                     "tetrahedra only (no Recombine)");
      case ElementKind::triangle:
      case ElementKind::tetrahedron: break;
    }
    const std::size_t corners = info.kind == ElementKind::triangle ? 3 : 4;
    if (node_count < corners)
      reader_.fail(std::string("a ") + info.name + " needs " + std::to_string(corners) + " nodes, this one has " +
                   std::to_string(node_count));
    if (info.higher_order) ++higher_order_;
    if (mesh_.tetrahedra.size() + mesh_.triangles.size() >= options_.max_elements)
      reader_.fail("more than " + std::to_string(options_.max_elements) +
                   " elements, the limit (is the file corrupt?)");
    if (info.kind == ElementKind::tetrahedron) {
      mesh_.tetrahedra.push_back({node(nodes[0]), node(nodes[1]), node(nodes[2]), node(nodes[3])});
      mesh_.tetrahedron_refs.push_back(refs.empty() ? 0 : refs.front());
      if (refs.size() > 1) ++multi_physical_volumes_;
    } else {
      const Triangle t{node(nodes[0]), node(nodes[1]), node(nodes[2])};
      for (int ref : refs) {
        mesh_.triangles.push_back(t);
        mesh_.triangle_refs.push_back(ref);
      }
      if (refs.empty()) {
        mesh_.triangles.push_back(t);
        mesh_.triangle_refs.push_back(0);
      }
    }
  }

  void read_elements_2() {
    const std::size_t n = count(words("the number of elements")[0], "the number of elements");
    std::vector<int> refs(1);
    for (std::size_t i = 0; i < n; ++i) {
      const auto& w = words("an element");
      need(3, "element tag, type and tag count");
      const long long type = integer(w[1], "the element type");
      const std::size_t tags = count(w[2], "the tag count");
      need(3 + tags, "the element's tags");
      const long long physical = tags >= 1 ? integer(w[3], "the physical tag") : 0;
      const long long elementary = tags >= 2 ? integer(w[4], "the elementary tag") : 0;
      any_physical_ = any_physical_ || physical != 0;
      refs[0] = static_cast<int>(physical != 0 ? physical : elementary);
      add_element(type, refs, w.data() + 3 + tags, w.size() - 3 - tags);
    }
    end_of("Elements");
  }

  void read_elements_4() {
    const auto& header = words("the element counts");
    need(4, "numEntityBlocks numElements minElementTag maxElementTag");
    const std::size_t blocks = count(header[0], "the number of element blocks");
    const std::vector<int> none;
    for (std::size_t b = 0; b < blocks; ++b) {
      const auto& w = words("an element block");
      need(4, "entityDim entityTag elementType numElementsInBlock");
      const int dim = static_cast<int>(integer(w[0], "the entity dimension"));
      const int tag = static_cast<int>(integer(w[1], "the entity tag"));
      const long long type = integer(w[2], "the element type");
      const std::size_t n = count(w[3], "the number of elements in the block");
      const auto it = physicals_.find({dim, tag});
      std::vector<int> refs = it != physicals_.end() ? it->second : none;
      if (refs.empty()) refs.push_back(tag);  // no physical group: the entity itself
      for (std::size_t i = 0; i < n; ++i) {
        const auto& e = words("an element");
        need(2, "an element tag and its nodes");
        add_element(type, refs, e.data() + 1, e.size() - 1);
      }
    }
    end_of("Elements");
  }

  void finish() {
    if (any_physical_) {
      mesh_.subdomain_names = std::move(names_[3]);
      mesh_.surface_names = std::move(names_[2]);
    }
    if (!report_) return;
    report_->format = MeshFormat::gmsh;
    auto& w = report_->warnings;
    if (higher_order_)
      w.push_back(std::to_string(higher_order_) + " second- or higher-order element(s) reduced to their corner nodes");
    if (quadrangles_)
      w.push_back(std::to_string(quadrangles_) + " quadrangle(s) skipped (they cannot be faces of tetrahedra)");
    if (unknown_) w.push_back(std::to_string(unknown_) + " element(s) of unknown types skipped");
    if (multi_physical_volumes_)
      w.push_back(std::to_string(multi_physical_volumes_) +
                  " tetrahedra belong to several physical volumes; each keeps the first");
  }

  TextReader reader_;
  std::string label_;
  const MeshReadOptions& options_;
  MeshReadReport* report_;
  TetMesh mesh_;
  int version_ = 0;
  std::string line_;
  std::vector<std::string_view> words_;
  std::unordered_map<long long, std::uint32_t> node_index_;
  std::map<std::pair<int, int>, std::vector<int>> physicals_;
  std::map<int, std::string> names_[4];
  bool any_physical_ = false;
  std::size_t higher_order_ = 0, quadrangles_ = 0, unknown_ = 0, multi_physical_volumes_ = 0;
};

}  // namespace

TetMesh read_gmsh(std::istream& in, const std::string& label, const MeshReadOptions& options, MeshReadReport* report) {
  return GmshReader(in, label, options, report).read();
}

}  // namespace geotet
