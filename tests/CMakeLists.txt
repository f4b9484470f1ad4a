include(GoogleTest)

# Data prepared by scripts/setup.sh (Debian's scans); tests that need it skip
# with a message when it is missing.
set(AURA_TEST_DATA_DIR "${PROJECT_SOURCE_DIR}/data")

function(aura_add_test file)
  get_filename_component(name ${file} NAME_WE)
  add_executable(${name} ${file} support/TestSupport.cpp)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE aura aura_warnings GTest::gtest_main
                        PkgConfig::OSMESA PkgConfig::EGL PkgConfig::TINYXML2 ZLIB::ZLIB PNG::PNG Boost::headers Threads::Threads)
  target_compile_definitions(${name} PRIVATE
    AURA_TEST_DATA_DIR="${AURA_TEST_DATA_DIR}"
    AURA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    AURA_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endfunction()

aura_add_test(core/SceneGraphTest.cpp)
aura_add_test(core/TextureTest.cpp)
aura_add_test(core/ImageTest.cpp)
aura_add_test(core/TransferFunctionTest.cpp)
aura_add_test(core/VolumeIOTest.cpp)
aura_add_test(core/ConfigTest.cpp)
aura_add_test(core/ProcessorRegistryTest.cpp)
aura_add_test(core/VolumeSlicerTest.cpp)
aura_add_test(core/RenderContextTest.cpp)
aura_add_test(processors/OpenGLProcessorTest.cpp)
aura_add_test(processors/PresentProcessorTest.cpp)
aura_add_test(core/SceneCodecTest.cpp)
aura_add_test(core/PluginTest.cpp)
target_compile_definitions(PluginTest PRIVATE
  AURA_TINT_PLUGIN="$<TARGET_FILE:aura_tint>" AURA_TINT_WRONG_API_PLUGIN="$<TARGET_FILE:aura_tint_wrong_api>"
  AURA_LIBRARY="$<TARGET_FILE:aura>")
add_dependencies(PluginTest aura_tint aura_tint_wrong_api)
aura_add_test(core/net/MessageCodecTest.cpp)
aura_add_test(core/net/ConnectionTest.cpp)
aura_add_test(core/ars/ArsTest.cpp)
add_dependencies(ArsTest aura-ars)
aura_add_test(core/launch/LauncherTest.cpp)
aura_add_test(apps/AuraLaunchTest.cpp)
add_dependencies(AuraLaunchTest aura-launch)
aura_add_test(apps/ClusterTest.cpp)
add_dependencies(ClusterTest aura-launch aura-ars aura-slave aura-volume aura-display)
aura_add_test(core/sortlast/DecompositionTest.cpp)
aura_add_test(core/sortlast/VisibilityOrderTest.cpp)
aura_add_test(core/sortlast/BrickRenderOracleTest.cpp)
aura_add_test(core/compositing/CommonTest.cpp)
aura_add_test(core/compositing/StrategyOracleTest.cpp)
aura_add_test(core/compositing/BinarySwapTest.cpp)
aura_add_test(displayserver/FrameAssemblyTest.cpp)
aura_add_test(displayserver/DisplayServerTest.cpp)
add_dependencies(DisplayServerTest aura-display)
aura_add_test(apps/AuraVolumeTest.cpp)
add_dependencies(AuraVolumeTest aura-volume)
