add_executable(aura-volume aura-volume.cpp)
target_link_libraries(aura-volume PRIVATE aura aura_warnings CLI11::CLI11)

add_executable(aura-ars aura-ars.cpp)
target_link_libraries(aura-ars PRIVATE aura aura_warnings CLI11::CLI11 Boost::headers)
target_include_directories(aura-ars PRIVATE ${PROJECT_SOURCE_DIR}/src)

# The launcher's logic is aura-launch's alone, so it is not part of libaura;
# the tests in tests/apps/launch link it too. One job per file: host files,
# process specs and their (ssh) command lines, the session plan, child
# process supervision, the --ars-host check, and the launch sequence that
# uses them all.
add_library(aura_launch STATIC
  launch/HostFile.cpp
  launch/ProcessSpec.cpp
  launch/LaunchPlan.cpp
  launch/Supervisor.cpp
  launch/ArsHost.cpp
  launch/Launcher.cpp)
target_include_directories(aura_launch PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(aura_launch PUBLIC aura PRIVATE aura_warnings)

add_executable(aura-launch aura-launch.cpp)
target_link_libraries(aura-launch PRIVATE aura_launch aura aura_warnings CLI11::CLI11)
target_include_directories(aura-launch PRIVATE ${PROJECT_SOURCE_DIR}/src)

add_executable(aura-slave aura-slave.cpp)
target_link_libraries(aura-slave PRIVATE aura aura_warnings CLI11::CLI11 Boost::headers)
target_include_directories(aura-slave PRIVATE ${PROJECT_SOURCE_DIR}/src)

add_executable(aura-display aura-display.cpp)
target_link_libraries(aura-display PRIVATE aura aura_warnings CLI11::CLI11 Boost::headers)
target_include_directories(aura-display PRIVATE ${PROJECT_SOURCE_DIR}/src)

# Installed next to libaura: RUNPATH relative to the program ($ORIGIN), so
# the prefix can move; no build-tree path stays in the installed files.
file(RELATIVE_PATH lib_from_bin ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_LIBDIR})
set(apps aura-volume aura-ars aura-launch aura-slave aura-display)
set_target_properties(${apps} PROPERTIES INSTALL_RPATH "$ORIGIN/${lib_from_bin}")
install(TARGETS ${apps} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
