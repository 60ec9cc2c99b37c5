# The verification ladder (STYLE.md habit 8):
#   unit/          each piece against hand-computed or exact values
#   verification/  physics: eigenfrequencies from simulated signals, energy conservation,
#                  located contact events, frequency response, cross-model agreement
#   regression/    the example cases' key numbers against reviewed answer files
#   cases/         the composition root: load models registered from outside the model layers
#   rom/           the reduced models against systems with known answers, and their files
#   calibration/   parameters recovered from panto's own statistics, interval coverage,
#                  identifiability, bad calibration files
#   cli/           the command line: bad input gives one line, exit 2, no complete-looking output;
#                  the layers' include directions
# Every test here runs in the default suite; anything longer than a minute carries the label
# `long` and is left out by `ctest -LE long`.

# One thread a test: with one thread an OpenMP region has no barrier to wait at, and panto
# itself sets a passive wait for any run that asks for more (core/threads.h).
set(panto_test_environment "OMP_NUM_THREADS=1")

function(panto_gtest name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE panto::cases GTest::gtest GTest::gtest_main
                                        $<BUILD_INTERFACE:panto_warnings>)
  target_compile_definitions(${name} PRIVATE
    PANTO_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    PANTO_BINARY="$<TARGET_FILE:panto>")
  target_compile_options(${name} PRIVATE -Wno-conversion)
  # ctest -j runs as many tests at once as there are cores: each takes one thread, so threads
  # times tests never exceed the cores (docs/user_guide.md, "Performance").
  # (PROPERTIES last: words after DISCOVERY_TIMEOUT 60 would be dropped, not set.)
  # Suites named *Long (a test over a minute) carry the label `long` instead.
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 TEST_FILTER "-*Long.*"
                       PROPERTIES LABELS "${name}" ENVIRONMENT "${panto_test_environment}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 TEST_FILTER "*Long.*" TEST_PREFIX "long."
                       PROPERTIES LABELS long TIMEOUT 3600
                                  ENVIRONMENT "${panto_test_environment}")
endfunction()

panto_gtest(unit_tests
  unit/test_keys.cc
  unit/test_threads.cc
  unit/test_case.cc
  unit/test_statistics.cc
  unit/test_progress.cc
  unit/test_spectrum.cc
  unit/test_io.cc
  unit/test_interpolation.cc
  unit/test_catenary.cc
  unit/test_pantograph.cc
  unit/test_reference_tables.cc
  unit/test_track.cc
  unit/test_train_tunnel.cc)

panto_gtest(verification_tests
  verification/test_free_vibration.cc
  verification/test_constant_catenary.cc
  verification/test_contact_events.cc
  verification/test_base_response.cc
  verification/test_prescribed_loads.cc
  verification/test_vehicle.cc
  verification/test_quasi1d.cc
  verification/test_tunnel.cc
  verification/test_articulated.cc)

panto_gtest(coupling_tests coupling/test_coupling_driver.cc coupling/test_coupled_run.cc
  coupling/test_paper_report.cc)

panto_gtest(regression_tests regression/test_regression.cc regression/test_bitwise.cc)
target_compile_definitions(regression_tests PRIVATE PANTO_EXACT=0)
# The same bitwise answers compared exactly: `ctest -L bitwise` (outside the default set only
# for its label: it takes seconds).
add_executable(regression_bitwise_tests regression/test_bitwise.cc)
target_link_libraries(regression_bitwise_tests PRIVATE panto::cases GTest::gtest GTest::gtest_main
                                                       $<BUILD_INTERFACE:panto_warnings>)
target_compile_definitions(regression_bitwise_tests PRIVATE PANTO_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                            PANTO_EXACT=1)
target_compile_options(regression_bitwise_tests PRIVATE -Wno-conversion)
gtest_discover_tests(regression_bitwise_tests TEST_PREFIX "exact." PROPERTIES LABELS bitwise
                     DISCOVERY_TIMEOUT 60)

panto_gtest(cases_tests cases/test_load_model_registry.cc cases/test_excitation.cc
  cases/test_sweep.cc cases/test_run_directory.cc)

# The coverage test fits 100 noisy replicates: about a minute on one thread.
panto_gtest(calibration_tests calibration/test_calibration.cc)
target_link_libraries(calibration_tests PRIVATE panto::calibration)

panto_gtest(rom_tests rom/test_pod.cc rom/test_dmd.cc rom/test_surrogate.cc rom/test_field_pod.cc
            rom/test_slow_band.cc)

add_test(NAME cli.bad_input
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_bad_input.sh $<TARGET_FILE:panto>
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.bad_input PROPERTIES LABELS cli ENVIRONMENT "${panto_test_environment}")
# 500 seeded mutations of the example cases through `panto validate`: no crash, no hang, every
# refusal one line naming the entry (about 80 s).
add_test(NAME cli.fuzz
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_fuzz.sh $<TARGET_FILE:panto>
                 ${PROJECT_SOURCE_DIR} 500)
set_tests_properties(cli.fuzz PROPERTIES LABELS cli TIMEOUT 900
                                         ENVIRONMENT "${panto_test_environment}")
add_test(NAME cli.layering
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_layering.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.layering PROPERTIES LABELS cli)
add_test(NAME cli.threads
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_threads.sh $<TARGET_FILE:panto>
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.threads PROPERTIES LABELS cli)
add_test(NAME cli.sweep_resume
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_sweep.sh $<TARGET_FILE:panto>
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.sweep_resume PROPERTIES LABELS cli ENVIRONMENT "${panto_test_environment}")
add_test(NAME cli.flow_resume
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_flow_resume.sh $<TARGET_FILE:panto>)
set_tests_properties(cli.flow_resume PROPERTIES LABELS cli ENVIRONMENT "${panto_test_environment}")
add_test(NAME cli.panhead_states
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_panhead_states.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.panhead_states PROPERTIES LABELS cli)
# The long-run scripts (paper_full_order.sh, train_default_rom.sh) with a stand-in for panto:
# the flow each run is given, resume and keep, refusals.
add_test(NAME cli.campaign_scripts
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_campaign_scripts.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.campaign_scripts PROPERTIES LABELS cli)
# The 2-rank MPI sweep (CI installs OpenMPI; the test needs panto built with MPI and mpirun).
if(PANTO_HAVE_MPI AND MPIEXEC_EXECUTABLE)
  add_test(NAME cli.sweep_mpi
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_sweep.sh $<TARGET_FILE:panto>
                   ${PROJECT_SOURCE_DIR} mpi)
  set_tests_properties(cli.sweep_mpi PROPERTIES LABELS cli ENVIRONMENT "${panto_test_environment}")
endif()
add_test(NAME cli.run_examples
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_run_examples.sh $<TARGET_FILE:panto>
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.run_examples PROPERTIES LABELS cli ENVIRONMENT "${panto_test_environment}")

panto_gtest(flow_tests
  flow/test_flow_mesh.cc
  flow/test_flow_basic.cc
  flow/test_flow_convergence.cc
  flow/test_flow_case.cc
  flow/test_flow_moving.cc
  flow/test_flow_panhead.cc
  flow/test_wall_distance.cc
  flow/test_turbulence.cc
  flow/test_preconditioner.cc)

# Published benchmarks of the flow solver: minutes each, label `long` (not in the default suite).
add_executable(flow_benchmark_tests flow/test_flow_benchmarks.cc)
target_link_libraries(flow_benchmark_tests PRIVATE panto::cases GTest::gtest GTest::gtest_main
                                                   $<BUILD_INTERFACE:panto_warnings>)
target_compile_definitions(flow_benchmark_tests PRIVATE PANTO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(flow_benchmark_tests PROPERTIES LABELS long TIMEOUT 3600 DISCOVERY_TIMEOUT 60)
