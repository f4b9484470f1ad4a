# sortlast/: the geometry of sort-last: the k-d brick decomposition, cropping
# a volume to a brick with ghost voxels, the visibility order of the bricks
# and the dealing of meshes to ranks (docs/sortlast.md).
# may include: base scene
target_sources(aura PRIVATE Decomposition.cpp VoxelWork.cpp VisibilityOrder.cpp BrickCrop.cpp MeshAssignment.cpp)
