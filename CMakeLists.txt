cmake_minimum_required(VERSION 3.24)
project(panto VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Pantograph-catenary-tunnel simulator: full-order coupling and reduced models")

# Release by default: every figure quoted in docs/ and bench/ is a Release figure.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

option(PANTO_BUILD_TESTS "Build the test suite" ON)
option(PANTO_BUILD_BENCH "Build the benchmarks under bench/" ON)
option(PANTO_ENABLE_ASSERT "Keep PANTO_ASSERT checks in Release builds" OFF)

include(GNUInstallDirs)

# --- Dependencies: Debian 12 packages, found by their CMake targets (scripts/install_deps.sh).
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(SUNDIALS 6.4 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C CXX)
find_package(PkgConfig REQUIRED)
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)
# Ceres and NLopt serve rom/ and calibration/; they are found here so a missing one fails at
# configure time rather than half-way through a later build.
find_package(Ceres 2.1 REQUIRED)
find_package(NLopt 2.7 REQUIRED)
# Gmsh (libgmsh-dev) ships no CMake package: an imported target from its header and library.
find_path(GMSH_INCLUDE_DIR gmsh.h REQUIRED)
find_library(GMSH_LIBRARY gmsh REQUIRED)
add_library(panto_gmsh INTERFACE IMPORTED)
target_include_directories(panto_gmsh INTERFACE ${GMSH_INCLUDE_DIR})
target_link_libraries(panto_gmsh INTERFACE ${GMSH_LIBRARY})
# UMFPACK (SuiteSparse, libsuitesparse-dev) factorises the wall-resolved flow's implicit
# operators; it ships no CMake package either.
find_path(UMFPACK_INCLUDE_DIR umfpack.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(UMFPACK_LIBRARY umfpack REQUIRED)
add_library(panto_umfpack INTERFACE IMPORTED)
target_include_directories(panto_umfpack INTERFACE ${UMFPACK_INCLUDE_DIR})
target_link_libraries(panto_umfpack INTERFACE ${UMFPACK_LIBRARY})
# The flow solver's loops run on OpenMP threads.
find_package(OpenMP REQUIRED COMPONENTS CXX)
# Sweeps over MPI ranks (`mpirun -n N panto sweep ...`): OpenMPI from Debian (libopenmpi-dev),
# used when found; without it panto sweeps on threads only.
option(PANTO_WITH_MPI "Build MPI sweeps when MPI is found" ON)
set(PANTO_HAVE_MPI OFF)
if(PANTO_WITH_MPI)
  find_package(MPI COMPONENTS C)
  if(MPI_C_FOUND)
    set(PANTO_HAVE_MPI ON)
  endif()
endif()
message(STATUS "panto: MPI sweeps ${PANTO_HAVE_MPI}")

# Warnings for our own targets only.
add_library(panto_warnings INTERFACE)
target_compile_options(panto_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                                                -Wno-sign-conversion -Wno-restrict)
if(PANTO_ENABLE_ASSERT)
  add_compile_definitions(PANTO_ENABLE_ASSERT=1)
endif()

add_subdirectory(core)
add_subdirectory(fullorder)
add_subdirectory(rom)
add_subdirectory(cases)
add_subdirectory(calibration)
add_subdirectory(apps)

if(PANTO_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()

if(PANTO_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()

# --- Package config so another project can find_package(panto).
include(CMakePackageConfigHelpers)
install(EXPORT pantoTargets NAMESPACE panto:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/panto)
configure_package_config_file(cmake/pantoConfig.cmake.in
                              ${CMAKE_CURRENT_BINARY_DIR}/pantoConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/panto)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/pantoConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/pantoConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/pantoConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/panto)
install(DIRECTORY data/ DESTINATION ${CMAKE_INSTALL_DATADIR}/panto/data)
