// The small-cell step: cells of the conformed model too small for any mesh
// of the model's size (pockets where two surfaces cross at a small angle,
// slivers of volume along a wall) are merged into a neighbour by removing
// the largest piece of surface between them, never a wall. The cells come
// from geo-label's own computation (exact radial order around every edge).
#include <algorithm>
#include <map>

#include "conform_steps.hpp"
#include "geotet/label.hpp"

namespace geotet::conform {

SurfaceComplex to_complex(const Work& work) {
  SurfaceComplex complex;
  complex.vertices = work.vertices;
  for (const Sheet& sheet : work.sheets) {
    if (sheet.triangles.empty()) continue;
    Surface surface;
    surface.name = sheet.name;
    surface.kind = sheet.kind;
    surface.source = sheet.source;
    surface.parts.emplace_back();
    surface.parts.back().triangles = sheet.triangles;
    complex.surfaces.push_back(std::move(surface));
  }
  return complex;
}

std::size_t merge_small_cells(Work& work, double min_volume, std::vector<SurfaceChanges>& changes) {
  std::size_t merged = 0;
  for (int round = 0; round < 8; ++round) {
    SurfaceComplex complex = to_complex(work);
    std::vector<std::size_t> sheet_of;  // surface of the complex -> sheet
    for (std::size_t s = 0; s < work.sheets.size(); ++s)
      if (!work.sheets[s].triangles.empty()) sheet_of.push_back(s);
    LabelOptions options;
    options.auto_name = true;
    const LabelResult cells = label_subdomains(complex, options);
    std::map<int, double> volume;
    for (const SubdomainSummary& s : cells.subdomains) volume[s.id] = s.volume;
    // For each small cell, the largest part between it and another cell (not the outside).
    struct Choice {
      double area = -1;
      std::size_t surface = 0, part = 0;
    };
    std::map<int, Choice> best;
    for (std::size_t s = 0; s < complex.surfaces.size(); ++s) {
      if (work.sheets[sheet_of[s]].wall >= 0) continue;
      for (std::size_t p = 0; p < complex.surfaces[s].parts.size(); ++p) {
        const Part& part = complex.surfaces[s].parts[p];
        const int a = part.sides.front, b = part.sides.back;
        if (a == b || a <= 0 || b <= 0) continue;
        double area = 0;
        for (const Triangle& t : part.triangles) area += triangle_area(work, t);
        for (int cell : {a, b}) {
          if (!(volume[cell] < min_volume)) continue;
          Choice& c = best[cell];
          if (area > c.area) c = {area, s, p};
        }
      }
    }
    if (best.empty()) break;
    // Remove each chosen part once (two small cells may choose the same one).
    std::map<std::size_t, std::vector<std::array<std::uint32_t, 3>>> remove;  // sheet -> sorted triangles
    std::map<std::pair<std::size_t, std::size_t>, bool> taken;
    for (const auto& [cell, choice] : best) {
      if (taken[{choice.surface, choice.part}]) continue;
      taken[{choice.surface, choice.part}] = true;
      const std::size_t sheet = sheet_of[choice.surface];
      for (Triangle t : complex.surfaces[choice.surface].parts[choice.part].triangles) {
        std::sort(t.begin(), t.end());
        remove[sheet].push_back(t);
      }
      SurfaceChanges& change = changes[sheet];
      ++change.cells_merged;
      change.area_merged += choice.area;
      if (change.cells_merged == 1)
        change.merge_where = work.vertices[complex.surfaces[choice.surface].parts[choice.part].triangles.front()[0]];
      ++merged;
    }
    for (auto& entry : remove) {
      std::vector<std::array<std::uint32_t, 3>>& list = entry.second;  // not a structured binding: a lambda uses it
      std::sort(list.begin(), list.end());
      std::vector<Triangle>& triangles = work.sheets[entry.first].triangles;
      triangles.erase(std::remove_if(triangles.begin(), triangles.end(),
                                     [&](Triangle t) {
                                       std::sort(t.begin(), t.end());
                                       return std::binary_search(list.begin(), list.end(), t);
                                     }),
                      triangles.end());
    }
  }
  return merged;
}

}  // namespace geotet::conform
