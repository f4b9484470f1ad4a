#include <algorithm>

#include "aura/Error.h"
#include "aura/Reactor.h"

namespace aura {
namespace {

// The centre of a function's value span.
float centre(const TransferFunction& tf) {
  const auto& p = tf.Points();
  return p.empty() ? 0.0f : 0.5f * (p.front().value + p.back().value);
}

float span(const TransferFunction& tf) {
  const auto& p = tf.Points();
  return p.empty() ? 0.0f : p.back().value - p.front().value;
}

}  // namespace

KeyReactor::KeyReactor(std::shared_ptr<TransferFunction> tf, Options options)
    : tf_(std::move(tf)), options_(std::move(options)) {
  AURA_ASSERT(tf_ != nullptr, "aura::KeyReactor: needs a transfer function");
  AURA_ASSERT(options_.levelStep > 0 && options_.widthFactor > 1,
              "aura::KeyReactor: need levelStep > 0 and widthFactor > 1");
  original_ = *tf_;
  base_ = original_;
}

bool KeyReactor::React(const InputEvent& e, Scene& /*scene*/) {
  if (e.kind != InputEvent::Kind::Key || e.action == 0) return false;
  switch (e.key) {
    case kLeft: offset_ -= options_.levelStep * span(base_); break;
    case kRight: offset_ += options_.levelStep * span(base_); break;
    case kUp: scale_ *= options_.widthFactor; break;
    case kDown: scale_ /= options_.widthFactor; break;
    case kP:
      if (options_.presets.empty()) return false;
      base_ = options_.presets[preset_];
      preset_ = (preset_ + 1) % options_.presets.size();
      offset_ = 0;
      scale_ = 1;
      break;
    case kR:
      base_ = original_;
      preset_ = 0;
      offset_ = 0;
      scale_ = 1;
      break;
    case kS:
      if (options_.screenshot && e.action == 1) options_.screenshot();
      return false;
    default: return false;
  }
  apply();
  return true;
}

void KeyReactor::apply() {
  const float c = centre(base_);
  std::vector<TransferFunction::Point> points = base_.Points();
  for (TransferFunction::Point& p : points) p.value = c + offset_ + (p.value - c) * scale_;
  tf_->SetPoints(std::move(points));
  tf_->SetNormalized(base_.Normalized());
  tf_->SetOpacityUnit(base_.OpacityUnit());
}

}  // namespace aura
