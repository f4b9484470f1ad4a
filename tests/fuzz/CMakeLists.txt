# libFuzzer targets (clang, with ASan and UBSan), a build of their own:
# scripts/fuzz.sh configures and runs them. Each target compiles the few
# sources it needs, so this build takes a minute, not the library's twenty.
cmake_minimum_required(VERSION 3.25)
project(AuraFuzz CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "tests/fuzz needs clang (libFuzzer): CXX=clang++-14")
endif()
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
set(root ${CMAKE_CURRENT_SOURCE_DIR}/../..)
set(sanitize -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
add_compile_options(-g -O1 ${sanitize})
add_link_options(${sanitize})
include_directories(${root}/include ${root}/src)

# The wire: framing, the message table, the payloads and the hello.
add_library(fuzz_net STATIC ${root}/src/core/net/Framing.cpp ${root}/src/core/net/MessageTable.cpp
  ${root}/src/core/net/MessageBodies.cpp ${root}/src/core/net/Hello.cpp ${root}/src/core/base/Endpoint.cpp)
target_link_libraries(fuzz_net PUBLIC OpenSSL::Crypto)

# One target per file NameFuzz.cpp, its seeds in corpus/NameFuzz/.
foreach(t DecoderFuzz PayloadFuzz HelloFuzz)
  add_executable(${t} ${t}.cpp)
  target_link_libraries(${t} PRIVATE fuzz_net)
endforeach()
