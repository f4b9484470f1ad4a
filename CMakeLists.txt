cmake_minimum_required(VERSION 3.25)
project(Aura VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
include(GNUInstallDirs)

option(AURA_WERROR "Treat warnings in Aura's own code as errors" OFF)
option(AURA_BUILD_TESTS "Build the test suite" ON)
option(AURA_BUILD_BENCH "Build the benchmarks" ON)
option(AURA_SANITIZE "Build everything with ASan and UBSan (scripts/test.sh's second build)" OFF)

# Everything, tests and plugins included, so that a fault is caught wherever
# it happens; a UBSan finding stops the process like an ASan one.
if(AURA_SANITIZE)
  set(aura_sanitize -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_compile_options(${aura_sanitize})
  add_link_options(${aura_sanitize})
endif()

# Our warnings apply to our targets only (aura_warnings), not to dependencies.
add_library(aura_warnings INTERFACE)
target_compile_options(aura_warnings INTERFACE -Wall -Wextra -Wpedantic)
if(AURA_WERROR)
  target_compile_options(aura_warnings INTERFACE -Werror)
endif()

find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(EGL REQUIRED IMPORTED_TARGET egl)
pkg_check_modules(GLFW REQUIRED IMPORTED_TARGET glfw3)
pkg_check_modules(TINYXML2 REQUIRED IMPORTED_TARGET tinyxml2)
pkg_check_modules(LZ4 REQUIRED IMPORTED_TARGET liblz4)
pkg_check_modules(TURBOJPEG REQUIRED IMPORTED_TARGET libturbojpeg)
find_package(glm REQUIRED)
find_package(PNG REQUIRED)
find_package(ZLIB REQUIRED)
find_package(OpenSSL REQUIRED COMPONENTS Crypto SSL)
find_package(Boost 1.74 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
# The MPI transport for compositing (<SortLast transport="mpi">): on where
# MPI is found (Debian: libopenmpi-dev), off otherwise; the rest of Aura
# needs no MPI.
set(MPI_CXX_SKIP_MPICXX ON)  # the C API only
find_package(MPI COMPONENTS CXX QUIET)
option(AURA_WITH_MPI "Build the MPI transport for compositing (needs MPI, e.g. libopenmpi-dev)" ${MPI_CXX_FOUND})
if(AURA_WITH_MPI AND NOT MPI_CXX_FOUND)
  message(FATAL_ERROR "AURA_WITH_MPI is on but no MPI was found (apt-get install libopenmpi-dev openmpi-bin)")
endif()

# Headers made at build time (the embedded shaders), included as "core/...".
set(AURA_GENERATED_DIR ${PROJECT_BINARY_DIR}/generated)

add_subdirectory(src)
add_subdirectory(apps)
add_subdirectory(cmake)  # the installed package: AuraConfig.cmake, aura.pc

if(AURA_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(AURA_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()

# Every program of a sanitizer build carries its suppressions and options
# (tests/sanitize/SanitizerDefaults.cpp.in); the libraries do not, so the
# installed package stays the library alone.
if(AURA_SANITIZE)
  file(READ ${PROJECT_SOURCE_DIR}/tests/sanitize/lsan.supp AURA_LSAN_SUPPRESSIONS)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS tests/sanitize/lsan.supp)
  configure_file(tests/sanitize/SanitizerDefaults.cpp.in ${PROJECT_BINARY_DIR}/generated/SanitizerDefaults.cpp @ONLY)
  add_library(aura_sanitizer_defaults OBJECT ${PROJECT_BINARY_DIR}/generated/SanitizerDefaults.cpp)
  function(aura_link_sanitizer_defaults dir)
    get_property(targets DIRECTORY ${dir} PROPERTY BUILDSYSTEM_TARGETS)
    foreach(t ${targets})
      get_target_property(type ${t} TYPE)
      if(type STREQUAL "EXECUTABLE")
        target_link_libraries(${t} PRIVATE aura_sanitizer_defaults)
      endif()
    endforeach()
    get_property(subdirs DIRECTORY ${dir} PROPERTY SUBDIRECTORIES)
    foreach(d ${subdirs})
      aura_link_sanitizer_defaults(${d})
    endforeach()
  endfunction()
  aura_link_sanitizer_defaults(${PROJECT_SOURCE_DIR})
endif()
