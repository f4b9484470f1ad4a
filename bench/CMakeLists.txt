# Google Benchmark programs; bench/README.md says how to run them.
add_executable(aura-bench-render RenderBenchmark.cpp)
target_link_libraries(aura-bench-render PRIVATE aura aura_warnings benchmark::benchmark)
target_include_directories(aura-bench-render PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_compile_definitions(aura-bench-render PRIVATE AURA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
