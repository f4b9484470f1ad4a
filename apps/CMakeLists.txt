add_executable(aura-volume aura-volume.cpp)
target_link_libraries(aura-volume PRIVATE aura aura_warnings CLI11::CLI11)
