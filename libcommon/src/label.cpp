#include "geotet/label.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>
#include <map>
#include <numeric>
#include <set>
#include <sstream>

#include "epick.hpp"
#include "geotet/error.hpp"
#include "geotet/geometry.hpp"
#include "geotet/spatial.hpp"
#include "geotet/text_reader.hpp"
#include "geotet/topology.hpp"

namespace geotet {

namespace {

// Sides of triangle t: 2t is its front (where its normal points), 2t+1 its back.
constexpr std::uint32_t front_side(std::uint32_t t) { return 2 * t; }
constexpr std::uint32_t back_side(std::uint32_t t) { return 2 * t + 1; }

// Deterministic directions for ray casts; a degenerate hit retries with the next.
Point ray_direction(int attempt) {
  const double golden = 2.399963229728653;  // golden angle, spreads directions on the sphere
  const double z = 1.0 - (2.0 * ((attempt * 7 + 3) % 64) + 1.0) / 64.0;
  const double r = std::sqrt(1.0 - z * z), phi = golden * (attempt * 7 + 3) + 0.1234;
  return {r * std::cos(phi), r * std::sin(phi), z};
}

struct Flattened {
  std::vector<Triangle> triangles;
  std::vector<TriangleRef> refs;
};

class Labeller {
 public:
  Labeller(SurfaceComplex& complex, const LabelOptions& options, const ProgressCallback& progress)
      : complex_(complex), options_(options), progress_(progress), V_(complex.vertices) {
    flat_.refs = triangle_refs(complex);
    for (const TriangleRef& r : flat_.refs) flat_.triangles.push_back(triangle_at(complex, r));
    bbox_min_ = bbox_max_ = V_.empty() ? Point{0, 0, 0} : V_[flat_.triangles.empty() ? 0 : flat_.triangles[0][0]];
    for (const Triangle& t : flat_.triangles)
      for (std::uint32_t v : t)
        for (int k = 0; k < 3; ++k) {
          bbox_min_[k] = std::min(bbox_min_[k], V_[v][k]);
          bbox_max_[k] = std::max(bbox_max_[k], V_[v][k]);
        }
    diagonal_ = distance(bbox_min_, bbox_max_);
    center_ = 0.5 * (bbox_min_ + bbox_max_);
  }

  LabelResult run() {
    const std::size_t n = flat_.triangles.size();
    if (n == 0) throw RejectedError("", "the model has no triangles");
    DisjointSets sides(2 * n + 1);
    outside_ = static_cast<std::uint32_t>(2 * n);
    report(progress_, "labelling", 0.0, "joining sides around edges");
    join_around_edges(sides);
    report(progress_, "labelling", 0.3, "nesting disconnected pieces");
    search_ = std::make_unique<TriangleSearch>(V_, flat_.triangles);
    join_nested_components(sides);
    report(progress_, "labelling", 0.6, "locating seeds");

    // Cells: classes of sides. Volumes by the divergence theorem, centred for precision.
    std::map<std::uint32_t, double> cell_volume;
    for (std::uint32_t t = 0; t < n; ++t) {
      const Triangle& tri = flat_.triangles[t];
      const double v6 = dot(V_[tri[0]] - center_, cross(V_[tri[1]] - center_, V_[tri[2]] - center_));
      cell_volume[sides.find(front_side(t))] -= v6 / 6.0;  // the normal points into the front cell
      cell_volume[sides.find(back_side(t))] += v6 / 6.0;
    }
    const std::uint32_t outside_cell = sides.find(outside_);

    LabelResult result;
    std::map<std::uint32_t, int> id_of_cell;
    id_of_cell[outside_cell] = 0;
    std::vector<Subdomain> subdomains;
    if (!options_.seeds.empty()) {
      assign_from_seeds(sides, outside_cell, id_of_cell, subdomains);
    } else {
      result.from_input_pairs = assign_from_input(sides, outside_cell, id_of_cell, subdomains);
    }
    // Every bounded cell needs a subdomain.
    for (const auto& [cell, volume] : cell_volume) {
      if (id_of_cell.count(cell)) continue;
      const Point inside = point_inside(sides, cell);
      if (!options_.auto_name) {
        std::ostringstream msg;
        msg << "a cell of volume " << volume << " near " << format_point(inside)
            << " has no seed; add a seed there (--seed NAME=X,Y,Z), or give --auto-name to name such cells";
        throw RejectedError("", msg.str());
      }
      Subdomain s;
      s.id = static_cast<int>(subdomains.size()) + 1;
      s.name = "cell_" + std::to_string(s.id);
      s.seed = inside;
      id_of_cell[cell] = s.id;
      subdomains.push_back(s);
      result.warnings.push_back("cell near " + format_point(inside) + " had no seed; named '" + s.name + "'");
    }
    // Every bounded cell must enclose a positive volume, else the surfaces do not form a valid complex.
    for (const auto& [cell, volume] : cell_volume) {
      if (cell == outside_cell) continue;
      if (!(volume > 0))
        throw RejectedError("", "a cell near " + format_point(point_inside(sides, cell)) + " encloses volume " +
                                    std::to_string(volume) +
                                    " <= 0: the surfaces are not a valid complex; run geo-validate");
    }

    write_pairs(sides, id_of_cell);
    complex_.subdomains = subdomains;
    summarize(sides, cell_volume, id_of_cell, outside_cell, result);
    report(progress_, "labelling", 1.0);
    return result;
  }

 private:
  std::uint32_t third_vertex(const Triangle& t, std::uint32_t a, std::uint32_t b) const {
    for (std::uint32_t v : t)
      if (v != a && v != b) return v;
    return t[0];
  }

  std::string describe(std::uint32_t t) const {
    const TriangleRef& r = flat_.refs[t];
    const Surface& s = complex_.surfaces[r.surface];
    std::string out = "surface '" + s.name + "' triangle " + std::to_string(r.index);
    const Part& part = s.parts[r.part];
    if (!s.source.empty() && r.index < part.source_lines.size() && part.source_lines[r.index])
      out += " (" + s.source + ":" + std::to_string(part.source_lines[r.index]) + ")";
    return out;
  }

  // Around every edge, sort the incident triangles radially (exact predicates)
  // and join the sides that face each other across each wedge. A free border
  // joins the two sides of its triangle.
  void join_around_edges(DisjointSets& sides) {
    const EdgeMap edges(flat_.triangles);
    edges.for_each_edge([&](const EdgeUse* first, const EdgeUse* last) {
      const std::size_t k = static_cast<std::size_t>(last - first);
      if (k == 1) {
        sides.join(front_side(first->triangle), back_side(first->triangle));
        return;
      }
      const auto p = to_cgal(V_[first->lo]), q = to_cgal(V_[first->hi]);
      std::vector<const EdgeUse*> order;
      for (auto it = first; it != last; ++it) order.push_back(it);
      auto apex = [&](const EdgeUse* u) {
        return to_cgal(V_[third_vertex(flat_.triangles[u->triangle], u->lo, u->hi)]);
      };
      const auto r0 = apex(order[0]);
      // Angle around the axis p->q, counter-clockwise, from the first triangle:
      // half 0 at angle 0, 1 in (0, pi), 2 at pi, 3 in (pi, 2 pi).
      auto half = [&](const EdgeUse* u) {
        if (u == order[0]) return 0;
        const auto r = apex(u);
        const auto o = CGAL::orientation(p, q, r0, r);
        if (o == CGAL::POSITIVE) return 1;
        if (o == CGAL::NEGATIVE) return 3;
        const auto c = CGAL::coplanar_orientation(p, q, r0, r);
        if (c == CGAL::COLLINEAR)
          throw RejectedError("",
                              describe(u->triangle) + " is degenerate (its vertices are collinear); run geo-validate");
        return c == CGAL::POSITIVE ? 0 : 2;
      };
      std::vector<int> halves(k);
      for (std::size_t i = 0; i < k; ++i) halves[i] = half(order[i]);
      std::vector<std::size_t> idx(k);
      std::iota(idx.begin(), idx.end(), 0);
      auto overlap = [&](std::size_t a, std::size_t b) {
        throw RejectedError("", describe(order[a]->triangle) + " and " + describe(order[b]->triangle) +
                                    " overlap along a shared edge near " + format_point(V_[order[a]->lo]) +
                                    "; run geo-validate");
      };
      std::sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) {
        if (halves[a] != halves[b]) return halves[a] < halves[b];
        if (halves[a] == 0 || halves[a] == 2) return false;
        return CGAL::orientation(p, q, apex(order[a]), apex(order[b])) == CGAL::POSITIVE;
      });
      for (std::size_t i = 0; i + 1 < k; ++i) {
        const std::size_t a = idx[i], b = idx[i + 1];
        if (halves[a] == halves[b] && (halves[a] == 0 || halves[a] == 2 ||
                                       CGAL::orientation(p, q, apex(order[a]), apex(order[b])) == CGAL::COPLANAR))
          overlap(a, b);
      }
      for (std::size_t i = 0; i < k; ++i) {
        const EdgeUse* a = order[idx[i]];
        const EdgeUse* b = order[idx[(i + 1) % k]];
        // A triangle running the edge lo->hi has its normal towards increasing angle.
        const std::uint32_t side_a = a->forward ? front_side(a->triangle) : back_side(a->triangle);
        const std::uint32_t side_b = b->forward ? back_side(b->triangle) : front_side(b->triangle);
        sides.join(side_a, side_b);
      }
    });
  }

  // The side of the first triangle hit by a ray from `origin` (restricted by
  // `skip`), retrying other directions when the hit is degenerate. `toward`
  // gives targets to aim at (better than random directions: they are hit).
  std::optional<std::uint32_t> side_seen_from(const Point& origin, const std::vector<Point>& toward,
                                              const std::function<bool(std::uint32_t)>& skip) const {
    const int attempts = 48;
    for (int attempt = 0; attempt < attempts; ++attempt) {
      Point through = attempt < static_cast<int>(toward.size()) ? toward[attempt] : origin + ray_direction(attempt);
      if (through == origin) continue;
      const auto hit = search_->first_hit(origin, through, skip);
      if (!hit) {
        if (attempt < static_cast<int>(toward.size())) continue;  // aimed past everything: try another target
        return std::nullopt;
      }
      if (hit->degenerate) continue;
      const Triangle& t = flat_.triangles[hit->triangle];
      const int side = side_of_triangle(V_[t[0]], V_[t[1]], V_[t[2]], origin);
      if (side == 0) continue;
      return side > 0 ? front_side(hit->triangle) : back_side(hit->triangle);
    }
    throw Error("", "point location near " + format_point(origin) +
                        " failed in every direction tried (internal error; "
                        "please report the model)");
  }

  Point centroid(std::uint32_t t) const {
    const Triangle& tri = flat_.triangles[t];
    return (1.0 / 3.0) * (V_[tri[0]] + V_[tri[1]] + V_[tri[2]]);
  }

  // Disconnected pieces of the complex (a lens inside a stratum): each piece's
  // outer cell is the cell of the innermost other piece that contains it, or
  // the outside.
  void join_nested_components(DisjointSets& sides) {
    const std::size_t n = flat_.triangles.size();
    DisjointSets pieces(n);
    const EdgeMap edges(flat_.triangles);
    edges.for_each_edge([&](const EdgeUse* first, const EdgeUse* last) {
      for (auto it = first + 1; it < last; ++it) pieces.join(first->triangle, it->triangle);
    });
    std::map<std::uint32_t, std::vector<std::uint32_t>> members;
    for (std::uint32_t t = 0; t < n; ++t) members[pieces.find(t)].push_back(t);
    std::vector<std::uint32_t> roots;
    for (const auto& [root, list] : members) roots.push_back(root);
    auto targets = [&](std::uint32_t root) {
      std::vector<Point> pts;
      const auto& list = members[root];
      for (std::size_t i = 0; i < list.size() && pts.size() < 16; i += std::max<std::size_t>(1, list.size() / 16))
        pts.push_back(centroid(list[i]));
      return pts;
    };

    // The outer cell of each piece: what a ray from far outside the piece sees first.
    std::map<std::uint32_t, std::uint32_t> outer;
    for (std::uint32_t root : roots) {
      Point lo = V_[flat_.triangles[members[root][0]][0]], hi = lo;
      for (std::uint32_t t : members[root])
        for (std::uint32_t v : flat_.triangles[t])
          for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], V_[v][k]), hi[k] = std::max(hi[k], V_[v][k]);
      const Point mid = 0.5 * (lo + hi);
      const double reach = 2.0 * distance(lo, hi) + 1.0;
      const auto pts = targets(root);
      std::optional<std::uint32_t> side;
      for (int attempt = 0; attempt < 32 && !side; ++attempt) {
        const Point origin = mid + reach * ray_direction(attempt);
        try {
          side = side_seen_from(origin, pts, [&](std::uint32_t t) { return pieces.find(t) != root; });
        } catch (const Error&) {
        }
      }
      if (!side)
        throw Error("",
                    "cannot find the outside of a piece of the model near " + format_point(mid) + " (internal error)");
      outer[root] = *side;
    }
    if (roots.size() == 1) {
      sides.join(outer[roots[0]], outside_);
      return;
    }
    // Containment: piece C lies in a bounded cell of piece D when a point of C,
    // located against D alone, is not in D's outer cell.
    std::map<std::uint32_t, std::vector<std::pair<std::uint32_t, std::uint32_t>>> containers;  // C -> (D, side of D)
    for (std::uint32_t c : roots) {
      const Point x = centroid(members[c][0]);
      for (std::uint32_t d : roots) {
        if (d == c) continue;
        auto side = side_seen_from(x, targets(d), [&](std::uint32_t t) { return pieces.find(t) != d; });
        if (!side) continue;
        if (sides.find(*side) == sides.find(outer[d])) continue;
        containers[c].push_back({d, *side});
      }
    }
    for (std::uint32_t c : roots) {
      const auto& list = containers[c];
      if (list.empty()) {
        sides.join(outer[c], outside_);
        continue;
      }
      // The innermost container is the one contained in the most others.
      auto innermost = std::max_element(list.begin(), list.end(), [&](const auto& a, const auto& b) {
        return containers[a.first].size() < containers[b.first].size();
      });
      sides.join(outer[c], innermost->second);
    }
  }

  std::uint32_t locate(DisjointSets& sides, const NamedPoint& seed) const {
    const ClosestTriangle near = search_->closest(seed.point);
    const double clearance = options_.seed_clearance * diagonal_;
    if (std::sqrt(near.squared_distance) <= clearance)
      throw RejectedError("seed " + seed.name,
                          "the seed " + format_point(seed.point) + " is on " + describe(near.triangle) + " (distance " +
                              std::to_string(std::sqrt(near.squared_distance)) + "); move it inside the stratum");
    std::vector<Point> toward{near.point, centroid(near.triangle)};
    auto side = side_seen_from(seed.point, toward, {});
    if (!side) return sides.find(outside_);
    return sides.find(*side);
  }

  void assign_from_seeds(DisjointSets& sides, std::uint32_t outside_cell, std::map<std::uint32_t, int>& id_of_cell,
                         std::vector<Subdomain>& subdomains) {
    std::map<std::string, int> id_of_name;
    std::map<std::uint32_t, std::string> seed_of_cell;
    for (const NamedPoint& seed : options_.seeds) {
      if (seed.name.empty()) throw Error("seed " + format_point(seed.point), "a seed needs a name: NAME=X,Y,Z");
      const std::uint32_t cell = locate(sides, seed);
      if (cell == outside_cell)
        throw RejectedError("seed " + seed.name,
                            "the seed " + format_point(seed.point) +
                                " is outside the model (in no cell bounded by the surfaces); move it inside");
      auto [it, fresh] = id_of_name.emplace(seed.name, static_cast<int>(id_of_name.size()) + 1);
      if (fresh) {
        Subdomain s;
        s.id = it->second;
        s.name = seed.name;
        s.seed = seed.point;
        if (const Subdomain* old = find_by_name(seed.name)) s.size = old->size;
        subdomains.push_back(s);
      }
      auto known = id_of_cell.find(cell);
      if (known != id_of_cell.end() && known->second != it->second) {
        throw RejectedError("seed " + seed.name, "seeds '" + seed_of_cell[cell] + "' and '" + seed.name +
                                                     "' are in one cell: the strata leak into each other" +
                                                     leak_hint(sides, cell));
      }
      id_of_cell[cell] = it->second;
      seed_of_cell[cell] = seed.name;
    }
  }

  const Subdomain* find_by_name(const std::string& name) const {
    for (const Subdomain& s : complex_.subdomains)
      if (s.name == name) return &s;
    return nullptr;
  }

  // Which surfaces' free borders open into a cell: the likely leak.
  std::string leak_hint(DisjointSets& sides, std::uint32_t cell) {
    const EdgeMap edges(flat_.triangles);
    std::map<std::string, double> border_length;
    edges.for_each_edge([&](const EdgeUse* first, const EdgeUse* last) {
      if (last - first != 1 || sides.find(front_side(first->triangle)) != cell) return;
      border_length[complex_.surfaces[flat_.refs[first->triangle].surface].name] +=
          distance(V_[first->lo], V_[first->hi]);
    });
    if (border_length.empty()) return "; no free border opens into it: look for gaps between surfaces (geo-validate)";
    std::ostringstream out;
    out << " through the free borders of ";
    bool first = true;
    for (const auto& [name, length] : border_length) {
      out << (first ? "" : ", ") << "'" << name << "' (length " << length << ")";
      first = false;
    }
    out << "; close the hole or gap there (geo-validate lists free borders)";
    return out.str();
  }

  // No seeds: the input's own pairs (GOCAD Model3d regions) name the cells;
  // they must agree with the geometry. Returns whether the input had any.
  bool assign_from_input(DisjointSets& sides, std::uint32_t outside_cell, std::map<std::uint32_t, int>& id_of_cell,
                         std::vector<Subdomain>& subdomains) {
    bool any = false;
    for (std::uint32_t t = 0; t < flat_.triangles.size(); ++t) {
      const SidePair& pair = complex_.surfaces[flat_.refs[t].surface].parts[flat_.refs[t].part].sides;
      for (const auto& [side, id] : {std::pair{front_side(t), pair.front}, std::pair{back_side(t), pair.back}}) {
        if (id < 0) continue;
        any = true;
        const std::uint32_t cell = sides.find(side);
        auto [it, fresh] = id_of_cell.emplace(cell, id);
        if (!fresh && it->second != id) {
          const std::string expected = it->second == 0 ? "the outside" : "subdomain " + std::to_string(it->second);
          throw RejectedError("", "the input's regions disagree with the geometry at " + describe(t) + ": its " +
                                      (side == front_side(t) ? "front" : "back") + " is labelled " +
                                      std::to_string(id) + " but lies in the same cell as " + expected +
                                      "; relabel with seeds (--seed) or fix the regions");
        }
      }
    }
    (void)outside_cell;
    if (!any && options_.auto_name) return false;  // every cell is named cell_N below
    if (!any)
      throw Error("",
                  "no seeds given and the input carries no regions; give --seed NAME=X,Y,Z or --seeds FILE, or "
                  "--auto-name to name every cell cell_N");
    subdomains = complex_.subdomains;
    return true;
  }

  // A point a little inside a cell, in front of its largest bounding triangle.
  Point point_inside(DisjointSets& sides, std::uint32_t cell) {
    double best_area = -1;
    Point best{0, 0, 0};
    for (std::uint32_t t = 0; t < flat_.triangles.size(); ++t) {
      for (bool front : {true, false}) {
        if (sides.find(front ? front_side(t) : back_side(t)) != cell) continue;
        const Triangle& tri = flat_.triangles[t];
        const Point n = area_normal(V_[tri[0]], V_[tri[1]], V_[tri[2]]);
        const double area = 0.5 * norm(n);
        if (area <= best_area || area == 0) continue;
        best_area = area;
        best = centroid(t) + ((front ? 1.0 : -1.0) * 1e-3 * std::sqrt(area) / norm(n)) * n;
      }
    }
    return best;
  }

  // Writes each triangle's pair into its part, splitting parts whose triangles
  // lie between different pairs of subdomains.
  void write_pairs(DisjointSets& sides, const std::map<std::uint32_t, int>& id_of_cell) {
    std::uint32_t t = 0;
    for (Surface& surface : complex_.surfaces) {
      std::vector<Part> parts;
      for (Part& part : surface.parts) {
        std::vector<std::pair<SidePair, Part>> split;
        for (std::size_t i = 0; i < part.triangles.size(); ++i, ++t) {
          const SidePair pair{id_of_cell.at(sides.find(front_side(t))), id_of_cell.at(sides.find(back_side(t)))};
          auto it = std::find_if(split.begin(), split.end(), [&](const auto& s) { return s.first == pair; });
          if (it == split.end()) {
            split.push_back({pair, Part{}});
            it = split.end() - 1;
            it->second.sides = pair;
          }
          it->second.triangles.push_back(part.triangles[i]);
          if (!part.source_lines.empty())
            it->second.source_lines.push_back(i < part.source_lines.size() ? part.source_lines[i] : 0);
        }
        for (auto& s : split) parts.push_back(std::move(s.second));
      }
      surface.parts = std::move(parts);
    }
  }

  void summarize(DisjointSets& sides, const std::map<std::uint32_t, double>& cell_volume,
                 const std::map<std::uint32_t, int>& id_of_cell, std::uint32_t outside_cell, LabelResult& result) {
    std::map<int, SubdomainSummary> by_id;
    for (const Subdomain& s : complex_.subdomains) by_id[s.id] = SubdomainSummary{s.id, s.name, 0, 0, {}};
    for (const auto& [cell, volume] : cell_volume) {
      if (cell == outside_cell) continue;
      SubdomainSummary& s = by_id[id_of_cell.at(cell)];
      s.volume += volume;
      ++s.cells;
      ++result.cells;
    }
    std::map<int, std::set<std::string>> bounding;
    for (std::uint32_t t = 0; t < flat_.triangles.size(); ++t)
      for (std::uint32_t side : {front_side(t), back_side(t)}) {
        const int id = id_of_cell.at(sides.find(side));
        if (id > 0) bounding[id].insert(complex_.surfaces[flat_.refs[t].surface].name);
      }
    for (auto& [id, s] : by_id) {
      s.surfaces.assign(bounding[id].begin(), bounding[id].end());
      if (s.cells == 0) result.warnings.push_back("subdomain " + std::to_string(id) + " '" + s.name + "' has no cell");
      result.subdomains.push_back(s);
    }
  }

  SurfaceComplex& complex_;
  const LabelOptions& options_;
  const ProgressCallback& progress_;
  const std::vector<Point>& V_;
  Flattened flat_;
  Point bbox_min_{}, bbox_max_{}, center_{};
  double diagonal_ = 0;
  std::uint32_t outside_ = 0;
  std::unique_ptr<TriangleSearch> search_;
};

}  // namespace

LabelResult label_subdomains(SurfaceComplex& complex, const LabelOptions& options, const ProgressCallback& progress) {
  return Labeller(complex, options, progress).run();
}

std::vector<NamedPoint> read_seeds_file(const std::string& path) {
  std::ifstream file;
  std::istream* in = &std::cin;
  if (path != "-") {
    file.open(path);
    if (!file) throw Error(path, "cannot open the seeds file (does it exist, and may you read it?)");
    in = &file;
  }
  TextReader reader(*in, path == "-" ? "<stdin>" : path);
  std::vector<NamedPoint> seeds;
  while (reader.next_line()) {
    std::string_view line = trim(reader.line());
    if (line.empty() || line.front() == '#') continue;
    NamedPoint seed;
    std::size_t pos = 0;
    if (line.front() == '"') {
      seed.name = parse_quoted(reader, line, pos);
    } else {
      while (pos < line.size() && line[pos] != ' ' && line[pos] != '\t') ++pos;
      seed.name = std::string(line.substr(0, pos));
    }
    const auto words = split_words(line.substr(pos));
    if (words.size() != 3) reader.fail("expected 'name x y z'");
    seed.point = parse_point(reader, words, 0);
    seeds.push_back(seed);
  }
  if (seeds.empty()) throw ParseError(reader.where(), "the seeds file has no seeds; expected lines 'name x y z'");
  return seeds;
}

}  // namespace geotet
