# The installed package: find_package(Aura) (AuraConfig.cmake, its version
# file, the exported targets Aura::aura and Aura::sdk) and pkg-config (aura.pc).
include(CMakePackageConfigHelpers)
set(config_dir ${CMAKE_INSTALL_LIBDIR}/cmake/Aura)

install(EXPORT AuraTargets NAMESPACE Aura:: DESTINATION ${config_dir})
configure_package_config_file(AuraConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/AuraConfig.cmake
  INSTALL_DESTINATION ${config_dir})
# 0.x: a minor version may break the API, so only the same minor matches.
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/AuraConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/AuraConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/AuraConfigVersion.cmake
  DESTINATION ${config_dir})

# Paths relative to the .pc file's folder, so the file moves with the prefix.
set(pc_dir ${CMAKE_INSTALL_FULL_LIBDIR}/pkgconfig)
file(RELATIVE_PATH PC_PREFIX ${pc_dir} ${CMAKE_INSTALL_PREFIX})
file(RELATIVE_PATH PC_INCLUDEDIR ${CMAKE_INSTALL_PREFIX} ${CMAKE_INSTALL_FULL_INCLUDEDIR})
file(RELATIVE_PATH PC_LIBDIR ${CMAKE_INSTALL_PREFIX} ${CMAKE_INSTALL_FULL_LIBDIR})
configure_file(aura.pc.in ${CMAKE_CURRENT_BINARY_DIR}/aura.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/aura.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
