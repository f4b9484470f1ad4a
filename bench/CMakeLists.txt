# Google Benchmark programs; bench/README.md says how to run them.
add_executable(aura-bench-render RenderBenchmark.cpp)
target_link_libraries(aura-bench-render PRIVATE aura aura_warnings benchmark::benchmark)
target_include_directories(aura-bench-render PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_compile_definitions(aura-bench-render PRIVATE AURA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(aura-bench-perf PerformanceBenchmark.cpp)
target_link_libraries(aura-bench-perf PRIVATE aura aura_warnings benchmark::benchmark)
target_include_directories(aura-bench-perf PRIVATE ${PROJECT_SOURCE_DIR}/src)

add_executable(aura-bench-compositing CompositingBenchmark.cpp)
target_link_libraries(aura-bench-compositing PRIVATE aura aura_warnings benchmark::benchmark)
target_include_directories(aura-bench-compositing PRIVATE ${PROJECT_SOURCE_DIR}/src)

add_executable(aura-bench-codec CodecBenchmark.cpp)
target_link_libraries(aura-bench-codec PRIVATE aura aura_warnings benchmark::benchmark)
target_include_directories(aura-bench-codec PRIVATE ${PROJECT_SOURCE_DIR}/src)

add_executable(aura-bench-netcomposite NetCompositing.cpp)
target_link_libraries(aura-bench-netcomposite PRIVATE aura aura_warnings CLI11::CLI11)
target_include_directories(aura-bench-netcomposite PRIVATE ${PROJECT_SOURCE_DIR}/src)

# IceT against Aura's compositing (bench/icet): built only where IceT and MPI
# are installed (bench/setup-paraview.sh: ParaView's copy of IceT); nothing
# else depends on it.
find_package(MPI COMPONENTS CXX QUIET)
find_path(ICET_INCLUDE_DIR IceT.h PATH_SUFFIXES paraview-5.11/vtkicet/src/include)
find_library(ICET_CORE_LIBRARY NAMES IceTCore vtkIceTCore-pv5.11)
find_library(ICET_MPI_LIBRARY NAMES IceTMPI vtkIceTMPI-pv5.11)
if(AURA_WITH_MPI AND MPI_CXX_FOUND AND ICET_INCLUDE_DIR AND ICET_CORE_LIBRARY AND ICET_MPI_LIBRARY)
  add_executable(aura-bench-icet icet/IceTCompositing.cpp)
  target_link_libraries(aura-bench-icet PRIVATE aura aura_warnings ${ICET_MPI_LIBRARY} ${ICET_CORE_LIBRARY} MPI::MPI_CXX)
  target_include_directories(aura-bench-icet SYSTEM PRIVATE ${ICET_INCLUDE_DIR})
  target_include_directories(aura-bench-icet PRIVATE ${PROJECT_SOURCE_DIR}/src)
  # The C API only: no MPI C++ bindings.
  target_compile_definitions(aura-bench-icet PRIVATE OMPI_SKIP_MPICXX MPICH_SKIP_MPICXX)
else()
  message(STATUS "aura-bench-icet not built: needs IceT and MPI (bench/setup-paraview.sh) and AURA_WITH_MPI")
endif()
