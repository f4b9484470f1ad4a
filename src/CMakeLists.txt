# libaura: the scene graph, file loaders, config, rendering and processors.
add_library(aura SHARED)
add_subdirectory(core)
add_subdirectory(processors)
add_subdirectory(displayserver)
target_include_directories(aura
  PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${PROJECT_SOURCE_DIR}/src ${AURA_GENERATED_DIR})
target_compile_features(aura PUBLIC cxx_std_20)
set_target_properties(aura PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}
  EXPORT_NAME aura
  # The build tree has the prefix's lib/ and share/aura/ layout, so libaura
  # finds its default aura.cfg the same way in both (InstalledConfig.cpp).
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR})
file(RELATIVE_PATH AURA_DATA_FROM_LIB ${CMAKE_INSTALL_FULL_LIBDIR} ${CMAKE_INSTALL_FULL_DATADIR}/aura)
set_source_files_properties(core/config/InstalledConfig.cpp PROPERTIES
  COMPILE_DEFINITIONS AURA_DATA_FROM_LIB="${AURA_DATA_FROM_LIB}")
foreach(cfg aura.cfg sortlast.cfg replica.cfg)
  configure_file(${PROJECT_SOURCE_DIR}/config/${cfg} ${PROJECT_BINARY_DIR}/${CMAKE_INSTALL_DATADIR}/aura/${cfg} COPYONLY)
endforeach()
target_link_libraries(aura
  # CLI11 is public: Application::Options() hands the app the CLI11 parser
  # (docs/architecture.md).
  PUBLIC glm::glm CLI11::CLI11
  PRIVATE aura_warnings PkgConfig::OSMESA PkgConfig::EGL PkgConfig::GLFW PkgConfig::TINYXML2 PkgConfig::LZ4
          PkgConfig::TURBOJPEG PNG::PNG ZLIB::ZLIB OpenSSL::SSL OpenSSL::Crypto Boost::headers Threads::Threads ${CMAKE_DL_LIBS})
# 1 where the MPI transport is built: the config rules reject
# transport="mpi" without it.
if(AURA_WITH_MPI)
  target_link_libraries(aura PRIVATE MPI::MPI_CXX)
  target_compile_definitions(aura PRIVATE AURA_WITH_MPI=1 OMPI_SKIP_MPICXX MPICH_SKIP_MPICXX)
else()
  target_compile_definitions(aura PRIVATE AURA_WITH_MPI=0)
endif()

# Aura::sdk, for processor plugins: libaura, and only the plugin's entry
# point (AURA_PLUGIN marks it) visible from the module.
add_library(aura_sdk INTERFACE)
target_link_libraries(aura_sdk INTERFACE aura)
target_compile_options(aura_sdk INTERFACE -fvisibility=hidden -fvisibility-inlines-hidden)
set_target_properties(aura_sdk PROPERTIES EXPORT_NAME sdk)

install(TARGETS aura aura_sdk EXPORT AuraTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} NAMELINK_COMPONENT Development)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/aura DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES ${PROJECT_SOURCE_DIR}/config/aura.cfg ${PROJECT_SOURCE_DIR}/config/sortlast.cfg
  ${PROJECT_SOURCE_DIR}/config/replica.cfg
  DESTINATION ${CMAKE_INSTALL_DATADIR}/aura)
