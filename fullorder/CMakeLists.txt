# panto::fullorder — the full-order physics, one folder each, in one library:
#   multibody/ (pantograph, base excitation), catenary/ (eq. 2), aero/ (the instantaneous load
#   models), tunnel/ (inflow), flow/ (2D Navier-Stokes finite volumes, Gmsh meshes, the cfd
#   load model), vehicle/ (track irregularity, car body -> roof motion), coupling/ (the passage
#   integrator, the coupling driver and its accelerators, the windowed passage).
# It depends on core only: the composition root above it is cases/.
add_library(panto_fullorder
  catenary/src/catenary.cc
  multibody/src/pantograph_options.cc
  multibody/src/lumped_pantograph.cc
  multibody/src/articulated_pantograph.cc
  multibody/src/base_excitation.cc
  aero/src/aero_load_model.cc
  tunnel/src/tunnel_flow.cc
  tunnel/src/quasi1d.cc
  tunnel/src/train_tunnel.cc
  vehicle/src/track_irregularity.cc
  vehicle/src/vertical_vehicle.cc
  vehicle/src/carbody.cc
  coupling/src/acceleration.cc
  coupling/src/coupling_driver.cc
  coupling/src/passage.cc
  coupling/src/windowed_passage.cc
  flow/src/gas.cc
  flow/src/mesh.cc
  flow/src/mesh_motion.cc
  flow/src/wall_distance.cc
  flow/src/spalart_allmaras.cc
  flow/src/panhead.cc
  flow/src/cfd_aero.cc
  flow/src/gmsh_mesh.cc
  flow/src/flow_solver.cc
  flow/src/block_sparse_lu.cc
  flow/src/flow_direct.cc
  flow/src/flow_residual.cc
  flow/src/flow_time.cc
  flow/src/flow_turbulence.cc
  flow/src/flow_output.cc
  flow/src/flow_case.cc)
add_library(panto::fullorder ALIAS panto_fullorder)
set_target_properties(panto_fullorder PROPERTIES EXPORT_NAME fullorder OUTPUT_NAME panto_fullorder)
foreach(part catenary multibody aero tunnel vehicle coupling flow)
  target_include_directories(panto_fullorder PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/${part}/include>)
  install(DIRECTORY ${part}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endforeach()
target_include_directories(panto_fullorder PUBLIC $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(panto_fullorder PUBLIC panto::core OpenMP::OpenMP_CXX
                      PRIVATE $<BUILD_INTERFACE:panto_warnings> PkgConfig::FFTW3
                              $<BUILD_INTERFACE:panto_gmsh> ${GMSH_LIBRARY}
                              $<BUILD_INTERFACE:panto_umfpack> ${UMFPACK_LIBRARY})
target_compile_definitions(panto_fullorder PRIVATE PANTO_VERSION="${PROJECT_VERSION}")
install(TARGETS panto_fullorder EXPORT pantoTargets)
# The 1D tunnel flow's loops vectorise only when sqrt need not set errno and floating-point
# operations may be assumed not to trap. Neither changes a result: sqrt of a negative is NaN
# either way, panto never reads errno, and the floating-point exceptions stay masked (IEEE's
# non-stop arithmetic, which is what the branch-free HLLC relies on anyway).
set_source_files_properties(tunnel/src/quasi1d.cc PROPERTIES
                            COMPILE_OPTIONS "-fno-math-errno;-fno-trapping-math")
