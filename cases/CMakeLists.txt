# panto::cases — the composition root: the case schema over every section, the model assembly
# (pantograph, catenary, roof motion, inflow, aerodynamic load model from the registry), the run
# directory and summary.json, the commands' logic (run, track, tunnel, flow), the paper report
# and the verification ladder. Above the models: it depends on fullorder and rom, never the
# other way round.
add_library(panto_cases
  src/case.cc
  src/load_models.cc
  src/models.cc
  src/run.cc
  src/excitation.cc
  src/rom_check.cc
  src/summary_json.cc
  src/track.cc
  src/tunnel_run.cc
  src/flow_run.cc
  src/paper_report.cc
  src/model_checks.cc
  src/verification.cc
  src/sweep.cc
  src/sweep_run.cc
  src/sweep_output.cc
  src/sweep_mpi.cc
  src/study_file.cc)
add_library(panto::cases ALIAS panto_cases)
set_target_properties(panto_cases PROPERTIES EXPORT_NAME cases OUTPUT_NAME panto_cases)
target_include_directories(panto_cases PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(panto_cases PUBLIC panto::fullorder panto::rom
                      PRIVATE $<BUILD_INTERFACE:panto_warnings>)
target_compile_definitions(panto_cases PRIVATE PANTO_VERSION="${PROJECT_VERSION}")
# Sweeps over MPI ranks when MPI was found (the top-level CMakeLists.txt; optional).
if(PANTO_HAVE_MPI)
  target_link_libraries(panto_cases PRIVATE MPI::MPI_C)
  set_source_files_properties(src/sweep_mpi.cc PROPERTIES COMPILE_DEFINITIONS PANTO_HAVE_MPI=1)
endif()
find_package(Threads REQUIRED)
target_link_libraries(panto_cases PRIVATE Threads::Threads)
install(TARGETS panto_cases EXPORT pantoTargets)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
