# Google Benchmark: whole-run timings against the issues' targets (docs/verification.md).
add_executable(bench_panto bench_passage.cc bench_track.cc bench_tunnel.cc bench_articulated.cc
                           bench_flow.cc)
target_link_libraries(bench_panto PRIVATE panto::fullorder benchmark::benchmark)
target_compile_definitions(bench_panto PRIVATE PANTO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
