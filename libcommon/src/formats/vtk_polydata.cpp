// VTK PolyData, XML (.vtp) and legacy (.vtk), read by VTK from memory.
// Polygons and triangle strips become triangles; vertices and lines are
// ignored. A cell-data integer array naming surfaces ("SurfaceIDs",
// "surface_id", "RegionId", ...) splits the cells into one surface per value,
// named <stem>_<value>; without one, one surface named <stem>.
#include <vtkCellArray.h>
#include <vtkCellArrayIterator.h>
#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkLogger.h>
#include <vtkNew.h>
#include <vtkObjectFactory.h>
#include <vtkOutputWindow.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataReader.h>
#include <vtkSmartPointer.h>
#include <vtkXMLPolyDataReader.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <mutex>
#include <new>
#include <string>
#include <vector>

#include "geotet/model_io.hpp"
#include "reader_support.hpp"
#include "vtk_size_checks.hpp"
#include "vtk_types.hpp"

namespace geotet {

using namespace formats;

namespace {

// Keeps VTK's error messages for our ParseError instead of letting VTK print
// them; warnings and other text are dropped.
class CapturingOutputWindow : public vtkOutputWindow {
 public:
  static CapturingOutputWindow* New();
  vtkTypeMacro(CapturingOutputWindow, vtkOutputWindow)  // the macro brings its own semicolon

      void DisplayErrorText(const char* text) override {
    if (text && errors_.size() < 8) errors_.emplace_back(text);
  }
  void DisplayText(const char*) override {}
  void DisplayWarningText(const char*) override {}
  void DisplayGenericWarningText(const char*) override {}
  void DisplayDebugText(const char*) override {}

  const std::vector<std::string>& errors() const { return errors_; }

 private:
  std::vector<std::string> errors_;
};
vtkStandardNewMacro(CapturingOutputWindow);

// VTK's message without its "ERROR: In file.cxx, line N" line and the
// "vtkClass (0x...): " prefix: "Error parsing XML in stream at line 1, ...".
std::string plain_vtk_message(const std::string& text) {
  std::string_view message = text;
  if (message.substr(0, 6) == "ERROR:") {
    const auto newline = message.find('\n');
    message = newline == std::string_view::npos ? std::string_view() : message.substr(newline + 1);
  }
  const auto pointer = message.find(" (0x");
  const auto colon = message.find("): ");
  if (pointer != std::string_view::npos && colon != std::string_view::npos && pointer < colon)
    message.remove_prefix(colon + 3);
  const auto for_file = message.find(" for file:");  // we read from memory: VTK has no name to give
  if (for_file != std::string_view::npos) message = message.substr(0, for_file);
  std::string out(trim(message));
  for (char& c : out)
    if (c == '\n') c = ' ';
  while (!out.empty() && (out.back() == '.' || out.back() == ' ')) out.pop_back();  // we add our own advice after it
  return out;
}

[[noreturn]] void fail_vtk_read(const std::string& label, const std::string& vtk_text, const char* advice) {
  throw ParseError(label, "VTK cannot read the file: " + plain_vtk_message(vtk_text) + " (" + advice + ")");
}

// While alive, VTK's messages go to a CapturingOutputWindow and nothing
// reaches the terminal (VTK 9 also logs errors to stderr through vtkLogger).
// The output window and the logger are global, so reads take turns.
class VtkMessageCapture {
 public:
  VtkMessageCapture()
      : lock_(mutex()),
        previous_window_(vtkOutputWindow::GetInstance()),
        previous_stderr_verbosity_(vtkLogger::GetCurrentVerbosityCutoff()) {
    vtkOutputWindow::SetInstance(window_);
    vtkLogger::SetStderrVerbosity(vtkLogger::VERBOSITY_OFF);
  }
  ~VtkMessageCapture() {
    vtkLogger::SetStderrVerbosity(previous_stderr_verbosity_);
    vtkOutputWindow::SetInstance(previous_window_);
  }
  VtkMessageCapture(const VtkMessageCapture&) = delete;
  VtkMessageCapture& operator=(const VtkMessageCapture&) = delete;

  // Throws what VTK reported first (the cause; later messages are consequences).
  void throw_if_failed(const std::string& label, const char* advice) const {
    if (!window_->errors().empty()) fail_vtk_read(label, window_->errors().front(), advice);
  }

 private:
  static std::mutex& mutex() {
    static std::mutex m;
    return m;
  }
  std::lock_guard<std::mutex> lock_;
  vtkSmartPointer<vtkOutputWindow> previous_window_;  // held, as SetInstance releases the one it replaces
  vtkLogger::Verbosity previous_stderr_verbosity_;
  vtkNew<CapturingOutputWindow> window_;
};

vtkSmartPointer<vtkPolyData> read_with_vtk_checked(const std::string& content, bool xml, const std::string& label,
                                                   const ReadOptions& options) {
  VtkMessageCapture capture;
  vtkSmartPointer<vtkPolyData> output;
  if (xml) {
    check_xml_vtk_sizes(content, label, options.max_elements);
    vtkNew<vtkXMLPolyDataReader> reader;
    reader->ReadFromInputStringOn();
    reader->SetInputString(content);
    reader->Update();
    capture.throw_if_failed(label, "is it a complete VTK XML PolyData (.vtp) file? Export it again, or check its end");
    output = reader->GetOutput();
  } else {
    vtkNew<vtkPolyDataReader> reader;
    reader->ReadFromInputStringOn();
    reader->SetInputString(content);
    if (!reader->IsFilePolyData()) {
      capture.throw_if_failed(label, "is it a legacy VTK file?");
      throw ParseError(label,
                       "the legacy VTK file holds no POLYDATA dataset; only surfaces (DATASET POLYDATA) can be read");
    }
    check_legacy_vtk_sizes(content, label, options.max_elements);
    reader->Update();
    capture.throw_if_failed(label, "is it a complete legacy VTK PolyData file? Export it again, or check its end");
    output = reader->GetOutput();
  }
  if (!output) throw ParseError(label, "VTK read no PolyData from the file");
  return output;
}

// What the checks let through may still ask VTK for more memory than there is.
vtkSmartPointer<vtkPolyData> read_with_vtk(const std::string& content, bool xml, const std::string& label,
                                           const ReadOptions& options) {
  try {
    return read_with_vtk_checked(content, xml, label, options);
  } catch (const std::bad_alloc&) {
    throw ParseError(label, "VTK ran out of memory reading the file (is it corrupt, or too large for this machine?)");
  }
}

// "SurfaceIDs", "surface_id", "RegionId", ...: compared without case and underscores.
bool names_surfaces(const char* array_name) {
  if (!array_name) return false;
  std::string key;
  for (char c : to_lower(array_name))
    if (c != '_') key += c;
  if (!key.empty() && key.back() == 's') key.pop_back();
  return key == "surfaceid" || key == "regionid";
}

// The cell-data array that names surfaces, or null.
vtkDataArray* surface_id_array(vtkPolyData& polydata, const std::string& label) {
  vtkCellData* cell_data = polydata.GetCellData();
  for (int i = 0; cell_data && i < cell_data->GetNumberOfArrays(); ++i) {
    vtkDataArray* array = cell_data->GetArray(i);
    if (!array || !names_surfaces(array->GetName()) || !is_integer_vtk_type(array->GetDataType()) ||
        array->GetNumberOfComponents() != 1)
      continue;
    if (array->GetNumberOfTuples() != polydata.GetNumberOfCells())
      throw ParseError(label, std::string("cell array '") + array->GetName() + "' has " +
                                  std::to_string(array->GetNumberOfTuples()) + " values for " +
                                  std::to_string(polydata.GetNumberOfCells()) + " cells");
    return array;
  }
  return nullptr;
}

// A point or cell, for messages: "model.vtp: cell 17".
struct ItemLocation {
  const std::string& label;
  const char* kind;
  vtkIdType index;
  [[noreturn]] void fail(const std::string& message) const {
    throw ParseError(label + ": " + kind + " " + std::to_string(index), message);
  }
};

class PolyDataFaces {
 public:
  PolyDataFaces(vtkPolyData& polydata, const std::string& label, const std::string& stem, ComplexBuilder& builder,
                const ReadOptions& options)
      : polydata_(polydata),
        label_(label),
        stem_(stem),
        vertices_(builder, options.max_elements, 0),
        faces_(builder, label, options.max_elements),
        surface_ids_(surface_id_array(polydata, label)) {
    faces_.select(stem);
  }

  void add_points() {
    vtkPoints* points = polydata_.GetPoints();
    const vtkIdType count = points ? points->GetNumberOfPoints() : 0;
    vertices_.reserve(static_cast<std::size_t>(count));
    for (vtkIdType i = 0; i < count; ++i) {
      Point p;
      points->GetPoint(i, p.data());  // float32 or float64, to double exactly
      const ItemLocation at{label_, "point", i};
      if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
        at.fail("a coordinate is not a finite number (NaN or infinite)");
      vertices_.add(at, p);
    }
  }

  // Cell data index cells in the order verts, lines, polys, strips.
  void add_polygons() {
    const vtkIdType first_cell = polydata_.GetNumberOfVerts() + polydata_.GetNumberOfLines();
    visit(polydata_.GetPolys(), first_cell, [&](const ItemLocation& at, vtkIdType count, const vtkIdType* points) {
      corners_.clear();
      for (vtkIdType k = 0; k < count; ++k) corners_.push_back(vertices_.id(at, points[k]));
      faces_.add_polygon(at, corners_.data(), corners_.size(), 0);
    });
  }

  // Strip triangle k is (k, k+1, k+2) for even k and (k+1, k, k+2) for odd k,
  // so that all keep the strip's orientation.
  void add_strips() {
    const vtkIdType first_cell =
        polydata_.GetNumberOfVerts() + polydata_.GetNumberOfLines() + polydata_.GetNumberOfPolys();
    visit(polydata_.GetStrips(), first_cell, [&](const ItemLocation& at, vtkIdType count, const vtkIdType* points) {
      check_polygon_size(at, count);
      for (vtkIdType k = 0; k + 2 < count; ++k) {
        const std::array<vtkIdType, 3> strip = {points[k + (k % 2)], points[k + 1 - (k % 2)], points[k + 2]};
        std::array<std::uint32_t, 3> triangle{};
        for (int c = 0; c < 3; ++c) triangle[c] = vertices_.id(at, strip[c]);
        faces_.add_polygon(at, triangle.data(), triangle.size(), 0);
      }
    });
  }

  void finish() {
    if (faces_.triangle_count() == 0)
      throw ParseError(label_, "the PolyData has no polygons or triangle strips (it has " +
                                   std::to_string(polydata_.GetNumberOfVerts()) + " vertex cells and " +
                                   std::to_string(polydata_.GetNumberOfLines()) + " line cells); expected a surface");
    faces_.finish(FixedLocation(label_));
  }

 private:
  template <class AddCell>
  void visit(vtkCellArray* cells, vtkIdType first_cell, AddCell add_cell) {
    if (!cells) return;
    auto it = vtk::TakeSmartPointer(cells->NewIterator());
    vtkIdType cell = first_cell;
    for (it->GoToFirstCell(); !it->IsDoneWithTraversal(); it->GoToNextCell(), ++cell) {
      vtkIdType count = 0;
      const vtkIdType* points = nullptr;
      it->GetCurrentCell(count, points);
      if (surface_ids_)
        faces_.select(stem_ + "_" + std::to_string(static_cast<long long>(surface_ids_->GetTuple1(cell))));
      add_cell(ItemLocation{label_, "cell", cell}, count, points);
    }
  }

  vtkPolyData& polydata_;
  const std::string& label_;
  const std::string& stem_;
  FileVertices vertices_;
  SurfaceFaces faces_;
  vtkDataArray* surface_ids_;
  std::vector<std::uint32_t> corners_;
};

}  // namespace

void read_vtk_polydata(const std::string& content, bool xml, const std::string& label, const std::string& stem,
                       SurfaceComplex& complex, const ReadOptions& options) {
  if (content.empty()) fail_empty_file(label, xml ? "a VTK XML PolyData file" : "a legacy VTK file");
  vtkSmartPointer<vtkPolyData> polydata = read_with_vtk(content, xml, label, options);
  const FixedLocation at_file(label);
  checked_count(at_file, polydata->GetNumberOfPoints(), "point", options.max_elements);
  checked_count(at_file, polydata->GetNumberOfPolys() + polydata->GetNumberOfStrips(), "polygon and strip",
                options.max_elements);
  ComplexBuilder builder(complex);
  PolyDataFaces faces(*polydata, label, stem, builder, options);
  faces.add_points();
  faces.add_polygons();
  faces.add_strips();
  faces.finish();
}

}  // namespace geotet
