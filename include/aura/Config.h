// aura.cfg: the XML file that sets up an Aura process.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "aura/Endpoint.h"

namespace aura {

// One <Processor name="..." key="value"/> of a Viewport chain. The extra
// attributes are the processor's parameters; it rejects unknown ones.
struct ProcessorConfig {
  std::string name;
  std::map<std::string, std::string> params;
  std::string file;  // where it was written, for error messages
  int line = 0;
};

struct ViewportConfig {
  std::string type = "default";  // default | remote | slave
  std::vector<ProcessorConfig> processors;
  int line = 0;
};

// The form of the pixel messages between ranks (SortLast sparse): dense
// rows, or only the pixels with alpha != 0. Its aura.cfg names are in the
// compositing strategy table.
enum class Sparse : std::uint8_t { Off, Rect, Rle };
// LZ4 on top of that form (SortLast compress), for slow links: never, on
// every message, or per message where the link's measured rate says it pays
// (Auto, core/compositing/LinkModel.h); names in the same table.
enum class Compress : std::uint8_t { Off, Lz4, Auto };

// Every field has the default that config/aura.cfg documents. Values are
// parsed once, when the file is read: the fields hold typed values.
struct Config {
  struct Display {
    unsigned width = 512;
    unsigned height = 512;
    std::string mode = "headless";               // headless | window
    std::string output = "frames/frame_%04d.png";  // printf pattern of the frame number
    std::string title = "Aura";
  } display;
  struct Server {
    std::string mode = "local";           // local | remote
    Endpoint ars{"127.0.0.1", 7700};      // the ARS
    std::string bind = "127.0.0.1";       // address services listen on
    std::string advertise;                // address peers reach them at; "": from bind (docs/ars.md)
    std::string token;                    // session token ($AURA_TOKEN wins: see LoadConfig)
    unsigned framesInFlight = 2;
    unsigned timeoutMs = 5000;            // every blocking network wait
    unsigned maxMessageBytes = 512u << 20;
    unsigned idleTimeoutMs = 30000;       // the display drops a slave that sends nothing this long; 0: never
    unsigned maxConnections = 1024;       // per service (ARS, display), hellos included
    std::string forward = "tree";         // chain | tree
    std::optional<Endpoint> display;      // aura-display; none: no display (sort-last needs one)
    bool tls = false;                     // every link over TLS (docs/security.md)
    std::string certificate;              // PEM files, tls on: this process's certificate,
    std::string key;                      // its private key,
    std::string ca;                       // and the CA every peer's certificate is signed by
  } server;
  struct Renderer {
    std::string context = "osmesa";       // osmesa | egl | glfw
    std::string framebuffer = "rgba8";    // rgba8 | rgba16f | rgba32f
    std::string method = "raycast";       // raycast | slicing (docs/rendering.md)
    float sampling = 1.0f;                // samples per voxel spacing: the quality knob
    unsigned slices = 0;                  // > 0: samples across the box diagonal instead of sampling
    bool shading = true;                  // Blinn-Phong from the gradient, lit by the scene's lights
    bool preIntegration = false;          // pre-integrated transfer function; off: jittered point samples
    float earlyTermination = 0.99f;       // a ray stops at this opacity; 1: never
    unsigned refinement = 2;              // ray casting's sub-samples where a segment's ends show opacity; 1: off
    bool emptySpaceSkipping = true;       // rays skip blocks the transfer function leaves clear
    bool jitter = true;                   // each pixel's samples offset by a fixed hash: no rings
    float background[4] = {0, 0, 0, 1};   // composited under the finished frame
  } renderer;
  struct SortLast {
    std::string mode = "binaryswap";      // normal | binaryswap | stencil | directsend | pipeline
    bool premultiplied = true;
    std::string order = "bsp";            // bsp | centroid
    std::string balance = "blocks";       // off | voxels | blocks: k-d cuts by voxel count or by work under the tf
    std::string compose = "cpu";          // cpu | gl
    Sparse sparse = Sparse::Rle;          // off | rect | rle: how ranks send mostly transparent images
    Compress compress = Compress::Auto;   // off | lz4 | auto: LZ4 on the pixel messages, also to the display
    std::string transport = "tcp";        // tcp | mpi: how the slaves reach each other (mpi: under mpirun)
    bool overlap = false;                 // frame N composites on a thread of its own while N+1 renders
  } sortLast;
  std::vector<ViewportConfig> viewports;  // at most one per type
  std::vector<std::string> plugins;       // shared libraries, resolved against the config's folder
  struct Performance {
    bool enabled = false;
    unsigned interval = 1;                // frames between CSV rows
    std::string output = "aura-perf-%s.csv";  // %s: the process role and rank
  } performance;

  std::string file;  // the file it was read from ("" for defaults)
  // Where each setting was written: "Tag.attribute" -> its line in `file`,
  // 0 for the command line (ApplyOverride); absent: the default.
  std::map<std::string, int> origins;

  const ViewportConfig* FindViewport(const std::string& type) const;  // null if absent
};

// Parses aura.cfg. Every error is a ConfigError naming the file, the line, the
// tag or attribute, the bad value and the allowed values; unknown tags and
// attributes are errors.
Config LoadConfig(const std::string& path);
Config ParseConfig(const std::string& text, const std::string& fileName);

// A <Display output> pattern (checked by the parser: one integer
// conversion) with the frame number filled in.
std::string FramePath(const std::string& pattern, std::uint64_t frame);

// Reads `path` (empty: DefaultConfigPath()) and applies the "Tag.attr=value"
// overrides of the command line in order, then $AURA_TOKEN, which when set
// (even empty) replaces Server.token: what every app does at start.
Config LoadConfig(const std::string& path, const std::vector<std::string>& overrides);

// The config a process reads when none is named: $AURA_CONFIG, else
// ./config/aura.cfg, else InstalledConfigPath().
std::string DefaultConfigPath();

// The aura.cfg installed with this libaura: share/aura/aura.cfg of its prefix
// (in the build tree: build/share/aura/aura.cfg, a copy of config/aura.cfg).
std::string InstalledConfigPath();

// That search in words, with the real installed path, for --help.
std::string DefaultConfigSearch();

// With Server tls="on": certificate, key and ca are readable PEM files and
// the key matches the certificate. ConfigError naming the setting and its
// line; LoadConfig(path, overrides) calls it.
void CheckTlsSettings(const Config& config);

// The rules between settings, checked before a process creates its GL
// context: Display mode="window" needs Renderer context="glfw", and the
// render target (width x height at 16 bytes per pixel, 8 for rgba16f) must
// fit kMaxRenderTargetBytes. ConfigError naming the setting and its line.
void CheckConfigRules(const Config& config);
// Mesa llvmpipe's largest texture (1 GiB): 8192x8192 rgba8 or rgba32f,
// 16384x8192 rgba16f. Larger targets fail inside GL as "incomplete".
inline constexpr std::uint64_t kMaxRenderTargetBytes = std::uint64_t(1) << 30;

// Settings that are valid but cannot take effect in this config, each a
// warning naming where it was written (file:line, or the command line),
// e.g. a <SortLast> when the slave chain has no sort_last or send_buffer.
// Empty when everything written is used.
std::vector<std::string> IneffectiveSettings(const Config& config);

// Applies "Tag.attribute=value" overrides (as given with --set on the command
// line), with the same validation as the file.
void ApplyOverride(Config& config, const std::string& assignment);

}  // namespace aura
