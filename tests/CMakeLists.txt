include(GoogleTest)

add_subdirectory(api)

# Data prepared by scripts/setup.sh (Debian's scans); tests that need it skip
# with a message when it is missing.
set(AURA_TEST_DATA_DIR "${PROJECT_SOURCE_DIR}/data")

# What every test links, support/TestSupport.cpp and SceneEquality.cpp
# compiled once rather than into each test (CI builds the suite twice,
# plain and with sanitizers).
add_library(aura_test_support STATIC support/TestSupport.cpp support/SceneEquality.cpp)
target_include_directories(aura_test_support PUBLIC ${PROJECT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(aura_test_support PUBLIC aura aura_warnings GTest::gtest_main
                      PkgConfig::OSMESA PkgConfig::EGL PkgConfig::TINYXML2 PkgConfig::TURBOJPEG ZLIB::ZLIB PNG::PNG Boost::headers Threads::Threads)
target_compile_definitions(aura_test_support PUBLIC
  AURA_TEST_DATA_DIR="${AURA_TEST_DATA_DIR}"
  AURA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  AURA_BINARY_DIR="${PROJECT_BINARY_DIR}"
  AURA_WITH_MPI=$<BOOL:${AURA_WITH_MPI}>)

# GCC 12 with ASan at -O1 warns -Wmaybe-uninitialized inside libstdc++'s
# <regex> (ClusterTest): the instrumentation misleads its flow analysis. The
# plain build keeps the warning.
if(AURA_SANITIZE AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(aura_test_support PUBLIC -Wno-maybe-uninitialized)
endif()

function(aura_add_test file)
  get_filename_component(name ${file} NAME_WE)
  add_executable(${name} ${file})
  target_link_libraries(${name} PRIVATE aura_test_support)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endfunction()

# The include rules of docs/architecture.md (CI runs CTest, so it fails when
# one breaks), and a check that the script does catch each kind of break.
add_test(NAME CheckLayers COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check-layers.sh)
add_test(NAME CheckLayersCatchesBrokenRules
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scripts/CheckLayersTest.sh ${PROJECT_SOURCE_DIR})

# bench/soak.py's verdicts (flat, every frame whole) on made-up samples and frames.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME SoakVerdict COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/scripts/SoakVerdictTest.py)
endif()

aura_add_test(core/base/EndpointTest.cpp)
aura_add_test(core/base/BackgroundJobTest.cpp)
aura_add_test(core/scene/SceneGraphTest.cpp)
aura_add_test(core/scene/TextureTest.cpp)
aura_add_test(core/io/ImageTest.cpp)
aura_add_test(core/scene/TransferFunctionTest.cpp)
aura_add_test(core/scene/SamplingTest.cpp)
aura_add_test(core/scene/ReactorTest.cpp)
aura_add_test(core/io/VolumeIOTest.cpp)
aura_add_test(core/io/HeaderReaderTest.cpp)
aura_add_test(core/io/VolumeFileRulesTest.cpp)
aura_add_test(core/io/VolumeOrientationTest.cpp)
aura_add_test(core/io/DicomTest.cpp)
aura_add_test(core/io/ParaViewPresetTest.cpp)
aura_add_test(core/config/ConfigTest.cpp)
aura_add_test(core/config/ConfigRulesTest.cpp)
aura_add_test(core/runtime/ProcessorRegistryTest.cpp)
aura_add_test(core/perf/PerformanceMonitorTest.cpp)
aura_add_test(core/perf/RecentSamplesTest.cpp)
add_dependencies(PerformanceMonitorTest aura-volume)
aura_add_test(core/gl/VolumeSlicerTest.cpp)
aura_add_test(core/gl/RenderContextTest.cpp)
aura_add_test(core/gl/GLStateGuardTest.cpp)
aura_add_test(core/gl/GpuCacheTest.cpp)
aura_add_test(core/gl/SceneItemsTest.cpp)
aura_add_test(core/gl/ShaderProgramTest.cpp)
aura_add_test(core/gl/ViewTest.cpp)
aura_add_test(core/gl/PreIntegrationTest.cpp)
aura_add_test(core/gl/BlockGridTest.cpp)
aura_add_test(core/gl/LetterboxTest.cpp)
aura_add_test(core/gl/VolumeRenderTest.cpp)
aura_add_test(core/gl/shaders/EmbeddedShadersTest.cpp)
target_include_directories(EmbeddedShadersTest PRIVATE ${AURA_GENERATED_DIR})
aura_add_test(processors/OpenGLProcessorTest.cpp)
aura_add_test(processors/OpenGLProcessorProfileTest.cpp)
aura_add_test(processors/PresentProcessorTest.cpp)
aura_add_test(processors/ReceiveProcessorTest.cpp)
aura_add_test(processors/ForwardProcessorTest.cpp)
aura_add_test(processors/TransmitProcessorTest.cpp)
aura_add_test(processors/SortLastProcessorTest.cpp)
aura_add_test(processors/SendBufferProcessorTest.cpp)
aura_add_test(core/cluster/SceneCodecTest.cpp)
aura_add_test(core/cluster/SceneCodecFieldsTest.cpp)
aura_add_test(core/cluster/SceneEqualityTest.cpp)
aura_add_test(core/cluster/SceneReplicaHostileTest.cpp)
aura_add_test(core/cluster/FramePacketsTest.cpp)
# The example plugin (examples/tint-plugin, also built out of tree by
# InstallTest), and the same claiming another processor API version.
add_library(aura_tint MODULE ${PROJECT_SOURCE_DIR}/examples/tint-plugin/TintProcessor.cpp)
add_library(aura_tint_wrong_api MODULE ${PROJECT_SOURCE_DIR}/examples/tint-plugin/TintProcessor.cpp)
foreach(plugin aura_tint aura_tint_wrong_api)
  target_link_libraries(${plugin} PRIVATE aura_sdk aura_warnings)
endforeach()
target_compile_definitions(aura_tint_wrong_api PRIVATE AURA_PLUGIN_BUILT_FOR_API=999)
aura_add_test(core/runtime/PluginTest.cpp)
target_compile_definitions(PluginTest PRIVATE
  AURA_TINT_PLUGIN="$<TARGET_FILE:aura_tint>" AURA_TINT_WRONG_API_PLUGIN="$<TARGET_FILE:aura_tint_wrong_api>"
  AURA_LIBRARY="$<TARGET_FILE:aura>")
add_dependencies(PluginTest aura_tint aura_tint_wrong_api)
aura_add_test(core/net/MessageCodecTest.cpp)
aura_add_test(core/net/ConnectionTest.cpp)
aura_add_test(core/net/ServerTest.cpp)
aura_add_test(core/net/HeartbeatTest.cpp)
aura_add_test(core/net/ListenerTest.cpp)
aura_add_test(core/net/TlsTest.cpp)
aura_add_test(core/cluster/AdvertiseTest.cpp)
aura_add_test(core/cluster/ArsTest.cpp)
add_dependencies(ArsTest aura-ars)
foreach(test HostFileTest ProcessSpecTest LaunchPlanTest SupervisorTest LauncherTest ArsHostTest)
  aura_add_test(apps/launch/${test}.cpp)
  target_link_libraries(${test} PRIVATE aura_launch)
endforeach()
aura_add_test(apps/AuraLaunchTest.cpp)
target_link_libraries(AuraLaunchTest PRIVATE aura_launch)
add_dependencies(AuraLaunchTest aura-launch)
aura_add_test(apps/ClusterTest.cpp)
add_dependencies(ClusterTest aura-launch aura-ars aura-slave aura-volume aura-display)
aura_add_test(apps/SortLastOracleTest.cpp)
target_sources(SortLastOracleTest PRIVATE support/SortLastOracle.cpp)
add_dependencies(SortLastOracleTest aura-launch aura-ars aura-slave aura-volume aura-display)
aura_add_test(apps/TlsSessionTest.cpp)
target_sources(TlsSessionTest PRIVATE support/SortLastOracle.cpp)
add_dependencies(TlsSessionTest aura-launch aura-ars aura-slave aura-volume aura-display)
aura_add_test(apps/StencilModeTest.cpp)
target_sources(StencilModeTest PRIVATE support/SortLastOracle.cpp)
add_dependencies(StencilModeTest aura-launch aura-ars aura-slave aura-volume aura-display)
# Across emulated hosts (scripts/netns-cluster.sh); skipped without root.
aura_add_test(apps/MultiHostTest.cpp)
target_sources(MultiHostTest PRIVATE support/SortLastOracle.cpp support/NetnsCluster.cpp)
add_dependencies(MultiHostTest aura-launch aura-ars aura-slave aura-volume aura-display)
aura_add_test(core/sortlast/DecompositionTest.cpp)
aura_add_test(core/sortlast/BalancedDecompositionTest.cpp)
aura_add_test(core/sortlast/VisibilityOrderTest.cpp)
aura_add_test(core/sortlast/BrickRenderOracleTest.cpp)
aura_add_test(core/sortlast/MeshAssignmentTest.cpp)
aura_add_test(core/compositing/OverKernelsTest.cpp)
aura_add_test(core/compositing/RegionTest.cpp)
aura_add_test(core/compositing/TileTest.cpp)
aura_add_test(core/compositing/SentRegionTest.cpp)
aura_add_test(core/compositing/LinkModelTest.cpp)
aura_add_test(core/compositing/CompressAutoTest.cpp)
aura_add_test(core/compositing/CompositorTest.cpp)
aura_add_test(core/compositing/SparseCodecTest.cpp)
aura_add_test(core/compositing/StrategyTableTest.cpp)
aura_add_test(core/compositing/StrategyOracleTest.cpp)
# Two real MPI processes: mpirun starts them, each runs every test.
if(AURA_WITH_MPI)
  add_executable(MpiCommunicatorTest core/compositing/MpiCommunicatorTest.cpp)
  target_include_directories(MpiCommunicatorTest PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(MpiCommunicatorTest PRIVATE aura aura_warnings GTest::gtest MPI::MPI_CXX)
  target_compile_definitions(MpiCommunicatorTest PRIVATE OMPI_SKIP_MPICXX MPICH_SKIP_MPICXX)
  add_test(NAME MpiCommunicatorTest COMMAND ${MPIEXEC_EXECUTABLE} -np 2 --oversubscribe $<TARGET_FILE:MpiCommunicatorTest>)
  # Root (CI's containers) needs Open MPI's consent; no effect otherwise.
  set_tests_properties(MpiCommunicatorTest PROPERTIES TIMEOUT 60
    ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
endif()
aura_add_test(core/compositing/SwapPlanTest.cpp)
aura_add_test(core/compositing/BinarySwapTest.cpp)
aura_add_test(core/compositing/GlCompositorTest.cpp)
aura_add_test(displayserver/FrameAssemblyTest.cpp)
aura_add_test(displayserver/StencilCompositorTest.cpp)
aura_add_test(displayserver/BrowserViewerTest.cpp)
aura_add_test(displayserver/JpegFrameTest.cpp)
aura_add_test(displayserver/TickerTest.cpp)
aura_add_test(displayserver/LatencyLogTest.cpp)
aura_add_test(displayserver/DisplayServerTest.cpp)
add_dependencies(DisplayServerTest aura-display)
# Under Xvfb; its WM_DELETE_WINDOW goes through libX11.
pkg_check_modules(X11 REQUIRED IMPORTED_TARGET x11)
aura_add_test(displayserver/WindowViewerTest.cpp)
target_link_libraries(WindowViewerTest PRIVATE PkgConfig::X11)
add_dependencies(WindowViewerTest aura-launch aura-ars aura-slave aura-volume aura-display)
aura_add_test(displayserver/WindowSessionTest.cpp)
target_link_libraries(WindowSessionTest PRIVATE PkgConfig::X11)
add_dependencies(WindowSessionTest aura-launch aura-ars aura-slave aura-volume aura-display)
aura_add_test(apps/AuraVolumeTest.cpp)
add_dependencies(AuraVolumeTest aura-volume)
aura_add_test(apps/CommandLineTest.cpp)
add_dependencies(CommandLineTest aura-volume aura-ars aura-slave aura-display aura-launch)

# Installs into a temporary prefix and builds and runs examples/ against it
# (tests/install/install-test.sh).
add_test(NAME InstallTest COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/install-test.sh
         ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/install-test)
set_tests_properties(InstallTest PROPERTIES TIMEOUT 300)
# A sanitizer build's libaura needs programs built the same way: clang links
# the sanitizer runtime into programs, not into shared libraries.
if(AURA_SANITIZE)
  string(JOIN " " flags ${aura_sanitize})
  set_property(TEST InstallTest APPEND PROPERTY ENVIRONMENT "CXX=${CMAKE_CXX_COMPILER}" "CXXFLAGS=${flags}"
                                                            "LDFLAGS=${flags}")
endif()

# The browser viewer in Debian's headless chromium, driven by puppeteer-core
# (tests/browser: scripts/setup.sh installs its pinned node modules).
find_program(AURA_NODE node REQUIRED)
add_test(NAME BrowserViewer
         COMMAND ${AURA_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/browser/viewer.test.mjs ${PROJECT_BINARY_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/browser-viewer)
set_tests_properties(BrowserViewer PROPERTIES TIMEOUT 120)
