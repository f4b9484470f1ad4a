# libFuzzer targets (clang, with ASan and UBSan), a build of their own:
# scripts/fuzz.sh configures and runs them. Each target compiles the few
# sources it needs, so this build takes a minute, not the library's twenty.
cmake_minimum_required(VERSION 3.25)
project(AuraFuzz CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "tests/fuzz needs clang (libFuzzer): CXX=clang++-14")
endif()
find_package(OpenSSL REQUIRED COMPONENTS Crypto SSL)
set(root ${CMAKE_CURRENT_SOURCE_DIR}/../..)
set(sanitize -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
add_compile_options(-g -O1 ${sanitize})
add_link_options(${sanitize})
include_directories(${root}/include ${root}/src)

# The layers the targets use, each its real sources (GL-free: the targets
# never make a context).
file(GLOB base_src ${root}/src/core/base/*.cpp)
list(FILTER base_src EXCLUDE REGEX "Allocator")
add_library(fuzz_base STATIC ${base_src})
find_package(PkgConfig REQUIRED)
pkg_check_modules(LZ4 REQUIRED IMPORTED_TARGET liblz4)
pkg_check_modules(TINYXML2 REQUIRED IMPORTED_TARGET tinyxml2)
target_link_libraries(fuzz_base PUBLIC PkgConfig::LZ4)

# The wire: framing, the message table, the payloads and the hello.
add_library(fuzz_net STATIC ${root}/src/core/net/Framing.cpp ${root}/src/core/net/MessageTable.cpp
  ${root}/src/core/net/MessageBodies.cpp ${root}/src/core/net/Hello.cpp)
target_link_libraries(fuzz_net PUBLIC fuzz_base OpenSSL::Crypto)

# The scene graph and the scene codec.
file(GLOB scene_src ${root}/src/core/scene/*.cpp)
add_library(fuzz_scene STATIC ${scene_src} ${root}/src/core/cluster/SceneRecords.cpp
  ${root}/src/core/cluster/SceneEncoder.cpp ${root}/src/core/cluster/SceneReplica.cpp)
target_link_libraries(fuzz_scene PUBLIC fuzz_base)

# The volume readers (DICOM through GDCM, which LoadTexture reaches for folders).
find_package(GDCM REQUIRED)
add_library(fuzz_io STATIC ${root}/src/core/io/VolumeIO.cpp ${root}/src/core/io/MetaImage.cpp
  ${root}/src/core/io/Nrrd.cpp ${root}/src/core/io/Nifti.cpp ${root}/src/core/io/HeaderReader.cpp
  ${root}/src/core/io/VoxelDecoding.cpp ${root}/src/core/io/VolumeFile.cpp ${root}/src/core/io/Inflater.cpp
  ${root}/src/core/io/FieldText.cpp ${root}/src/core/io/DicomSlice.cpp ${root}/src/core/io/DicomSeries.cpp)
target_link_libraries(fuzz_io PUBLIC fuzz_scene gdcmMSFF z)

# Compositing without its GL, TCP and MPI parts (the config built as without MPI), the perf timers it reports to,
# the config that names its strategies (and checks its TLS files), and the PNG file's alpha bytes.
file(GLOB compositing_src ${root}/src/core/compositing/*.cpp)
list(FILTER compositing_src EXCLUDE REGEX "/(Gl|Tcp|Mpi)[A-Za-z]*\\.cpp$")
file(GLOB config_src ${root}/src/core/config/*.cpp)
add_library(fuzz_compositing STATIC ${compositing_src} ${config_src} ${root}/src/core/perf/PerformanceMonitor.cpp
  ${root}/src/core/io/Png.cpp ${root}/src/core/net/TlsContext.cpp)
target_compile_definitions(fuzz_compositing PRIVATE AURA_DATA_FROM_LIB="../share/aura" AURA_WITH_MPI=0)
find_package(PNG REQUIRED)
target_link_libraries(fuzz_compositing PUBLIC fuzz_net OpenSSL::SSL PkgConfig::TINYXML2 PNG::PNG ${CMAKE_DL_LIBS})

# The display server's frame assembly, the packets it reads, and what its
# depth compositors' file links (the GL one's canvas).
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
add_library(fuzz_display STATIC ${root}/src/displayserver/FrameAssembly.cpp
  ${root}/src/displayserver/StencilCompositor.cpp ${root}/src/core/cluster/FramePackets.cpp
  ${root}/src/core/gl/PixelCanvas.cpp ${root}/src/core/gl/GLStateGuard.cpp ${root}/src/core/gl/GL.cpp
  ${root}/src/core/gl/GLRenderTarget.cpp ${root}/src/core/gl/RenderContext.cpp)
target_link_libraries(fuzz_display PUBLIC fuzz_compositing PkgConfig::OSMESA)

# One target per file NameFuzz.cpp, its seeds in corpus/NameFuzz/.
foreach(t DecoderFuzz PayloadFuzz HelloFuzz)
  add_executable(${t} ${t}.cpp)
  target_link_libraries(${t} PRIVATE fuzz_net)
endforeach()
add_executable(SceneCodecFuzz SceneCodecFuzz.cpp)
target_link_libraries(SceneCodecFuzz PRIVATE fuzz_scene)
add_executable(VolumeFuzz VolumeFuzz.cpp)
target_link_libraries(VolumeFuzz PRIVATE fuzz_io)
add_executable(ConfigFuzz ConfigFuzz.cpp)
target_link_libraries(ConfigFuzz PRIVATE fuzz_compositing)
add_executable(SparseFuzz SparseFuzz.cpp)
target_link_libraries(SparseFuzz PRIVATE fuzz_compositing)
add_executable(FrameAssemblyFuzz FrameAssemblyFuzz.cpp)
target_link_libraries(FrameAssemblyFuzz PRIVATE fuzz_display)
