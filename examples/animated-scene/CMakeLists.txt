# A volume and meshes animated in Step().
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=/where/aura/is/installed
#   cmake --build build
#   build/animated-scene --frames 24 --out frames
cmake_minimum_required(VERSION 3.25)
project(AnimatedScene LANGUAGES CXX)
find_package(Aura 0.1 REQUIRED)
add_executable(animated-scene main.cpp)
target_link_libraries(animated-scene PRIVATE Aura::aura)
