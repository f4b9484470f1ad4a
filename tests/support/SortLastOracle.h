// The scenes and checks of the sort-last oracles: n ranks through the
// display server must give the frames one process renders alone. Shared by
// the loopback oracles (tests/apps/SortLastOracleTest.cpp,
// StencilModeTest.cpp) and the cross-host ones (MultiHostTest.cpp), which
// differ only in how they start the ranks.
//
// Tolerances (volumes): rgba32f max 1e-4 (the frames travel as 16-bit PNGs,
// within 7.7e-6 each); rgba8 max 3/255 and mean 0.5/255 (each rank rounds
// its float render to 8 bits once, and every `over` rounds again). Stencil
// (opaque boxes, depth resolved in GL): byte for byte.
#pragma once

#include <string>
#include <vector>

#include "aura/Image.h"

namespace aura::test {

inline constexpr int kOracleFrames = 3;  // one per viewpoint

// A scene written into `dir`: its aura.cfg, whose Display output is
// dir/reference/frame_%04d.png, and the master's command as it follows
// aura-launch's "--" (program name bare).
struct OracleScene {
  std::string dir;
  std::string config;
  std::vector<std::string> app;
  std::string framebuffer;  // rgba8 or rgba32f
  bool exact = false;       // stencil: byte for byte; else the volume tolerances
  bool scan = false;        // a real scan, not the synthetic volume: its rgba8 bound allows rare outliers
  bool mpirun = false;      // the slaves under mpirun (aura-launch --mpirun), compositing over MPI
};

struct VolumeOracle {
  std::string mode;                // SortLast mode
  std::string framebuffer = "rgba8";
  std::string volume;              // "": the synthetic 24x20x16 uint16 volume, written into dir
  std::string tf = "grayscale";
  unsigned width = 96, height = 80, slices = 48;
  std::string method = "raycast";  // Renderer method
  bool premultiplied = true;       // SortLast premultiplied: off composites straight alpha
  std::string sparse = "off";      // SortLast sparse
  std::string compress = "off";    // SortLast compress
  std::string balance = "voxels";  // SortLast balance
  std::string transport = "tcp";   // SortLast transport; mpi: the slaves under mpirun
  bool lopsided = false;           // the synthetic volume 48x24x16, clear (0) but for x < 20
  bool overlap = false;            // SortLast overlap: compositing on its own thread
};

// The synthetic volume WriteVolumeScene writes into dir (vol.mhd), its path.
std::string WriteSyntheticVolume(const std::string& dir, bool lopsided);

// A volume seen from three viewpoints, the last one close to the volume on
// the diagonal through the centre, where the visibility order is hardest.
OracleScene WriteVolumeScene(const std::string& dir, const VolumeOracle& oracle);
// Eight opaque boxes that hide each other, SortLast mode="stencil", 96x80,
// from three oblique viewpoints.
OracleScene WriteStencilScene(const std::string& dir);

// Renders the scene in one process (aura-volume alone) into dir/reference;
// a fatal gtest failure if it fails.
void RenderReference(const OracleScene& scene);
// aura-launch -n `ranks` --display --out dir/`out`, with a --set for each of
// `sets`; a fatal failure if it fails.
void RenderOnRanks(const OracleScene& scene, int ranks, const std::string& out,
                   const std::vector<std::string>& sets = {});

Image OracleFrame(const std::string& folder, int frame);  // folder/frame_NNNN.png
bool SameImage(const Image& a, const Image& b);           // size, format and bytes
// Every frame in `folder` against `reference` (default dir/reference):
// byte for byte, or within the volume tolerances, with a reference that is
// not almost empty.
void ExpectMatchesReference(const OracleScene& scene, const std::string& folder, std::string reference = "");

}  // namespace aura::test
