#include "csg/viz/learning_curve.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "csg/error.hpp"
#include "csg/io/atomic_file.hpp"
#include "csg/io/json.hpp"
#include "csg/viz/svg.hpp"

namespace csg::viz {

namespace {

std::string fmt(double v) { return svg_number(v, 1); }

struct Series {
  std::string label, colour;
  bool dashed = false;
  std::vector<double> y;  // NaN = missing
};

/// One panel: axes, grid, series and a legend, in the box (x0, y0, w, h).
void panel(std::ostringstream& o, double x0, double y0, double w, double h, const std::string& title,
    const std::vector<double>& epochs, const std::vector<Series>& series, bool unit_range) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  double lo = unit_range ? 0 : kInf, hi = unit_range ? 1 : -kInf;
  if (!unit_range)
    for (const auto& s : series)
      for (const double v : s.y)
        if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
  if (!(hi > lo)) lo = std::isfinite(lo) ? lo - 0.5 : 0, hi = lo + 1;
  const double pad = unit_range ? 0 : 0.05 * (hi - lo);
  lo -= pad, hi += pad;
  const double e0 = epochs.empty() ? 0 : epochs.front(), e1 = epochs.empty() ? 1 : std::max(epochs.back(), e0 + 1);
  auto X = [&](double e) { return x0 + (e - e0) / (e1 - e0) * w; };
  auto Y = [&](double v) { return y0 + h - (v - lo) / (hi - lo) * h; };
  o << "<text x='" << fmt(x0) << "' y='" << fmt(y0 - 8) << "' font-size='13' font-weight='bold'>" << xml_escape(title)
    << "</text>\n";
  o << "<rect x='" << fmt(x0) << "' y='" << fmt(y0) << "' width='" << fmt(w) << "' height='" << fmt(h)
    << "' fill='none' stroke='#888'/>\n";
  for (int k = 0; k <= 4; ++k) {
    const double v = lo + (hi - lo) * k / 4.0;
    o << "<line x1='" << fmt(x0) << "' x2='" << fmt(x0 + w) << "' y1='" << fmt(Y(v)) << "' y2='" << fmt(Y(v))
      << "' stroke='#ddd'/><text x='" << fmt(x0 - 4) << "' y='" << fmt(Y(v) + 4)
      << "' font-size='10' text-anchor='end'>" << (std::abs(v) < 10 ? std::to_string(v).substr(0, 5) : fmt(v))
      << "</text>\n";
  }
  for (const double e : epochs)
    o << "<text x='" << fmt(X(e)) << "' y='" << fmt(y0 + h + 14) << "' font-size='10' text-anchor='middle'>"
      << static_cast<int>(e) << "</text>\n";
  o << "<text x='" << fmt(x0 + w / 2) << "' y='" << fmt(y0 + h + 28)
    << "' font-size='11' text-anchor='middle'>epoch</text>\n";
  int row = 0;
  for (const auto& s : series) {
    std::string pts;
    for (std::size_t i = 0; i < s.y.size() && i < epochs.size(); ++i)
      if (std::isfinite(s.y[i])) pts += fmt(X(epochs[i])) + "," + fmt(Y(s.y[i])) + " ";
    if (pts.empty()) continue;
    o << "<polyline points='" << pts << "' fill='none' stroke='" << s.colour << "' stroke-width='2'"
      << (s.dashed ? " stroke-dasharray='6,4'" : "") << "/>\n";
    const double ly = y0 + 12 + 14 * row++;
    o << "<line x1='" << fmt(x0 + w + 10) << "' x2='" << fmt(x0 + w + 34) << "' y1='" << fmt(ly) << "' y2='" << fmt(ly)
      << "' stroke='" << s.colour << "' stroke-width='2'" << (s.dashed ? " stroke-dasharray='6,4'" : "")
      << "/><text x='" << fmt(x0 + w + 38) << "' y='" << fmt(ly + 4) << "' font-size='11'>" << xml_escape(s.label)
      << "</text>\n";
  }
}

double at(const nlohmann::json& r, std::initializer_list<const char*> path, const std::string& file, std::size_t k) {
  const nlohmann::json* j = &r;
  std::string field;
  for (const char* p : path) {
    if (!field.empty()) field += '.';
    field += p;
    if (!j->is_object() || !j->contains(p))
      throw Error(ErrorCode::parse, file, "records[" + std::to_string(k) + "]." + field, "missing");
    j = &(*j)[p];
  }
  if (j->is_null()) return std::numeric_limits<double>::quiet_NaN();
  if (!j->is_number())
    throw Error(ErrorCode::parse, file, "records[" + std::to_string(k) + "]." + field, "expected a number");
  return j->get<double>();
}

}  // namespace

std::string learning_curve_svg(
    const std::vector<nlohmann::json>& records, const std::string& title, const std::string& file) {
  std::vector<double> ep;
  Series step{"training steps (dropout)", "#999999", true, {}}, tl{"training set", "#1f77b4", true, {}},
      vl{"validation", "#d62728", false, {}};
  Series t1{"train top-1", "#1f77b4", true, {}}, t3{"train top-3", "#2ca02c", true, {}},
      v1{"val top-1", "#1f77b4", false, {}}, v3{"val top-3", "#2ca02c", false, {}},
      va{"val AUROC", "#9467bd", false, {}}, vf{"val F1", "#ff7f0e", false, {}};
  for (std::size_t k = 0; k < records.size(); ++k) {
    const auto& r = records[k];
    ep.push_back(at(r, {"epoch"}, file, k));
    step.y.push_back(at(r, {"train_loss"}, file, k));
    tl.y.push_back(at(r, {"train", "loss"}, file, k));
    vl.y.push_back(at(r, {"val", "loss"}, file, k));
    t1.y.push_back(at(r, {"train", "top1"}, file, k));
    t3.y.push_back(at(r, {"train", "top3"}, file, k));
    v1.y.push_back(at(r, {"val", "top1"}, file, k));
    v3.y.push_back(at(r, {"val", "top3"}, file, k));
    va.y.push_back(at(r, {"val", "auroc"}, file, k));
    vf.y.push_back(at(r, {"val", "f1"}, file, k));
  }
  std::ostringstream o;
  o << "<svg xmlns='http://www.w3.org/2000/svg' width='1100' height='360' font-family='sans-serif'>\n";
  o << "<rect width='1100' height='360' fill='white'/>\n";
  o << "<text x='20' y='22' font-size='15' font-weight='bold'>" << xml_escape(title) << "</text>\n";
  panel(o, 60, 60, 330, 240, "loss", ep, {step, tl, vl}, false);
  panel(o, 620, 60, 300, 240, "ranking (docs/eval.md)", ep, {t1, t3, v1, v3, va, vf}, true);
  o << "</svg>\n";
  return o.str();
}

std::vector<nlohmann::json> read_training_log(const std::string& path) {
  const std::string text = io::read_file(path);
  std::vector<nlohmann::json> out;
  std::size_t line = 0, pos = 0;
  while (pos < text.size()) {
    const std::size_t end = std::min(text.find('\n', pos), text.size());
    ++line;
    const std::string_view l(text.data() + pos, end - pos);
    pos = end + 1;
    if (l.find_first_not_of(" \t\r") == std::string_view::npos) continue;
    try {
      out.push_back(io::parse_json(l, path));
    } catch (const Error& e) {
      throw Error(e.code(), path + ":" + std::to_string(line), e.field(), e.problem());
    }
  }
  if (out.empty()) throw Error(ErrorCode::parse, path, "", "no records");
  return out;
}

}  // namespace csg::viz
