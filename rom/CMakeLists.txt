# panto::rom — the reduced models: POD of stored fields; exact, optimized (Ceres, variable
# projection) and bagged DMD; their artefacts on disk. Depends on core only: it reads
# snapshots.h5 and speaks the load-model vocabulary of panto/core/aero.h, never fullorder.
add_library(panto_rom
  src/pod.cc
  src/dmd.cc
  src/artefact.cc
  src/surrogate_fit.cc
  src/surrogate_file.cc
  src/surrogate_model.cc
  src/import.cc
  src/field_pod.cc
  src/slow_band.cc)
add_library(panto::rom ALIAS panto_rom)
set_target_properties(panto_rom PROPERTIES EXPORT_NAME rom OUTPUT_NAME panto_rom)
target_include_directories(panto_rom PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(panto_rom PUBLIC panto::core PRIVATE Ceres::ceres PkgConfig::FFTW3
                      $<BUILD_INTERFACE:panto_warnings>)
target_compile_definitions(panto_rom PRIVATE PANTO_VERSION="${PROJECT_VERSION}"
                           PANTO_SOURCE_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
install(TARGETS panto_rom EXPORT pantoTargets)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
