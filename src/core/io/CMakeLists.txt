# io/: files: the volume readers (MetaImage, NRRD, NIfTI, raw) behind
# LoadTexture, transfer-function files and PNG images.
# may include: base scene
target_sources(aura PRIVATE
  VolumeIO.cpp MetaImage.cpp Nrrd.cpp Nifti.cpp
  HeaderReader.cpp VoxelDecoding.cpp VolumeFile.cpp Inflater.cpp FieldText.cpp
  TransferFunctionIO.cpp Png.cpp)
