# io/: files: the volume readers (MetaImage, NRRD, NIfTI, DICOM through
# GDCM, raw) behind LoadTexture, transfer-function files, PNG images and
# screenshots.
# may include: base scene
target_sources(aura PRIVATE
  VolumeIO.cpp MetaImage.cpp Nrrd.cpp Nifti.cpp
  HeaderReader.cpp VoxelDecoding.cpp VolumeFile.cpp Inflater.cpp FieldText.cpp
  DicomSlice.cpp DicomSeries.cpp TransferFunctionIO.cpp ParaViewPreset.cpp ColorSpaces.cpp Png.cpp Screenshot.cpp)
# GDCM stays private to libaura: no GDCM type is in a public header.
find_package(GDCM REQUIRED)
target_link_libraries(aura PRIVATE gdcmMSFF)
# nlohmann/json (header-only) parses ParaView's presets.
find_package(nlohmann_json 3 REQUIRED)
target_link_libraries(aura PRIVATE nlohmann_json::nlohmann_json)
