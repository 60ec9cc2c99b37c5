# Google Benchmark: whole-run timings against the issues' targets (docs/verification.md).
add_executable(bench_panto bench_passage.cc bench_track.cc bench_tunnel.cc bench_articulated.cc
                           bench_flow.cc bench_sweep.cc)
target_link_libraries(bench_panto PRIVATE panto::cases benchmark::benchmark)
target_compile_definitions(bench_panto PRIVATE PANTO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The inner iterations' cost against their error on a developed flow (an accuracy study, not a
# Google Benchmark): docs/verification.md.
add_executable(bench_inner_accuracy inner_accuracy.cc)
target_link_libraries(bench_inner_accuracy PRIVATE panto::cases CLI11::CLI11)
target_compile_definitions(bench_inner_accuracy PRIVATE PANTO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
