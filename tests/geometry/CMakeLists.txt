# Curve files, discretisation into sphere chains, overlap checks.
add_executable(geometry_tests
  curve_file_test.cpp
  discretise_test.cpp
  overlap_test.cpp
  parametric_curve_test.cpp
  curve_chain_test.cpp
  placement_test.cpp
)
target_link_libraries(geometry_tests PRIVATE fiberdem_geometry fiberdem_catch_main fiberdem_warnings)
catch_discover_tests(geometry_tests)

# --- gmsh sources and wall meshes (gmsh_source.cpp, mesh_file.cpp); data in tests/geometry/data
add_executable(geometry_gmsh_tests gmsh_source_test.cpp mesh_file_test.cpp)
target_link_libraries(geometry_gmsh_tests PRIVATE fiberdem_geometry fiberdem_catch_main fiberdem_warnings)
target_compile_definitions(geometry_gmsh_tests PRIVATE
  FIBERDEM_GEOMETRY_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
catch_discover_tests(geometry_gmsh_tests)
