# The engine: pure physics, Eigen only. Including VTK, gmsh or TOML here fails to build.
add_library(fiberdem_lib STATIC
  bond/bond_coefficients.cpp
  bond/cohesion_fiber_bond.cpp
  bond/bond_creation.cpp
  bond/bond_term.cpp
  bond/bond_time_step.cpp
  contact/hertz_mindlin.cpp
  contact/hertz_restitution.cpp
  contact/hertz_time_step.cpp
  contact/neighbor_list.cpp
  contact/sphere_contact_term.cpp
  wall/plane_wall.cpp
  wall/mesh_topology.cpp
  wall/triangle_grid.cpp
  wall/mesh_wall.cpp
  force/gravity.cpp
  force/viscous_damping.cpp
  integrate/velocity_verlet.cpp
  simulation.cpp
)
target_include_directories(fiberdem_lib PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(fiberdem_lib PUBLIC Eigen3::Eigen PRIVATE fiberdem_warnings)
