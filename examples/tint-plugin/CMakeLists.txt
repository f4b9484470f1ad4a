# A processor plugin built against an installed Aura: the "tint" processor,
# loaded by any Aura app through <Plugin path="..."/> in aura.cfg.
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=/where/aura/is/installed
#   cmake --build build
#   aura-volume --config tint.cfg ...   (tint.cfg names build/libaura_tint.so)
cmake_minimum_required(VERSION 3.25)
project(TintPlugin LANGUAGES CXX)
find_package(Aura 0.1 REQUIRED)
add_library(aura_tint MODULE TintProcessor.cpp)
target_link_libraries(aura_tint PRIVATE Aura::sdk)
