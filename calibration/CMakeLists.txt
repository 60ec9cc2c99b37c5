# panto::calibration — model parameters from measured statistics: the calibration file, the
# objective (passages of the cases on a thread pool), NLopt's global stage, Ceres' least-squares
# finish and covariance, and the calibration directory. Above the cases (DESIGN.md: apps ->
# calibration -> cases).
add_library(panto_calibration
  src/calibration_file.cc
  src/objective.cc
  src/fit.cc
  src/calibration_output.cc)
add_library(panto::calibration ALIAS panto_calibration)
set_target_properties(panto_calibration PROPERTIES EXPORT_NAME calibration
                      OUTPUT_NAME panto_calibration)
target_include_directories(panto_calibration PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(panto_calibration PUBLIC panto::cases
                      PRIVATE Ceres::ceres NLopt::nlopt $<BUILD_INTERFACE:panto_warnings>)
install(TARGETS panto_calibration EXPORT pantoTargets)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
