// geo-quality --plot: one SVG histogram per metric.
#include <sys/stat.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>

#include "geotet/atomic_output.hpp"
#include "geotet/error.hpp"
#include "geotet/quality.hpp"
#include "geotet/text_reader.hpp"
#include "quality_format.hpp"

namespace geotet {

using namespace quality_format;

namespace {

std::string fixed(double v, int decimals = 1) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

}  // namespace

std::string quality_svg(const QualityReport& report, Metric metric) {
  const MetricInfo& m = metric_info(metric);
  const MetricSummary& s = report.whole[metric];
  const Histogram& h = s.histogram;
  const double W = 760, H = 460, left = 90, right = 30, top = 78, bottom = 78;
  const double pw = W - left - right, ph = H - top - bottom;
  const std::size_t bins = h.counts.size();
  std::size_t peak = 0;
  for (std::size_t c : h.counts) peak = std::max(peak, c);
  // y axis: a nice step giving at most 6 intervals.
  const double step = nice_ceiling(std::max(1.0, static_cast<double>(peak) / 6.0));
  const double ymax = std::max(step, std::ceil(static_cast<double>(peak) / step) * step);
  auto X = [&](double v) { return left + (v - h.lo) / (h.hi - h.lo) * pw; };
  auto Y = [&](double c) { return top + ph - c / ymax * ph; };

  std::ostringstream o;
  o << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << W << "\" height=\"" << H << "\" viewBox=\"0 0 " << W
    << ' ' << H << "\" font-family=\"DejaVu Sans, Arial, Helvetica, sans-serif\">\n"
    << "<rect x=\"0\" y=\"0\" width=\"" << W << "\" height=\"" << H << "\" fill=\"white\"/>\n";
  o << "<text x=\"" << W / 2 << "\" y=\"26\" font-size=\"17\" font-weight=\"bold\" text-anchor=\"middle\">"
    << xml_escape(m.title) << "</text>\n";
  o << "<text x=\"" << W / 2 << "\" y=\"47\" font-size=\"12\" text-anchor=\"middle\">" << xml_escape(report.mesh)
    << ": " << report.whole.tetrahedra << " tetrahedra; min " << num(s.stat(Stat::min), 4) << ", median "
    << num(s.stat(Stat::median), 4) << ", mean " << num(s.stat(Stat::mean), 4) << ", max " << num(s.stat(Stat::max), 4)
    << "</text>\n";
  std::string notes = m.higher_is_better ? "higher is better" : "lower is better";
  if (!std::isnan(m.ideal)) notes += "; ideal " + num(m.ideal, 4);
  if (h.below) notes += "; " + std::to_string(h.below) + " below " + num(h.lo, 4) + " not shown";
  if (h.above) notes += "; " + std::to_string(h.above) + " above " + num(h.hi, 4) + " not shown";
  o << "<text x=\"" << W / 2 << "\" y=\"64\" font-size=\"11\" fill=\"#555\" text-anchor=\"middle\">"
    << xml_escape(notes) << "</text>\n";

  // Grid lines and y ticks.
  for (double c = 0; c <= ymax + step / 2; c += step) {
    const double y = Y(c);
    o << "<line x1=\"" << left << "\" y1=\"" << fixed(y) << "\" x2=\"" << left + pw << "\" y2=\"" << fixed(y)
      << "\" stroke=\"#ddd\" stroke-width=\"1\"/>\n";
    o << "<line x1=\"" << left - 5 << "\" y1=\"" << fixed(y) << "\" x2=\"" << left << "\" y2=\"" << fixed(y)
      << "\" stroke=\"black\"/>\n";
    o << "<text x=\"" << left - 8 << "\" y=\"" << fixed(y + 4) << "\" font-size=\"11\" text-anchor=\"end\">"
      << num(c, 8) << "</text>\n";
  }
  // Bars and their counts.
  const double bw = pw / static_cast<double>(bins);
  for (std::size_t k = 0; k < bins; ++k) {
    const std::size_t c = h.counts[k];
    const double x = left + bw * static_cast<double>(k);
    const double y = Y(static_cast<double>(c));
    if (c > 0)
      o << "<rect x=\"" << fixed(x + 0.5) << "\" y=\"" << fixed(y) << "\" width=\"" << fixed(std::max(0.5, bw - 1))
        << "\" height=\"" << fixed(top + ph - y) << "\" fill=\"#4a78b0\" stroke=\"#2c4f7c\" stroke-width=\"0.5\"/>\n";
    if (c > 0) {
      const std::string label = std::to_string(c);
      const double cx = x + bw / 2;
      if (6.0 * static_cast<double>(label.size()) <= bw - 2)
        o << "<text x=\"" << fixed(cx) << "\" y=\"" << fixed(y - 3) << "\" font-size=\"10\" text-anchor=\"middle\">"
          << label << "</text>\n";
      else
        o << "<text x=\"" << fixed(cx + 3.5) << "\" y=\"" << fixed(y - 3)
          << "\" font-size=\"10\" transform=\"rotate(-90 " << fixed(cx + 3.5) << ' ' << fixed(y - 3) << ")\">" << label
          << "</text>\n";
    }
  }
  // The ideal value, when it is inside the range.
  if (!std::isnan(m.ideal) && m.ideal >= h.lo && m.ideal <= h.hi)
    o << "<line x1=\"" << fixed(X(m.ideal)) << "\" y1=\"" << top << "\" x2=\"" << fixed(X(m.ideal)) << "\" y2=\""
      << top + ph << "\" stroke=\"#c03030\" stroke-width=\"1.5\" stroke-dasharray=\"5,4\"/>\n"
      << "<text x=\"" << fixed(X(m.ideal) + 4) << "\" y=\"" << top + 12
      << "\" font-size=\"10\" fill=\"#c03030\">ideal</text>\n";
  // Axes, x ticks at bin edges (at most about 10 labels).
  o << "<line x1=\"" << left << "\" y1=\"" << top + ph << "\" x2=\"" << left + pw << "\" y2=\"" << top + ph
    << "\" stroke=\"black\" stroke-width=\"1.5\"/>\n";
  o << "<line x1=\"" << left << "\" y1=\"" << top << "\" x2=\"" << left << "\" y2=\"" << top + ph
    << "\" stroke=\"black\" stroke-width=\"1.5\"/>\n";
  std::size_t every = 1;
  while (bins / every > 10) every = every == 1 ? 2 : every == 2 ? 4 : every == 4 ? 5 : every * 2;
  for (std::size_t k = 0; k <= bins; ++k) {
    const double x = left + bw * static_cast<double>(k);
    const bool labelled = k % every == 0 || k == bins;
    o << "<line x1=\"" << fixed(x) << "\" y1=\"" << top + ph << "\" x2=\"" << fixed(x) << "\" y2=\""
      << top + ph + (labelled ? 6 : 3) << "\" stroke=\"black\"/>\n";
    if (labelled)
      o << "<text x=\"" << fixed(x) << "\" y=\"" << top + ph + 20 << "\" font-size=\"11\" text-anchor=\"middle\">"
        << num(h.lo + (h.hi - h.lo) * static_cast<double>(k) / static_cast<double>(bins), 4) << "</text>\n";
  }
  o << "<text x=\"" << left + pw / 2 << "\" y=\"" << H - 22 << "\" font-size=\"13\" text-anchor=\"middle\">" << m.name
    << "</text>\n";
  o << "<text x=\"22\" y=\"" << top + ph / 2 << "\" font-size=\"13\" text-anchor=\"middle\" transform=\"rotate(-90 22 "
    << top + ph / 2 << ")\">number of tetrahedra</text>\n";
  o << "</svg>\n";
  return o.str();
}

void write_quality_svgs(const std::string& dir, const QualityReport& report) {
  struct stat st {};
  if (::stat(dir.c_str(), &st) == 0) {
    if (!S_ISDIR(st.st_mode)) throw Error(dir, "--plot needs a folder, and this is a file");
  } else if (::mkdir(dir.c_str(), 0777) != 0) {
    throw Error(dir, std::string("cannot create the folder for --plot: ") + std::strerror(errno));
  }
  for (const MetricInfo& m : all_metrics()) {
    AtomicOutput out(dir + "/" + m.name + ".svg");
    out.stream() << quality_svg(report, m.metric);
    out.commit();
  }
}

}  // namespace geotet
