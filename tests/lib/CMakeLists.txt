# --- lib_tests: the engine (lib/), physics without I/O ------------------------------------------
add_executable(lib_tests
  bond/bond_coefficients_test.cpp
  bond/cohesion_fiber_bond_test.cpp
  bond/bond_creation_test.cpp
  bond/bond_term_test.cpp
  bond/bond_lanes_test.cpp
  bond/bond_dynamics_test.cpp
  bond/bond_time_step_test.cpp
  bond/bond_strength_test.cpp
  bond/bond_plastic_test.cpp
  contact/hertz_mindlin_test.cpp
  contact/contact_lanes_test.cpp
  contact/hertz_restitution_test.cpp
  contact/sphere_contact_term_test.cpp
  contact/reference_contacts_test.cpp
  contact/cohesion_test.cpp
  contact/sphere_contact_gradient_test.cpp
  contact/fiber_contact_test.cpp
  wall/plane_wall_test.cpp
  wall/incline_test.cpp
  wall/mesh_wall_test.cpp
  wall/plane_wall_gradient_test.cpp
  wall/mesh_wall_gradient_test.cpp
  wall/wall_contact_point_test.cpp
  force/gravity_test.cpp
  force/viscous_damping_test.cpp
  force/term_regression_test.cpp
  integrate/velocity_verlet_test.cpp
  integrate/clamps_test.cpp
  parallel_test.cpp
  team_size_test.cpp
  simulation_threads_test.cpp
  simulation_state_test.cpp
)
target_link_libraries(lib_tests PRIVATE fiberdem_lib fiberdem_catch_main fiberdem_warnings)
# The regression files (tests/reference/) and app/build_model.cpp, whose terms each need one.
target_compile_definitions(lib_tests PRIVATE FIBERDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             FIBERDEM_VERSION="${PROJECT_VERSION}")
catch_discover_tests(lib_tests)
# --- end lib_tests ------------------------------------------------------------------------------

# The hot loops are compiled for several CPUs (lib/cpu_dispatch.hpp) and must inline all of
# LanesOf (lib/simd/lanes.hpp): an out-of-line copy, shared by the clones, is called with another
# CPU's vector convention (the plane walls' loop crashed so). No function of the library may
# name LanesOf.
set(no_lanes ${CMAKE_CURRENT_SOURCE_DIR}/no_lanes_symbols.sh)
add_test(NAME lanes_all_inlined COMMAND ${no_lanes} ${CMAKE_NM} $<TARGET_FILE:fiberdem_lib>)
# The check itself must fail on a library with out-of-line LanesOf code and on a missing file.
add_library(lanes_out_of_line STATIC lanes_out_of_line.cpp)
target_link_libraries(lanes_out_of_line PRIVATE fiberdem_lib fiberdem_warnings)
add_test(NAME lanes_check_catches_out_of_line
  COMMAND ${no_lanes} ${CMAKE_NM} $<TARGET_FILE:lanes_out_of_line>)
add_test(NAME lanes_check_fails_without_library
  COMMAND ${no_lanes} ${CMAKE_NM} ${CMAKE_CURRENT_BINARY_DIR}/no_such_library.a)
set_tests_properties(lanes_check_catches_out_of_line lanes_check_fails_without_library
  PROPERTIES WILL_FAIL TRUE)
