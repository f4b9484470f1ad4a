// Maps data values to colour and opacity.
#pragma once

#include <string>
#include <vector>

#include "aura/Math.h"

namespace aura {

// Piecewise-linear control points value -> straight RGBA. Values are in data
// units (e.g. Hounsfield), or in [0, 1] of the texture's value range when
// Normalized() is set. Alpha is the opacity of one OpacityUnit() of world
// distance (ParaView's "scalar opacity unit distance"); renderers correct
// it for their sample distance, so sampling changes quality, not the picture.
class TransferFunction {
 public:
  struct Point {
    float value;
    Color color;  // straight (not premultiplied) RGBA
    bool operator==(const Point&) const = default;
  };

  TransferFunction() = default;
  explicit TransferFunction(std::vector<Point> points, bool normalized = false);

  void AddPoint(float value, const Color& color);  // keeps points sorted by value
  void SetPoints(std::vector<Point> points);       // sorts them by value
  const std::vector<Point>& Points() const { return points_; }
  bool Normalized() const { return normalized_; }
  void SetNormalized(bool n) { normalized_ = n; }

  Color Evaluate(float value) const;  // straight RGBA; clamps outside the points; empty -> 0

  // n premultiplied RGBA entries sampling [lo, hi] of data values (entry 0
  // at lo, entry n-1 at hi); for a normalized function lo and hi are ignored.
  std::vector<Color> Table(float lo, float hi, unsigned n = 256) const;

  // World distance over which a point's alpha holds; 0 (the default): the
  // smallest voxel spacing of the volume it colours.
  float OpacityUnit() const { return opacityUnit_; }
  void SetOpacityUnit(float d);  // d >= 0

  std::uint64_t Revision() const { return revision_; }
  bool operator==(const TransferFunction& o) const {
    return points_ == o.points_ && normalized_ == o.normalized_ && opacityUnit_ == o.opacityUnit_;
  }

 private:
  std::vector<Point> points_;
  bool normalized_ = false;
  float opacityUnit_ = 0.0f;
  std::uint64_t revision_ = 0;
};

// Named presets: "ct-bone", "ct-skin", "mri-brain", "grayscale". Throws FileError
// listing the known names for an unknown one.
TransferFunction TransferFunctionPreset(const std::string& name);
std::vector<std::string> TransferFunctionPresetNames();

// Loads a transfer function file (format in docs/transfer-functions.md), or
// a ParaView preset file (.json; "file.json#Name" picks a preset by name,
// else the first); errors name the file, the line or preset, and what was
// expected.
TransferFunction LoadTransferFunction(const std::string& path);

// Writes tf in the file format LoadTransferFunction reads, every number
// exactly; FileError naming path when it cannot.
void SaveTransferFunction(const TransferFunction& tf, const std::string& path);

// A preset name or a file path (as LoadTransferFunction takes it).
TransferFunction TransferFunctionFromSpec(const std::string& presetOrPath);

}  // namespace aura
