# Curve files, discretisation into sphere chains, overlap checks.
add_executable(geometry_tests
  curve_file_test.cpp
  discretise_test.cpp
  overlap_test.cpp
)
target_link_libraries(geometry_tests PRIVATE fiberdem_geometry fiberdem_catch_main fiberdem_warnings)
catch_discover_tests(geometry_tests)
