// ParaView presets: a JSON array of objects with "Name", "ColorSpace",
// "RGBPoints" (x r g b ...) and optionally "Points" (x alpha midpoint
// sharpness ..., the opacity), as vtkSMTransferFunctionProxy writes them.
// Colour and opacity become one piecewise-linear function: every x of
// either gets a point, and a step (a jump at one x) two points.
#include "core/io/ParaViewPreset.h"

#include <algorithm>
#include <cmath>

#include <nlohmann/json.hpp>

#include "aura/Error.h"
#include "core/io/ColorSpaces.h"
#include "core/io/FieldText.h"

namespace aura {
namespace {

using nlohmann::json;

// (x, value) points with x ascending; equal xs make a step.
template <typename V>
using Curve = std::vector<std::pair<double, V>>;

// The value just left (right = false) or right of x.
template <typename V>
V evaluate(const Curve<V>& c, double x, bool right) {
  const auto below = [](const std::pair<double, V>& p, double v) { return p.first < v; };
  const auto above = [](double v, const std::pair<double, V>& p) { return v < p.first; };
  auto hi = right ? std::upper_bound(c.begin(), c.end(), x, above) : std::lower_bound(c.begin(), c.end(), x, below);
  if (hi == c.begin()) return c.front().second;
  if (hi == c.end()) return c.back().second;
  const auto lo = hi - 1;
  if (hi->first == lo->first) return right ? hi->second : lo->second;
  return glm::mix(lo->second, hi->second, float((x - lo->first) / (hi->first - lo->first)));
}

class PresetReader {
 public:
  PresetReader(const std::string& file, const json& preset, const std::string& label)
      : file_(file), preset_(preset), label_(label) {}

  [[noreturn]] void fail(const std::string& field, const std::string& expected, const std::string& got) const {
    throwFieldError(file_ + ": " + label_, field, expected, got);
  }

  // The array of numbers in field, n per point; empty when the field is absent.
  std::vector<double> tuples(const std::string& field, std::size_t n, const std::string& form) const {
    const std::string expected = std::to_string(n) + " numbers per point (" + form + ")";
    if (!preset_.contains(field)) return {};
    const json& a = preset_[field];
    if (!a.is_array()) fail(field, expected, std::string("a ") + a.type_name());
    std::vector<double> v;
    for (const json& e : a) {
      if (!e.is_number()) fail(field, expected, std::string("a ") + e.type_name() + " at " + std::to_string(v.size()));
      v.push_back(e.get<double>());
    }
    if (v.empty() || v.size() % n != 0) fail(field, expected, std::to_string(v.size()) + " numbers");
    return v;
  }

  void inUnit(const std::string& field, const std::string& what, double v, std::size_t point) const {
    if (!(v >= 0.0 && v <= 1.0))
      fail(field, what + " in [0, 1]", numberText(float(v)) + " at point " + std::to_string(point + 1));
  }

  // RGBPoints as a curve; "Step" holds each colour up to the next point.
  Curve<glm::vec3> colours() const {
    if (preset_.contains("IndexedColors"))
      fail("IndexedColors", "a continuous colour map (RGBPoints)", "an indexed (categorical) one");
    const std::vector<double> v = tuples("RGBPoints", 4, "x r g b");
    if (v.empty()) fail("RGBPoints", "4 numbers per point (x r g b)", "nothing");
    Curve<glm::vec3> c;
    for (std::size_t i = 0; i < v.size(); i += 4) {
      for (int k = 1; k < 4; ++k) inUnit("RGBPoints", "r g b", v[i + k], i / 4);
      c.emplace_back(v[i], glm::vec3(float(v[i + 1]), float(v[i + 2]), float(v[i + 3])));
    }
    std::stable_sort(c.begin(), c.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    const std::string space = colorSpace();
    if (space == "Step") {
      for (std::size_t i = 1; i < c.size(); i += 2)
        c.insert(c.begin() + std::ptrdiff_t(i), {c[i].first, c[i - 1].second});
    } else if (space != "RGB") {
      const ColorSpace cs = space == "HSV"         ? ColorSpace::Hsv
                            : space == "Diverging" ? ColorSpace::Diverging
                                                   : ColorSpace::Lab;  // Lab/CIEDE2000 too
      c = resampled(c, cs, flag("HSVWrap"));
    }
    return c;
  }

  // Points (x alpha midpoint sharpness) as a curve, midpoint and sharpness as
  // vtkPiecewiseFunction applies them; without Points ParaView's default
  // opacity, a ramp from 0 to 1 over the colours' range.
  Curve<float> opacities(const Curve<glm::vec3>& colours) const {
    const std::vector<double> v = tuples("Points", 4, "x alpha midpoint sharpness");
    if (v.empty()) return {{colours.front().first, 0.0f}, {colours.back().first, 1.0f}};
    struct Node {
      double x, alpha, midpoint, sharpness;
    };
    std::vector<Node> nodes;
    for (std::size_t i = 0; i < v.size(); i += 4) {
      inUnit("Points", "alpha", v[i + 1], i / 4);
      inUnit("Points", "midpoint", v[i + 2], i / 4);
      inUnit("Points", "sharpness", v[i + 3], i / 4);
      nodes.push_back({v[i], v[i + 1], v[i + 2], v[i + 3]});
    }
    std::stable_sort(nodes.begin(), nodes.end(), [](const Node& a, const Node& b) { return a.x < b.x; });
    Curve<float> c;
    for (std::size_t i = 0; i < nodes.size(); ++i) {
      c.emplace_back(nodes[i].x, float(nodes[i].alpha));
      if (i + 1 < nodes.size()) segment(nodes[i].x, nodes[i + 1].x, nodes[i].alpha, nodes[i + 1].alpha,
                                        nodes[i].midpoint, nodes[i].sharpness, c);
    }
    return c;
  }

  std::string colorSpace() const {
    static const char* const kSpaces[] = {"RGB", "HSV", "Lab", "CIELAB", "Lab/CIEDE2000", "Diverging", "Step"};
    if (!preset_.contains("ColorSpace")) return "RGB";
    const json& s = preset_["ColorSpace"];
    for (const char* name : kSpaces)
      if (s.is_string() && s.get<std::string>() == name) return name;
    fail("ColorSpace", "RGB, HSV, Lab, CIELAB, Lab/CIEDE2000, Diverging or Step", s.dump());
  }

  bool flag(const std::string& field) const {
    if (!preset_.contains(field)) return false;
    const json& f = preset_[field];
    if (f.is_boolean()) return f.get<bool>();
    if (f.is_number_integer() && (f.get<int>() == 0 || f.get<int>() == 1)) return f.get<int>() == 1;
    fail(field, "true or false", f.dump());
  }

 private:
  // The points between two opacity nodes that are not at the default
  // midpoint 0.5 and sharpness 0 (a straight line): a kink at the midpoint
  // (sharpness 0), a step there (sharpness 1), or the curve sampled.
  // Colours interpolated in another space than RGB, sampled at 32 points
  // per segment: piecewise linear in RGB between the samples.
  static Curve<glm::vec3> resampled(const Curve<glm::vec3>& c, ColorSpace space, bool hsvWrap) {
    constexpr int kSamples = 32;
    Curve<glm::vec3> out;
    for (std::size_t i = 0; i + 1 < c.size(); ++i) {
      const auto& [x1, c1] = c[i];
      const auto& [x2, c2] = c[i + 1];
      for (int k = 0; k < (x2 > x1 ? kSamples : 1); ++k) {
        const double u = double(k) / kSamples;
        out.emplace_back(x1 + u * (x2 - x1), interpolateColor(space, c1, c2, u, hsvWrap));
      }
    }
    out.push_back(c.back());
    return out;
  }

  static void segment(double x1, double x2, double y1, double y2, double midpoint, double sharpness,
                      Curve<float>& c) {
    if (midpoint == 0.5 && sharpness == 0.0) return;
    const double m = std::clamp(midpoint, 0.00001, 0.99999);
    const double xm = x1 + m * (x2 - x1);
    if (sharpness < 0.01) {
      c.emplace_back(xm, float(0.5 * (y1 + y2)));
    } else if (sharpness > 0.99) {
      c.emplace_back(xm, float(y1));
      c.emplace_back(xm, float(y2));
    } else {
      constexpr int kSamples = 32;
      for (int k = 1; k < kSamples; ++k) {
        const double u = double(k) / kSamples;
        double s = u < m ? 0.5 * u / m : 0.5 + 0.5 * (u - m) / (1.0 - m);
        const double e = 1.0 + 10.0 * sharpness;
        s = s < 0.5 ? 0.5 * std::pow(2.0 * s, e) : (s > 0.5 ? 1.0 - 0.5 * std::pow(2.0 * (1.0 - s), e) : s);
        const double ss = s * s, sss = ss * s, t = (1.0 - sharpness) * (y2 - y1);
        const double y =
            (2 * sss - 3 * ss + 1) * y1 + (-2 * sss + 3 * ss) * y2 + (sss - 2 * ss + s) * t + (sss - ss) * t;
        c.emplace_back(x1 + u * (x2 - x1), float(std::clamp(y, std::min(y1, y2), std::max(y1, y2))));
      }
    }
  }

  const std::string& file_;
  const json& preset_;
  std::string label_;
};

TransferFunction convert(const PresetReader& r) {
  if (r.flag("UseLogScale")) r.fail("UseLogScale", "false (log-scaled presets are not supported)", "true");
  const Curve<glm::vec3> colours = r.colours();
  const Curve<float> alphas = r.opacities(colours);
  std::vector<double> xs;
  for (const auto& p : colours) xs.push_back(p.first);
  for (const auto& p : alphas) xs.push_back(p.first);
  std::sort(xs.begin(), xs.end());
  xs.erase(std::unique(xs.begin(), xs.end()), xs.end());
  std::vector<TransferFunction::Point> points;
  for (double x : xs) {
    const Color left(evaluate(colours, x, false), evaluate(alphas, x, false));
    const Color right(evaluate(colours, x, true), evaluate(alphas, x, true));
    points.push_back({float(x), left});
    if (right != left) points.push_back({float(x), right});
  }
  return TransferFunction(points, r.flag("Normalized"));
}

std::string nameOf(const json& preset) {
  return preset.is_object() && preset.contains("Name") && preset["Name"].is_string()
             ? preset["Name"].get<std::string>()
             : "";
}

}  // namespace

TransferFunction parseParaViewPreset(const std::string& file, std::span<const std::byte> bytes,
                                     const std::string& name) {
  const char* text = reinterpret_cast<const char*>(bytes.data());
  json presets;
  try {
    presets = json::parse(text, text + bytes.size());
  } catch (const json::parse_error& e) {
    const std::size_t at = std::min<std::size_t>(e.byte > 0 ? e.byte - 1 : 0, bytes.size());
    const std::string_view before(text, at);
    const std::size_t line = 1 + std::size_t(std::count(before.begin(), before.end(), '\n'));
    const std::size_t column = at - (before.rfind('\n') == std::string_view::npos ? 0 : before.rfind('\n') + 1) + 1;
    throw FileError(file + ":" + std::to_string(line) + ":" + std::to_string(column) +
                    ": expected JSON (a ParaView preset file), got invalid syntax");
  }
  if (presets.is_object()) presets = json::array({presets});
  if (!presets.is_array())
    throwFieldError(file, "presets", "an array of ParaView presets", std::string("a ") + presets.type_name());
  if (presets.empty()) throwFieldError(file, "presets", "at least one preset", "an empty array");
  for (std::size_t i = 0; i < presets.size(); ++i) {
    const json& p = presets[i];
    const std::string label = nameOf(p).empty() ? "preset " + std::to_string(i + 1) : "preset " + quote(nameOf(p));
    if (!p.is_object()) throwFieldError(file, label, "an object", std::string("a ") + p.type_name());
    if (name.empty() || nameOf(p) == name) return convert(PresetReader(file, p, label));
  }
  std::string known;
  for (const json& p : presets) known += (known.empty() ? "" : ", ") + quote(nameOf(p));
  throw FileError(file + ": no preset named " + quote(name) + " (known: " + known + ")");
}

}  // namespace aura
