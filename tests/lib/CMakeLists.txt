# --- lib_tests: the engine (lib/), physics without I/O ------------------------------------------
add_executable(lib_tests
  bond/bond_coefficients_test.cpp
  bond/cohesion_fiber_bond_test.cpp
  bond/bond_creation_test.cpp
  bond/bond_term_test.cpp
  bond/bond_lanes_test.cpp
  bond/bond_dynamics_test.cpp
  bond/bond_time_step_test.cpp
  contact/hertz_mindlin_test.cpp
  contact/contact_lanes_test.cpp
  contact/hertz_restitution_test.cpp
  contact/sphere_contact_term_test.cpp
  contact/fiber_contact_test.cpp
  wall/plane_wall_test.cpp
  wall/incline_test.cpp
  wall/mesh_wall_test.cpp
  integrate/velocity_verlet_test.cpp
  parallel_test.cpp
  team_size_test.cpp
  simulation_team_test.cpp
)
target_link_libraries(lib_tests PRIVATE fiberdem_lib fiberdem_catch_main fiberdem_warnings)
catch_discover_tests(lib_tests)
# --- end lib_tests ------------------------------------------------------------------------------

# The hot loops are compiled for several CPUs (lib/cpu_dispatch.hpp) and must inline all of
# LanesOf (lib/simd/lanes.hpp): an out-of-line copy, shared by the clones, is called with another
# CPU's vector convention (the plane walls' loop crashed so). No function of the library may
# name LanesOf.
add_test(NAME lanes_all_inlined
  COMMAND sh -c "! '${CMAKE_NM}' -C '$<TARGET_FILE:fiberdem_lib>' | grep -E ' [TtWw] .*LanesOf<'")
