# panto::core — shared primitives: errors, case-file keys, statistics, spectra, I/O, CVODE,
# threads, and the vocabulary every model shares (inflow, roof motion, aerodynamic forces, the
# load-model interfaces and their registry).

file(GLOB_RECURSE panto_data_files CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/data/*.yaml")
set(embedded_cc "${CMAKE_CURRENT_BINARY_DIR}/embedded_data.cc")
add_custom_command(
  OUTPUT "${embedded_cc}"
  COMMAND ${CMAKE_COMMAND} -DDATA_DIR=${PROJECT_SOURCE_DIR}/data -DOUTPUT=${embedded_cc}
          -P ${PROJECT_SOURCE_DIR}/cmake/embed_data.cmake
  DEPENDS ${panto_data_files} ${PROJECT_SOURCE_DIR}/cmake/embed_data.cmake
  COMMENT "Embedding data/*.yaml")

add_library(panto_core
  src/error.cc
  src/aero.cc
  src/load_models.cc
  src/threads.cc
  src/keys.cc
  src/case_file.cc
  src/io.cc
  src/statistics.cc
  src/spectrum.cc
  src/interpolation.cc
  src/cvode.cc
  src/progress.cc
  src/snapshots.cc
  src/plot.cc
  "${embedded_cc}")
add_library(panto::core ALIAS panto_core)
set_target_properties(panto_core PROPERTIES EXPORT_NAME core OUTPUT_NAME panto_core)
target_include_directories(panto_core
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE src)
target_link_libraries(panto_core
  PUBLIC Eigen3::Eigen yaml-cpp nlohmann_json::nlohmann_json
  PRIVATE $<BUILD_INTERFACE:panto_warnings> hdf5::hdf5_cpp hdf5::hdf5 PkgConfig::FFTW3
          SUNDIALS::cvode SUNDIALS::nvecserial SUNDIALS::sunmatrixdense
          SUNDIALS::sunlinsoldense SUNDIALS::sunnonlinsolfixedpoint)
find_package(Threads REQUIRED)
target_link_libraries(panto_core PRIVATE Threads::Threads)
install(TARGETS panto_core EXPORT pantoTargets)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
