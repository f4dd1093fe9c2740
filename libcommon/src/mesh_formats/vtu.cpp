#include "geotet/vtu.hpp"

#include <vtkCallbackCommand.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkCellType.h>
#include <vtkCommand.h>
#include <vtkDataArray.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkIdTypeArray.h>
#include <vtkIntArray.h>
#include <vtkLogger.h>
#include <vtkNew.h>
#include <vtkOutputWindow.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkStringArray.h>
#include <vtkUnsignedCharArray.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLPolyDataWriter.h>
#include <vtkXMLUnstructuredGridReader.h>
#include <vtkXMLUnstructuredGridWriter.h>

#include <cmath>
#include <iomanip>
#include <limits>
#include <map>
#include <mutex>
#include <optional>
#include <sstream>

#include "../formats/vtk_size_checks.hpp"
#include "../formats/vtk_types.hpp"
#include "geotet/error.hpp"
#include "geotet/mesh_topology.hpp"
#include "geotet/text_reader.hpp"

namespace geotet {

namespace {

// Collects the errors a VTK algorithm reports (instead of VTK printing them),
// so they become our Error. Observes one object, so it needs no global state.
class VtkErrors : public vtkCommand {
 public:
  static VtkErrors* New() { return new VtkErrors; }
  void Execute(vtkObject*, unsigned long event, void* data) override {
    if (event == vtkCommand::ErrorEvent && data && messages.size() < 4)
      messages.emplace_back(static_cast<const char*>(data));
  }
  // The first message without VTK's "ERROR: In file, line N" and "vtkClass (0x..): " parts.
  std::string first() const {
    if (messages.empty()) return {};
    std::string_view m = messages.front();
    if (m.substr(0, 6) == "ERROR:") {
      const auto newline = m.find('\n');
      m = newline == std::string_view::npos ? std::string_view() : m.substr(newline + 1);
    }
    const auto colon = m.find("): ");
    if (m.find(" (0x") < colon && colon != std::string_view::npos) m.remove_prefix(colon + 3);
    std::string out(trim(m));
    for (char& c : out)
      if (c == '\n') c = ' ';
    return out;
  }
  std::vector<std::string> messages;
};

// While alive, VTK prints nothing: the messages of objects we do not observe
// (pipelines, parsers) are consequences of what the observed one reports.
// Output window and logger are global, so this takes a lock.
class QuietVtk {
 public:
  QuietVtk()
      : lock_(mutex()),
        window_(vtkOutputWindow::GetInstance()),
        mode_(window_->GetDisplayMode()),
        verbosity_(vtkLogger::GetCurrentVerbosityCutoff()) {
    window_->SetDisplayModeToNever();
    vtkLogger::SetStderrVerbosity(vtkLogger::VERBOSITY_OFF);
  }
  ~QuietVtk() {
    vtkLogger::SetStderrVerbosity(verbosity_);
    window_->SetDisplayMode(mode_);
  }
  QuietVtk(const QuietVtk&) = delete;
  QuietVtk& operator=(const QuietVtk&) = delete;

 private:
  static std::mutex& mutex() {
    static std::mutex m;
    return m;
  }
  std::lock_guard<std::mutex> lock_;
  vtkSmartPointer<vtkOutputWindow> window_;
  int mode_;
  vtkLogger::Verbosity verbosity_;
};

template <class Algorithm>
vtkNew<VtkErrors> observe(Algorithm& algorithm) {
  vtkNew<VtkErrors> errors;
  algorithm->AddObserver(vtkCommand::ErrorEvent, errors);
  return errors;
}

vtkSmartPointer<vtkIntArray> int_array(const char* name, std::size_t size) {
  auto array = vtkSmartPointer<vtkIntArray>::New();
  array->SetName(name);
  array->SetNumberOfValues(static_cast<vtkIdType>(size));
  return array;
}

// The names as field data that VTK, ParaView and meshio (5.x) all read:
// "SubdomainIds" (Int32, one id a tuple) and "SubdomainNames", an Int32 array
// of one tuple with one component per subdomain whose value is the id and
// whose component name is the name. (A vtkStringArray would be the natural
// choice, but meshio 5 fails on any file with one.) The same for surfaces.
void add_names(vtkFieldData* field_data, const char* names_name, const char* ids_name,
               const std::map<int, std::string>& names, bool with_names, std::vector<std::string>& warnings) {
  auto ids = int_array(ids_name, names.size());
  vtkNew<vtkIntArray> named;
  named->SetName(names_name);
  named->SetNumberOfComponents(static_cast<int>(names.size()));
  named->SetNumberOfTuples(1);
  vtkIdType k = 0;
  std::string text;
  for (const auto& [id, name] : names) {
    ids->SetValue(k, id);
    named->SetComponent(0, static_cast<int>(k), id);
    // VTK 9.1 writes component names into the XML header as they are (a '&'
    // or '"' would make the file unreadable) and its reader unescapes them.
    if (!xml_escape(name, text))
      warnings.push_back(std::string(names_name) + ": the name " + quote(name) +
                         " has bytes XML cannot hold (control characters or invalid UTF-8); written with '_' for them");
    named->SetComponentName(k, text.c_str());
    ++k;
  }
  field_data->AddArray(ids);
  if (with_names && !names.empty()) field_data->AddArray(named);
}

// Points of `mesh` at the given vertex indices.
vtkNew<vtkPoints> points_of(const TetMesh& mesh, const std::vector<std::uint32_t>& vertices) {
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(static_cast<vtkIdType>(vertices.size()));
  for (std::size_t i = 0; i < vertices.size(); ++i)
    points->SetPoint(static_cast<vtkIdType>(i), mesh.vertices[vertices[i]].data());
  return points;
}

// Cells of `corners` points each, from connectivity already renumbered.
vtkNew<vtkCellArray> cells_of(vtkIdTypeArray* connectivity, int corners) {
  const vtkIdType n = connectivity->GetNumberOfValues() / corners;
  vtkNew<vtkIdTypeArray> offsets;
  offsets->SetNumberOfValues(n + 1);
  for (vtkIdType i = 0; i <= n; ++i) offsets->SetValue(i, i * corners);
  vtkNew<vtkCellArray> cells;
  cells->SetData(offsets, connectivity);
  return cells;
}

// VTK's progress events, passed on as "writing".
class ProgressObserver {
 public:
  ProgressObserver(vtkObject* source, const ProgressCallback& progress) : shown_(progress, "writing", 1) {
    if (!progress) return;
    command_->SetClientData(this);
    command_->SetCallback([](vtkObject*, unsigned long, void* self, void* call_data) {
      static_cast<ProgressObserver*>(self)->shown_.update(
          static_cast<std::uint64_t>(*static_cast<double*>(call_data) * 1000), 1000);
    });
    source->AddObserver(vtkCommand::ProgressEvent, command_);
  }

 private:
  ThrottledProgress shown_;
  vtkNew<vtkCallbackCommand> command_;
};

template <class Writer>
void write_with(Writer& writer, const std::string& path, const char* what, const VtkCompression& compression,
                const ProgressCallback& progress = {}) {
  const ProgressObserver observer(writer, progress);
  writer->SetFileName(path.c_str());
  writer->SetDataModeToAppended();
  writer->EncodeAppendedDataOff();
  switch (compression.method) {
    case VtkCompression::zlib: writer->SetCompressorTypeToZLib(); break;
    case VtkCompression::lz4: writer->SetCompressorTypeToLZ4(); break;
    case VtkCompression::lzma: writer->SetCompressorTypeToLZMA(); break;
    case VtkCompression::none: writer->SetCompressorTypeToNone(); break;
  }
  if (compression.method != VtkCompression::none) writer->SetCompressionLevel(compression.level);
  writer->SetHeaderTypeToUInt64();
  auto errors = observe(writer);
  const QuietVtk quiet;
  const int ok = writer->Write();
  if (!ok || writer->GetErrorCode() != 0 || !errors->messages.empty())
    throw Error(path, std::string("VTK could not write the ") + what +
                          (errors->messages.empty() ? std::string(" (is the disk full?)") : ": " + errors->first()));
}

// Unique vertices of `elements`, in first-use order, and the elements renumbered.
template <std::size_t N>
std::vector<std::uint32_t> compact(const std::vector<std::array<std::uint32_t, N>>& elements, std::size_t vertex_count,
                                   vtkIdTypeArray* connectivity) {
  std::vector<std::uint32_t> index(vertex_count, static_cast<std::uint32_t>(-1));
  std::vector<std::uint32_t> used;
  connectivity->SetNumberOfValues(static_cast<vtkIdType>(elements.size() * N));
  vtkIdType k = 0;
  for (const auto& e : elements)
    for (std::uint32_t v : e) {
      if (index[v] == static_cast<std::uint32_t>(-1)) {
        index[v] = static_cast<std::uint32_t>(used.size());
        used.push_back(v);
      }
      connectivity->SetValue(k++, index[v]);
    }
  return used;
}

// Compared without case, '_', ':' and blanks: "MaterialIDs", "medit:ref", "gmsh:physical", ...
std::string array_key(const char* name) {
  std::string key;
  for (char c : to_lower(name ? name : ""))
    if (c != '_' && c != ':' && c != ' ') key += c;
  return key;
}

vtkDataArray* find_cell_array(vtkUnstructuredGrid& grid, std::initializer_list<const char*> keys) {
  vtkCellData* cell_data = grid.GetCellData();
  for (const char* wanted : keys)
    for (int i = 0; cell_data && i < cell_data->GetNumberOfArrays(); ++i) {
      vtkDataArray* a = cell_data->GetArray(i);
      if (a && a->GetNumberOfComponents() == 1 && is_integer_vtk_type(a->GetDataType()) &&
          array_key(a->GetName()) == wanted)
        return a;
    }
  return nullptr;
}

// An id stored in a VTK array of any type, as an int; none when it is not one
// (a cast of a NaN or of a value out of range would be undefined).
std::optional<int> int_id(double value) {
  if (!(value >= std::numeric_limits<int>::min() && value <= std::numeric_limits<int>::max()) ||
      value != std::floor(value))
    return std::nullopt;
  return static_cast<int>(value);
}

// Names from field data: our layout (see add_names), or a vtkStringArray of
// names beside the ids array at the same positions (older GeoTet files).
std::map<int, std::string> names_from(vtkFieldData* field_data, const char* names_name, const char* ids_name) {
  std::map<int, std::string> names;
  if (!field_data) return names;
  vtkAbstractArray* array = field_data->GetAbstractArray(names_name);
  if (auto* named = vtkDataArray::SafeDownCast(array)) {
    if (named->GetNumberOfTuples() != 1) return names;
    for (int k = 0; k < named->GetNumberOfComponents(); ++k)
      if (const char* name = named->GetComponentName(k))
        if (const std::optional<int> id = int_id(named->GetComponent(0, k))) names[*id] = name;
    return names;
  }
  auto* strings = vtkStringArray::SafeDownCast(array);
  vtkDataArray* ids = field_data->GetArray(ids_name);
  if (!strings || !ids) return names;
  for (vtkIdType k = 0; k < strings->GetNumberOfValues() && k < ids->GetNumberOfTuples(); ++k)
    if (const std::optional<int> id = int_id(ids->GetTuple1(k))) names[*id] = strings->GetValue(k);
  return names;
}

// A cell's subdomain or surface id from a cell array.
int cell_ref(vtkDataArray& array, vtkIdType cell, const std::string& label) {
  // The name only for a message: made for every cell, it took a tenth of reading a .vtu.
  auto name = [&] { return printable(array.GetName() ? array.GetName() : ""); };
  if (cell >= array.GetNumberOfTuples())
    throw ParseError(label + ": cell " + std::to_string(cell),
                     "the cell array " + name() + " is shorter than the cells");
  const double value = array.GetTuple1(cell);
  const std::optional<int> id = int_id(value);
  if (!id) {
    std::ostringstream shown;
    shown << std::setprecision(17) << value;
    throw ParseError(label + ": cell " + std::to_string(cell),
                     "its " + name() + " value " + shown.str() + " is not an id (an int, " +
                         std::to_string(std::numeric_limits<int>::min()) + " to " +
                         std::to_string(std::numeric_limits<int>::max()) + ")");
  }
  return *id;
}

}  // namespace

VtuSummary write_vtu(const std::string& path, const TetMesh& mesh, const VtuWriteOptions& options) {
  VtuSummary summary;
  for (const CellArray& a : options.cell_arrays)
    if (a.values.size() != mesh.tetrahedra.size())
      throw Error(a.name, "internal error: the cell array has " + std::to_string(a.values.size()) + " values for " +
                              std::to_string(mesh.tetrahedra.size()) + " tetrahedra");
  std::vector<Tetrahedron> tets(mesh.tetrahedra.size());
  for (std::size_t i = 0; i < tets.size(); ++i) {
    for (std::uint32_t v : mesh.tetrahedra[i])
      if (v >= mesh.vertices.size())
        throw RejectedError(
            "tetrahedron " + std::to_string(i + 1),
            "refers to vertex " + std::to_string(v + 1) + ", the mesh has " + std::to_string(mesh.vertices.size()));
    const TetSign sign = tetrahedron_sign(mesh, mesh.tetrahedra[i]);
    summary.reoriented_cells += sign == TetSign::negative;
    summary.flat_cells += sign == TetSign::flat;
    tets[i] = right_handed(mesh.tetrahedra[i], sign);
  }
  vtkNew<vtkIdTypeArray> connectivity;
  const std::vector<std::uint32_t> used = compact(tets, mesh.vertices.size(), connectivity);
  tets = {};
  vtkNew<vtkUnstructuredGrid> grid;
  grid->SetPoints(points_of(mesh, used));
  vtkNew<vtkUnsignedCharArray> types;
  types->SetNumberOfValues(static_cast<vtkIdType>(mesh.tetrahedra.size()));
  types->FillValue(VTK_TETRA);
  grid->SetCells(types, cells_of(connectivity, 4));
  auto material = int_array("MaterialIDs", mesh.tetrahedra.size());
  for (std::size_t i = 0; i < mesh.tetrahedra.size(); ++i)
    material->SetValue(static_cast<vtkIdType>(i), i < mesh.tetrahedron_refs.size() ? mesh.tetrahedron_refs[i] : 0);
  grid->GetCellData()->AddArray(material);
  grid->GetCellData()->SetActiveScalars("MaterialIDs");
  for (const CellArray& a : options.cell_arrays) {
    vtkNew<vtkDoubleArray> values;
    values->SetName(a.name.c_str());
    // VTK only reads them, so it gets the values themselves, not a copy: the 12
    // metrics of a 2.7M-tetrahedron mesh are 260 MB (save = 1: VTK does not free them).
    values->SetArray(const_cast<double*>(a.values.data()), static_cast<vtkIdType>(a.values.size()), 1);
    grid->GetCellData()->AddArray(values);
  }
  // Every subdomain the cells use, named or not, so that the ids list is complete.
  std::map<int, std::string> names;
  for (int ref : mesh.tetrahedron_refs) names.emplace(ref, "");
  for (auto& [id, name] : names) {
    const auto it = mesh.subdomain_names.find(id);
    name = it != mesh.subdomain_names.end() ? it->second : "subdomain_" + std::to_string(id);
  }
  add_names(grid->GetFieldData(), "SubdomainNames", "SubdomainIds", names, options.names, summary.warnings);
  vtkNew<vtkXMLUnstructuredGridWriter> writer;
  writer->SetInputData(grid);
  write_with(writer, path, "unstructured grid", options.compression, options.progress);
  summary.points = used.size();
  summary.cells = mesh.tetrahedra.size();
  return summary;
}

VtpSummary write_surfaces_vtp(const std::string& path, const TetMesh& mesh, bool names, double break_angle_deg,
                              const VtkCompression& compression) {
  VtpSummary summary;
  std::vector<Triangle> triangles = mesh.triangles;
  std::vector<int> refs = mesh.triangle_refs;
  std::map<int, std::string> surface_names;
  if (triangles.empty() && !mesh.tetrahedra.empty()) {
    summary.from_skin = true;
    int id = 0;
    for (const BoundarySide& side : classify_skin(mesh, break_angle_deg)) {
      surface_names[++id] = side.name;
      for (const SkinFace& f : side.faces) {
        triangles.push_back(f.vertices);
        refs.push_back(id);
      }
    }
  } else {
    for (std::size_t i = 0; i < triangles.size(); ++i)
      for (std::uint32_t v : triangles[i])
        if (v >= mesh.vertices.size())
          throw RejectedError(
              "triangle " + std::to_string(i + 1),
              "refers to vertex " + std::to_string(v + 1) + ", the mesh has " + std::to_string(mesh.vertices.size()));
    for (int ref : refs) surface_names.emplace(ref, "");
    for (auto& [id, name] : surface_names) {
      const auto it = mesh.surface_names.find(id);
      name = it != mesh.surface_names.end() ? it->second : "surface_" + std::to_string(id);
    }
  }
  vtkNew<vtkIdTypeArray> connectivity;
  const std::vector<std::uint32_t> used = compact(triangles, mesh.vertices.size(), connectivity);
  vtkNew<vtkPolyData> polydata;
  polydata->SetPoints(points_of(mesh, used));
  polydata->SetPolys(cells_of(connectivity, 3));
  auto ids = int_array("SurfaceIDs", triangles.size());
  for (std::size_t i = 0; i < triangles.size(); ++i) ids->SetValue(static_cast<vtkIdType>(i), refs[i]);
  polydata->GetCellData()->AddArray(ids);
  polydata->GetCellData()->SetActiveScalars("SurfaceIDs");
  add_names(polydata->GetFieldData(), "SurfaceNames", "SurfaceIds", surface_names, names, summary.warnings);
  vtkNew<vtkXMLPolyDataWriter> writer;
  writer->SetInputData(polydata);
  write_with(writer, path, "surfaces", compression);
  summary.points = used.size();
  summary.triangles = triangles.size();
  return summary;
}

TetMesh read_vtu(const std::string& content, const std::string& label, const MeshReadOptions& options,
                 MeshReadReport* report) {
  if (content.empty()) throw ParseError(label, "the file is empty; expected a VTK XML unstructured grid (.vtu)");
  formats::check_xml_vtk_sizes(content, label, options.max_elements);  // VTK allocates what the file declares
  vtkNew<vtkXMLUnstructuredGridReader> reader;
  reader->ReadFromInputStringOn();
  reader->SetInputString(content);
  auto errors = observe(reader);
  {
    const QuietVtk quiet;
    reader->Update();
  }
  vtkUnstructuredGrid* grid = reader->GetOutput();
  if (!errors->messages.empty() || !grid)
    throw ParseError(label,
                     "VTK cannot read the file: " +
                         (errors->messages.empty() ? std::string("no unstructured grid in it") : errors->first()) +
                         " (is it a complete VTK XML UnstructuredGrid file?)");
  const vtkIdType point_count = grid->GetNumberOfPoints();
  const vtkIdType cell_count = grid->GetNumberOfCells();
  if (static_cast<unsigned long long>(point_count) > options.max_elements ||
      static_cast<unsigned long long>(cell_count) > options.max_elements)
    throw ParseError(label, "the grid has " + std::to_string(point_count) + " points and " +
                                std::to_string(cell_count) + " cells, more than the limit of " +
                                std::to_string(options.max_elements));
  TetMesh mesh;
  mesh.vertices.resize(static_cast<std::size_t>(point_count));
  mesh.vertex_refs.assign(mesh.vertices.size(), 0);
  for (vtkIdType i = 0; i < point_count; ++i) {
    grid->GetPoint(i, mesh.vertices[static_cast<std::size_t>(i)].data());
    for (double c : mesh.vertices[static_cast<std::size_t>(i)])
      if (!std::isfinite(c)) throw ParseError(label + ": point " + std::to_string(i), "a coordinate is not finite");
  }
  vtkDataArray* material =
      find_cell_array(*grid, {"materialids", "materialid", "meditref", "gmshphysical", "cellentityids", "subdomainids",
                              "subdomainid", "subdomain", "regionids", "regionid"});
  vtkDataArray* surface = find_cell_array(*grid, {"surfaceids", "surfaceid"});
  if (!surface) surface = material;
  std::size_t skipped = 0, quadratic = 0;
  std::size_t tetrahedra = 0;
  for (vtkIdType c = 0; c < cell_count; ++c) {
    const int type = grid->GetCellType(c);
    tetrahedra += type == VTK_TETRA || type == VTK_QUADRATIC_TETRA;
  }
  mesh.tetrahedra.reserve(tetrahedra);
  mesh.tetrahedron_refs.reserve(tetrahedra);
  vtkNew<vtkIdList> ids;
  for (vtkIdType c = 0; c < cell_count; ++c) {
    const int type = grid->GetCellType(c);
    grid->GetCellPoints(c, ids);
    const std::size_t corners = type == VTK_TETRA || type == VTK_QUADRATIC_TETRA         ? 4
                                : type == VTK_TRIANGLE || type == VTK_QUADRATIC_TRIANGLE ? 3
                                                                                         : 0;
    if (corners == 0) {
      if (type == VTK_VERTEX || type == VTK_POLY_VERTEX || type == VTK_LINE || type == VTK_POLY_LINE ||
          type == VTK_QUADRATIC_EDGE || type == VTK_QUAD || type == VTK_POLYGON || type == VTK_EMPTY_CELL) {
        ++skipped;
        continue;
      }
      throw RejectedError(label + ": cell " + std::to_string(c),
                          "cell type " + std::to_string(type) +
                              " is not supported; GeoTet converts tetrahedral meshes "
                              "(VTK_TETRA, 10) with their triangles");
    }
    if (ids->GetNumberOfIds() < static_cast<vtkIdType>(corners))
      throw ParseError(label + ": cell " + std::to_string(c), "the cell has too few points");
    quadratic += type == VTK_QUADRATIC_TETRA || type == VTK_QUADRATIC_TRIANGLE;
    std::array<std::uint32_t, 4> v{};
    for (std::size_t k = 0; k < corners; ++k) {
      const vtkIdType id = ids->GetId(static_cast<vtkIdType>(k));  // VTK does not check them against the points
      if (id < 0 || id >= point_count)
        throw ParseError(label + ": cell " + std::to_string(c), "the cell refers to point " + std::to_string(id) +
                                                                    ", the grid has " + std::to_string(point_count) +
                                                                    " (indices start at 0)");
      v[k] = static_cast<std::uint32_t>(id);
    }
    if (corners == 4) {
      mesh.tetrahedra.push_back(v);
      mesh.tetrahedron_refs.push_back(material ? cell_ref(*material, c, label) : 1);
    } else {
      mesh.triangles.push_back({v[0], v[1], v[2]});
      mesh.triangle_refs.push_back(surface ? cell_ref(*surface, c, label) : 1);
    }
  }
  mesh.subdomain_names = names_from(grid->GetFieldData(), "SubdomainNames", "SubdomainIds");
  mesh.surface_names = names_from(grid->GetFieldData(), "SurfaceNames", "SurfaceIds");
  if (report) {
    report->format = MeshFormat::vtu;
    if (!material && !mesh.tetrahedra.empty())
      report->warnings.push_back("no MaterialIDs-like cell array: all tetrahedra are subdomain 1");
    if (skipped) report->warnings.push_back(std::to_string(skipped) + " vertex, line or polygon cell(s) skipped");
    if (quadratic)
      report->warnings.push_back(std::to_string(quadratic) + " quadratic cell(s) reduced to their corners");
  }
  return mesh;
}

}  // namespace geotet
