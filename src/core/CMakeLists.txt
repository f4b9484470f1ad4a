# The core of libaura, one folder per layer. Each folder's CMakeLists.txt
# says what it holds and, in its "may include:" line, which layers its files
# may include; scripts/check-layers.sh enforces those lines
# (docs/architecture.md has the picture).
foreach(layer base scene io config perf net gl sortlast compositing cluster runtime)
  add_subdirectory(${layer})
endforeach()
