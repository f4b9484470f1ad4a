# The README's example: a CT head with the ct-bone transfer function.
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=/where/aura/is/installed
#   cmake --build build
#   build/head-viewer --frames 36 --out frames   (run where data/ct-head.mhd is)
cmake_minimum_required(VERSION 3.25)
project(HeadViewer LANGUAGES CXX)
find_package(Aura 0.1 REQUIRED)
add_executable(head-viewer main.cpp)
target_link_libraries(head-viewer PRIVATE Aura::aura)
