# libaura: the scene graph, file loaders, config, rendering and processors.
add_library(aura SHARED)
add_subdirectory(core)
add_subdirectory(processors)
add_subdirectory(displayserver)
target_include_directories(aura
  PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  PRIVATE ${PROJECT_SOURCE_DIR}/src ${AURA_GENERATED_DIR})
target_compile_definitions(aura PRIVATE AURA_DEFAULT_CONFIG="${PROJECT_SOURCE_DIR}/config/aura.cfg")
target_link_libraries(aura
  # CLI11 is public: Application::Options() hands the app the CLI11 parser
  # (docs/architecture.md).
  PUBLIC glm::glm CLI11::CLI11
  PRIVATE aura_warnings PkgConfig::OSMESA PkgConfig::EGL PkgConfig::GLFW PkgConfig::TINYXML2
          PNG::PNG ZLIB::ZLIB Boost::headers Threads::Threads ${CMAKE_DL_LIBS})
