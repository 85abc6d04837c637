# The engine: pure physics, Eigen only (and the system's threads). Including VTK, gmsh or TOML here fails to build.
add_library(fiberdem_lib STATIC
  bond/bond_coefficients.cpp
  bond/cohesion_fiber_bond.cpp
  bond/bond_creation.cpp
  bond/bond_term.cpp
  bond/bond_time_step.cpp
  bond/bond_schedule.cpp
  state/bonds.cpp
  contact/hertz_mindlin.cpp
  contact/hertz_restitution.cpp
  contact/hertz_time_step.cpp
  contact/neighbor_list.cpp
  contact/sphere_contact_term.cpp
  contact/reference_contacts.cpp
  wall/plane_wall.cpp
  wall/mesh_topology.cpp
  wall/triangle_grid.cpp
  wall/mesh_wall.cpp
  force/gravity.cpp
  force/viscous_damping.cpp
  integrate/velocity_verlet.cpp
  integrate/clamps.cpp
  parallel.cpp
  team_size.cpp
  simulation.cpp
)
target_include_directories(fiberdem_lib PUBLIC ${PROJECT_SOURCE_DIR})
# Threads are the system's (std::thread), not a library dependency: lib/parallel.cpp runs them.
find_package(Threads REQUIRED)
target_link_libraries(fiberdem_lib PUBLIC Eigen3::Eigen Threads::Threads PRIVATE fiberdem_warnings)
# The loops on OpenMP's threads instead of the library's own team (lib/parallel.cpp), for the
# comparison in docs/performance.md ("The threads"); off by default.
option(FIBERDEM_OPENMP "Run the parallel loops on OpenMP (libgomp) instead of lib/parallel's team" OFF)
if(FIBERDEM_OPENMP)
  find_package(OpenMP REQUIRED COMPONENTS CXX)
  target_link_libraries(fiberdem_lib PUBLIC OpenMP::OpenMP_CXX)
  target_compile_definitions(fiberdem_lib PRIVATE FIBERDEM_OPENMP)
endif()
# sqrt need not set errno: lets the compiler vectorise it (lib/simd/lanes.hpp).
target_compile_options(fiberdem_lib PRIVATE -fno-math-errno)
