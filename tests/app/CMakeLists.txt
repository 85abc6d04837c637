# --- app_output_tests: the output writers (app/output), read back with VTK's XML reader --------
find_package(VTK 9 CONFIG REQUIRED COMPONENTS CommonCore CommonDataModel IOXML
             HINTS "/usr/lib/x86_64-linux-gnu/cmake/paraview-5.11/vtk")
find_package(nlohmann_json 3 CONFIG REQUIRED)

add_executable(app_output_tests vtu_writer_test.cpp series_writer_test.cpp output_thread_test.cpp)
target_link_libraries(app_output_tests PRIVATE
  fiberdem_app fiberdem_catch_main
  VTK::CommonCore VTK::CommonDataModel VTK::IOXML
  nlohmann_json::nlohmann_json fiberdem_warnings)
# Each test case writes into its own subdirectory here, left in place for inspection;
# tests/python/check_vtu_series.py can be run on app_output_test_files/series/run.
target_compile_definitions(app_output_tests PRIVATE
  FIBERDEM_APP_OUTPUT_TEST_DIR="${CMAKE_CURRENT_BINARY_DIR}/app_output_test_files")
catch_discover_tests(app_output_tests)
# --- end app_output_tests ------------------------------------------------------------------------

# --- scene_tests: scene file parsing and validation (app/scene/) ----------------------------------
# Each test case writes its TOML files into a fresh directory under the system temp folder.
add_executable(scene_tests scene_test.cpp)
target_link_libraries(scene_tests PRIVATE fiberdem_app fiberdem_catch_main fiberdem_warnings)
target_compile_definitions(scene_tests PRIVATE FIBERDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
catch_discover_tests(scene_tests)
# --- end scene_tests -----------------------------------------------------------------------------

# --- contacts_scene_tests: rectangle and moving walls, [contacts], which contact terms are built
add_executable(contacts_scene_tests contacts_scene_test.cpp)
target_link_libraries(contacts_scene_tests PRIVATE fiberdem_app fiberdem_catch_main fiberdem_warnings)
catch_discover_tests(contacts_scene_tests)
# --- end contacts_scene_tests --------------------------------------------------------------------

# --- verify_tests: `fiberdem verify` cases, critical-step bisection, stability corners ---------
add_executable(verify_tests verify_test.cpp)
target_link_libraries(verify_tests PRIVATE fiberdem_app fiberdem_catch_main fiberdem_warnings)
catch_discover_tests(verify_tests)
# --- end verify_tests ----------------------------------------------------------------------------

# --- fiber_source_tests: gmsh fiber sources, placement, copies, mesh walls (app/fiber_source.cpp)
add_executable(fiber_source_tests fiber_source_test.cpp)
target_link_libraries(fiber_source_tests PRIVATE fiberdem_app fiberdem_catch_main fiberdem_warnings)
catch_discover_tests(fiber_source_tests)
# --- end fiber_source_tests ----------------------------------------------------------------------

# --- run_folder_tests, run_limits_tests: --out rules and the lock; dt, steps, memory (issue 19)
add_executable(run_folder_tests run_folder_test.cpp)
target_link_libraries(run_folder_tests PRIVATE fiberdem_app fiberdem_catch_main fiberdem_warnings)
catch_discover_tests(run_folder_tests)
add_executable(run_limits_tests run_limits_test.cpp)
target_link_libraries(run_limits_tests PRIVATE fiberdem_app fiberdem_catch_main fiberdem_warnings)
catch_discover_tests(run_limits_tests)
# --- end run_folder_tests, run_limits_tests ------------------------------------------------------

# --- scene_breadth_tests: tapered and two-material fibers, touching spacing, loose spheres -------
add_executable(scene_breadth_tests scene_breadth_test.cpp)
target_link_libraries(scene_breadth_tests PRIVATE fiberdem_app fiberdem_catch_main fiberdem_warnings)
catch_discover_tests(scene_breadth_tests)
# --- end scene_breadth_tests ---------------------------------------------------------------------
