add_executable(panto panto.cc cli_common.cc study_commands.cc)
target_link_libraries(panto PRIVATE panto::calibration panto::cases CLI11::CLI11 $<BUILD_INTERFACE:panto_warnings>)
target_compile_definitions(panto PRIVATE PANTO_VERSION="${PROJECT_VERSION}")
install(TARGETS panto EXPORT pantoTargets)
