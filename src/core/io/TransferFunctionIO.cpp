// Transfer-function presets, the text file format of
// docs/transfer-functions.md, and ParaView's JSON presets (ParaViewPreset.cpp).
#include "aura/TransferFunction.h"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>

#include "aura/Error.h"
#include "core/io/FieldText.h"
#include "core/io/ParaViewPreset.h"
#include "core/io/VolumeFile.h"

namespace aura {
namespace {

using Points = std::vector<TransferFunction::Point>;

// Alphas are per opacity unit (about one slice), so a few hundred slices of
// bone at 0.4 are opaque while skin at 0.03 stays a veil.
const Points kBonePoints = {
    {200.0f, {0.80f, 0.55f, 0.40f, 0.00f}},
    {300.0f, {0.90f, 0.80f, 0.70f, 0.15f}},
    {700.0f, {1.00f, 0.95f, 0.88f, 0.40f}},
    {1500.0f, {1.00f, 1.00f, 1.00f, 0.50f}},
};

TransferFunction ctBone() {
  Points p = {{-1024.0f, {0.0f, 0.0f, 0.0f, 0.0f}}};
  p.insert(p.end(), kBonePoints.begin(), kBonePoints.end());
  return TransferFunction(p);
}

TransferFunction ctSkin() {
  Points p = {
      {-1024.0f, {0.0f, 0.0f, 0.0f, 0.0f}},
      {-600.0f, {0.90f, 0.60f, 0.40f, 0.00f}},
      {-500.0f, {0.95f, 0.65f, 0.45f, 0.03f}},
      {-100.0f, {1.00f, 0.72f, 0.52f, 0.03f}},
      {0.0f, {1.00f, 0.72f, 0.52f, 0.00f}},
  };
  p.insert(p.end(), kBonePoints.begin(), kBonePoints.end());
  return TransferFunction(p);
}

TransferFunction mriBrain() {
  return TransferFunction({
      {40.0f, {0.30f, 0.20f, 0.20f, 0.00f}},
      {120.0f, {0.80f, 0.60f, 0.50f, 0.05f}},
      {200.0f, {1.00f, 0.95f, 0.90f, 0.20f}},
  });
}

TransferFunction grayscale() {
  return TransferFunction({{0.0f, {0.0f, 0.0f, 0.0f, 0.0f}}, {1.0f, {1.0f, 1.0f, 1.0f, 0.5f}}}, true);
}

const std::map<std::string, TransferFunction (*)()>& presets() {
  static const std::map<std::string, TransferFunction (*)()> kPresets = {
      {"ct-bone", ctBone}, {"ct-skin", ctSkin}, {"grayscale", grayscale}, {"mri-brain", mriBrain}};
  return kPresets;
}

std::string knownNames() {
  std::string s;
  for (const std::string& name : TransferFunctionPresetNames()) s += (s.empty() ? "" : ", ") + name;
  return s;
}

// "value r g b a": 5 finite numbers, colour in [0, 1]; nullopt and the reason otherwise.
std::optional<TransferFunction::Point> parsePoint(std::string_view line, std::string& expected) {
  float v[5];
  std::size_t n = 0;
  while (!(line = trim(line)).empty()) {
    const std::size_t end = std::min(line.find_first_of(" \t"), line.size());
    if (n == 5) break;
    const auto [ptr, ec] = std::from_chars(line.data(), line.data() + end, v[n]);
    if (ec != std::errc() || ptr != line.data() + end || !std::isfinite(v[n])) break;
    ++n;
    line.remove_prefix(end);
  }
  if (n != 5 || !line.empty()) {
    expected = "\"value r g b a\" (5 numbers)";
    return std::nullopt;
  }
  if (!std::all_of(v + 1, v + 5, [](float c) { return c >= 0.0f && c <= 1.0f; })) {
    expected = "r g b a in [0, 1]";
    return std::nullopt;
  }
  return TransferFunction::Point{v[0], Color(v[1], v[2], v[3], v[4])};
}

}  // namespace

TransferFunction TransferFunctionPreset(const std::string& name) {
  const auto it = presets().find(name);
  if (it == presets().end())
    throw FileError("unknown transfer function preset \"" + name + "\" (known: " + knownNames() + ")");
  return it->second();
}

std::vector<std::string> TransferFunctionPresetNames() {
  std::vector<std::string> names;
  for (const auto& entry : presets()) names.push_back(entry.first);
  return names;
}

TransferFunction LoadTransferFunction(const std::string& path) {
  // "presets.json#Name" picks a preset of a ParaView file by its name.
  const std::string lower = lowerCase(path);
  const std::size_t json = lower.find(".json#");
  if (json != std::string::npos || lower.ends_with(".json")) {
    const std::string file = json == std::string::npos ? path : path.substr(0, json + 5);
    const std::string name = json == std::string::npos ? "" : path.substr(json + 6);
    return parseParaViewPreset(file, readFileBytes(file), name);
  }
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw FileError(path + ": cannot open: is a directory");
  errno = 0;
  std::ifstream in(path);
  if (!in) throw FileError(path + ": cannot open: " + (errno != 0 ? std::strerror(errno) : "unknown error"));

  TransferFunction tf;
  bool any = false;
  std::string text;
  for (int lineNo = 1; std::getline(in, text); ++lineNo) {
    std::string_view line = text;
    line = trim(line.substr(0, line.find('#')));
    if (line.empty()) continue;
    if (line == "normalized") {
      tf.SetNormalized(true);
      continue;
    }
    if (line.starts_with("opacity-unit")) {
      const auto unit = parseNumbers(line.substr(std::string_view("opacity-unit").size()), 1);
      if (!unit || !isSpacing((*unit)[0]))
        throw FileError(path + ":" + std::to_string(lineNo) +
                        ": expected \"opacity-unit D\" with a world distance D > 0, got \"" + std::string(line) +
                        "\"");
      tf.SetOpacityUnit(float((*unit)[0]));
      continue;
    }
    std::string expected;
    const std::optional<TransferFunction::Point> p = parsePoint(line, expected);
    if (!p) {
      throw FileError(path + ":" + std::to_string(lineNo) + ": expected " + expected + ", got \"" +
                      std::string(line) + "\"");
    }
    tf.AddPoint(p->value, p->color);
    any = true;
  }
  if (in.bad()) throw FileError(path + ": cannot read: " + std::strerror(errno));
  if (!any) throw FileError(path + ": expected at least one \"value r g b a\" line, got none");
  return tf;
}

void SaveTransferFunction(const TransferFunction& tf, const std::string& path) {
  errno = 0;
  std::ofstream out(path);
  if (!out) throw FileError(path + ": cannot write: " + (errno != 0 ? std::strerror(errno) : "unknown error"));
  out << "# aura transfer function: value r g b a (straight alpha per opacity unit)\n";
  if (tf.Normalized()) out << "normalized\n";
  if (tf.OpacityUnit() > 0.0f) out << "opacity-unit " << numberText(tf.OpacityUnit()) << "\n";
  for (const TransferFunction::Point& p : tf.Points()) {
    out << numberText(p.value);
    for (int c = 0; c < 4; ++c) out << ' ' << numberText(p.color[c]);
    out << '\n';
  }
  out.flush();
  if (!out) throw FileError(path + ": cannot write: " + std::strerror(errno));
}

TransferFunction TransferFunctionFromSpec(const std::string& presetOrPath) {
  if (presets().contains(presetOrPath)) return TransferFunctionPreset(presetOrPath);
  std::error_code ec;
  // A bare word that is no file is most likely a misspelt preset.
  if (!std::filesystem::exists(presetOrPath, ec) &&
      presetOrPath.find_first_of("/.") == std::string::npos)
    return TransferFunctionPreset(presetOrPath);
  return LoadTransferFunction(presetOrPath);
}

}  // namespace aura
