// geo-quality --require: parsing "[SUBDOMAIN:]NAME[.STAT] OP NUMBER" and
// judging a report against it.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <string>
#include <vector>

#include "geotet/error.hpp"
#include "geotet/quality.hpp"
#include "geotet/text_reader.hpp"
#include "quality_format.hpp"

namespace geotet {

using namespace quality_format;

std::string Requirement::subject() const {
  std::string s = subdomain.empty() ? std::string() : subdomain + ":";
  if (is_count) return s + kCountNames[static_cast<int>(count)];
  return s + metric_info(metric).name + "." + stat_text();
}

std::string Requirement::stat_text() const { return percentile >= 0 ? "p" + shortest(percentile) : to_string(stat); }

Requirement parse_requirement(const std::string& text) {
  const std::string where = "--require '" + text + "'";
  const std::string form =
      "expected [SUBDOMAIN:]METRIC[.STAT] OP NUMBER, e.g. 'min_dihedral>=10' or 'sandstone:skew.p99<0.9', with OP one "
      "of < <= > >= == !=";
  Requirement r;
  r.text = text;
  const auto pos = text.find_first_of("<>=!");
  if (pos == std::string::npos) throw Error(where, "no comparison; " + form);
  std::size_t op_len = 1;
  const char c0 = text[pos];
  const char c1 = pos + 1 < text.size() ? text[pos + 1] : '\0';
  if (c1 == '=') op_len = 2;
  if (c0 == '<')
    r.op = op_len == 2 ? CompareOp::le : CompareOp::lt;
  else if (c0 == '>')
    r.op = op_len == 2 ? CompareOp::ge : CompareOp::gt;
  else if (c0 == '=' && op_len == 2)
    r.op = CompareOp::eq;
  else if (c0 == '!' && op_len == 2)
    r.op = CompareOp::ne;
  else
    throw Error(where, "'" + std::string(1, c0) + "' is not a comparison; " + form);

  const std::string_view rhs = trim(std::string_view(text).substr(pos + op_len));
  double number = 0;
  const char* first = rhs.data();
  const char* last = rhs.data() + rhs.size();
  if (first != last && *first == '+') ++first;
  auto [ptr, ec] = std::from_chars(first, last, number);
  if (rhs.empty() || ec != std::errc() || ptr != last || !std::isfinite(number))
    throw Error(where, "expected a finite number after the comparison, found '" + std::string(rhs) + "'; " + form);
  r.number = number;

  std::string_view lhs = trim(std::string_view(text).substr(0, pos));
  if (const auto colon = lhs.rfind(':'); colon != std::string_view::npos) {
    r.subdomain = std::string(trim(lhs.substr(0, colon)));
    if (r.subdomain.empty()) throw Error(where, "empty subdomain before ':'; " + form);
    lhs = trim(lhs.substr(colon + 1));
  }
  std::string_view name = lhs, stat;
  const bool has_stat = lhs.find('.') != std::string_view::npos;
  if (has_stat) {
    name = lhs.substr(0, lhs.find('.'));
    stat = lhs.substr(lhs.find('.') + 1);
  }
  for (int c = 0; c < 3; ++c)
    if (name == kCountNames[c]) {
      if (has_stat) throw Error(where, "'" + std::string(name) + "' is a count and takes no statistic; " + form);
      r.is_count = true;
      r.count = static_cast<Count>(c);
      return r;
    }
  bool found = false;
  for (const MetricInfo& m : all_metrics())
    if (name == m.name) {
      r.metric = m.metric;
      r.stat = m.higher_is_better ? Stat::min : Stat::max;
      found = true;
    }
  if (!found) {
    std::string names;
    for (const MetricInfo& m : all_metrics()) names += std::string(names.empty() ? "" : ", ") + m.name;
    throw Error(where, (name.empty() ? std::string("no metric") : "unknown metric '" + std::string(name) + "'") +
                           "; expected one of " + names + ", or a count: tetrahedra, negative_volumes, zero_volumes (" +
                           form + ")");
  }
  if (has_stat) {
    found = false;
    for (int s = 0; s < kStatCount; ++s)
      if (stat == to_string(static_cast<Stat>(s))) {
        r.stat = static_cast<Stat>(s);
        found = true;
      }
    // Any other percentile: p followed by a number from 0 to 100.
    if (!found && stat.size() > 1 && stat[0] == 'p') {
      double p = -1;
      const auto [end, error] = std::from_chars(stat.data() + 1, stat.data() + stat.size(), p);
      found = error == std::errc() && end == stat.data() + stat.size() && p >= 0 && p <= 100;
      if (found) {
        r.percentile = p;
        // The fixed ones under another spelling ("p5.0", "p50") are those.
        for (const auto& [q, fixed] :
             {std::pair{1.0, Stat::p1}, {5.0, Stat::p5}, {50.0, Stat::median}, {99.0, Stat::p99}})
          if (p == q) r.stat = fixed, r.percentile = -1;
      }
    }
    if (!found)
      throw Error(where, "unknown statistic '" + std::string(stat) +
                             "'; expected one of min, p1, p5, median, mean, p99, max, or pN for another percentile "
                             "(N from 0 to 100, such as p10 or p97.5)");
  }
  return r;
}

std::vector<Requirement> parse_requirements(const std::vector<std::string>& texts) {
  std::vector<Requirement> out;
  out.reserve(texts.size());
  for (const std::string& t : texts) out.push_back(parse_requirement(t));
  return out;
}

namespace {

const char* op_text(CompareOp op) {
  switch (op) {
    case CompareOp::lt: return "<";
    case CompareOp::le: return "<=";
    case CompareOp::gt: return ">";
    case CompareOp::ge: return ">=";
    case CompareOp::eq: return "==";
    case CompareOp::ne: return "!=";
  }
  return "?";
}

bool compare(double v, CompareOp op, double x) {
  if (std::isnan(v)) return false;
  switch (op) {
    case CompareOp::lt: return v < x;
    case CompareOp::le: return v <= x;
    case CompareOp::gt: return v > x;
    case CompareOp::ge: return v >= x;
    case CompareOp::eq: return v == x;
    case CompareOp::ne: return v != x;
  }
  return false;
}

}  // namespace

std::vector<RequirementResult> evaluate(const std::vector<Requirement>& requirements, const QualityReport& report) {
  std::vector<RequirementResult> results;
  for (const Requirement& r : requirements) {
    const GroupQuality* g = r.subdomain.empty() ? &report.whole : report.find_group(r.subdomain);
    if (!g) {
      std::string have;
      for (const GroupQuality& s : report.subdomains)
        have += (have.empty() ? "" : ", ") + std::to_string(s.id) + quoted_name(s.name);
      throw Error("--require '" + r.text + "'", "the mesh has no subdomain '" + r.subdomain + "'; it has " +
                                                    (have.empty() ? std::string("none") : have) + " (name or id)");
    }
    RequirementResult res;
    res.requirement = r;
    if (r.is_count) {
      res.value = static_cast<double>(count_of(*g, r.count));
      res.message = std::string(kCountNames[static_cast<int>(r.count)]) + " is " + shortest(res.value);
    } else {
      res.value = r.percentile >= 0 ? (*g)[r.metric].percentile(r.percentile) : (*g)[r.metric].stat(r.stat);
      res.message = std::string(metric_info(r.metric).name) + " " + r.stat_text() + " is " + num(res.value, 10);
      if (g->tetrahedra == 0) res.message += " (no tetrahedra)";
    }
    res.passed = compare(res.value, r.op, r.number);
    res.message += " in the " + g->label() + ", required " + op_text(r.op) + " " + shortest(r.number);
    results.push_back(std::move(res));
  }
  return results;
}

}  // namespace geotet
