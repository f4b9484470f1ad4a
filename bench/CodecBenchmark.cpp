// The wire codecs: message framing (net/Message.h) and scene serialization
// (SceneCodec.h). bytes_per_second counts the bytes of the encoded form.
//   build/bench/aura-bench-codec --benchmark_min_time=1
#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>
#include <vector>

#include "aura/Camera.h"
#include "aura/Geometry.h"
#include "aura/Scene.h"
#include "aura/Shape.h"
#include "aura/Texture.h"
#include "aura/TransferFunction.h"
#include "core/cluster/SceneCodec.h"
#include "core/net/Message.h"

namespace {

namespace net = aura::net;

constexpr std::size_t kMaxPayload = std::size_t(1) << 30;

net::Message message(std::size_t payloadBytes) {
  net::Message m{net::MessageType::SceneUpdate, 42, std::vector<std::byte>(payloadBytes)};
  for (std::size_t i = 0; i < payloadBytes; ++i) m.payload[i] = std::byte(i * 7);
  return m;
}

void messageEncode(benchmark::State& state) {
  const net::Message m = message(std::size_t(state.range(0)));
  for (auto _ : state) {
    const auto bytes = net::Encode(m);
    benchmark::DoNotOptimize(bytes.data());
  }
  state.SetBytesProcessed(std::int64_t(state.iterations()) * std::int64_t(net::kHeaderSize + m.payload.size()));
}

// Header and payload in reads of `chunk` bytes (state.range(1)), Next()
// after each read as Connection does; one Decoder for all messages.
void messageDecode(benchmark::State& state) {
  const auto bytes = net::Encode(message(std::size_t(state.range(0))));
  const std::size_t chunk = std::size_t(state.range(1));
  net::Decoder decoder(kMaxPayload);
  net::Message out;
  for (auto _ : state) {
    std::size_t complete = 0;
    for (std::size_t at = 0; at < bytes.size(); at += chunk) {
      decoder.Feed(std::span(bytes).subspan(at, std::min(chunk, bytes.size() - at)));
      while (decoder.Next(out) == net::DecodeStatus::Complete) ++complete;
    }
    if (complete != 1) state.SkipWithError("the decoder did not give back the message");
    benchmark::DoNotOptimize(out.payload.data());
  }
  state.SetBytesProcessed(std::int64_t(state.iterations()) * std::int64_t(bytes.size()));
}

// A volume scene as the master sends it: a 256^3 R16 texture (32 MiB) on a
// VolumeCube with a transfer function, under the camera.
std::unique_ptr<aura::Scene> volumeScene() {
  auto scene = std::make_unique<aura::Scene>();
  auto texture = std::make_shared<aura::Texture>(aura::Texture::Format::R16, 256, 256, 256);
  auto& data = texture->MutableData();
  for (std::size_t i = 0; i < data.size(); ++i) data[i] = std::byte(i * 13 >> 3);
  auto volume = std::make_shared<aura::Geometry>("volume");
  volume->AddShape(std::make_shared<aura::VolumeCube>(aura::Box(-0.5f, -0.5f, -0.5f, 0.5f, 0.5f, 0.5f)));
  volume->SetAppearance(std::make_shared<aura::Appearance>());
  volume->GetAppearance()->AddTexture(texture);
  volume->GetAppearance()->SetTransferFunction(
      std::make_shared<aura::TransferFunction>(aura::TransferFunctionPreset("ct-bone")));
  scene->AddGraph(volume);
  scene->GetCamera()->SetPerspective(0.6f, 0.1f, 20.0f);
  scene->GetCamera()->LookAt({0.0f, -3.5f, 0.9f}, glm::vec3(0.0f), {0.0f, 0.0f, 1.0f});
  return scene;
}

void orbit(aura::Scene& scene, float angle) {
  scene.GetCamera()->LookAt({3.5f * std::sin(angle), -3.5f * std::cos(angle), 0.9f}, glm::vec3(0.0f),
                            {0.0f, 0.0f, 1.0f});
}

// The first Encode() of a fresh encoder: the whole scene.
void sceneEncodeFull(benchmark::State& state) {
  const auto scene = volumeScene();
  std::size_t bytes = 0;
  for (auto _ : state) {
    aura::SceneEncoder encoder;
    const auto full = encoder.Encode(*scene);
    bytes = full.size();
    benchmark::DoNotOptimize(full.data());
  }
  state.SetBytesProcessed(std::int64_t(state.iterations()) * std::int64_t(bytes));
}

// The full scene applied to a fresh replica.
void sceneDecodeFull(benchmark::State& state) {
  const auto full = aura::SceneEncoder().Encode(*volumeScene());
  for (auto _ : state) {
    aura::Scene scene;
    aura::SceneReplica(scene).Apply(full);
    benchmark::DoNotOptimize(&scene);
  }
  state.SetBytesProcessed(std::int64_t(state.iterations()) * std::int64_t(full.size()));
}

// A frame's update after the camera moved: the encoder compares every node
// with what it sent (the texture by revision only).
void sceneEncodeCameraDelta(benchmark::State& state) {
  const auto scene = volumeScene();
  aura::SceneEncoder encoder;
  encoder.Encode(*scene);
  float angle = 0.0f;
  std::size_t bytes = 0;
  for (auto _ : state) {
    orbit(*scene, angle += 0.01f);
    const auto delta = encoder.Encode(*scene);
    bytes = delta.size();
    benchmark::DoNotOptimize(delta.data());
  }
  state.counters["delta_bytes"] = double(bytes);
  state.SetBytesProcessed(std::int64_t(state.iterations()) * std::int64_t(bytes));
}

// That update applied by a replica that holds the scene.
void sceneApplyCameraDelta(benchmark::State& state) {
  const auto master = volumeScene();
  aura::SceneEncoder encoder;
  aura::Scene scene;
  aura::SceneReplica replica(scene);
  replica.Apply(encoder.Encode(*master));
  orbit(*master, 0.5f);
  const auto delta = encoder.Encode(*master);
  for (auto _ : state) replica.Apply(delta);  // the same camera again: the same work
  state.SetBytesProcessed(std::int64_t(state.iterations()) * std::int64_t(delta.size()));
}

BENCHMARK(messageEncode)->ArgName("payload")->Arg(64)->Arg(64 << 10)->Arg(4 << 20);
// 1448: a TCP segment's payload; 256 KiB: Connection's read buffer.
BENCHMARK(messageDecode)
    ->ArgNames({"payload", "chunk"})
    ->Args({64, 1448})
    ->Args({64 << 10, 1448})
    ->Args({4 << 20, 1448})
    ->Args({4 << 20, 64 << 10})
    ->Args({4 << 20, 256 << 10});
BENCHMARK(sceneEncodeFull)->Unit(benchmark::kMillisecond);
BENCHMARK(sceneDecodeFull)->Unit(benchmark::kMillisecond);
BENCHMARK(sceneEncodeCameraDelta);
BENCHMARK(sceneApplyCameraDelta);

}  // namespace

BENCHMARK_MAIN();
