# Centreline sources and their discretisation into sphere chains.
find_path(GMSH_INCLUDE_DIR gmsh.h REQUIRED)
find_library(GMSH_LIBRARY gmsh REQUIRED)

add_library(fiberdem_geometry STATIC
  centreline.cpp
  curve_file.cpp
  discretise.cpp
  overlap.cpp
  parametric_curve.cpp
  curve_chain.cpp
  gmsh_session.cpp
  gmsh_source.cpp
  mesh_query.cpp
  mesh_file.cpp
  placement.cpp
)
target_include_directories(fiberdem_geometry PUBLIC ${PROJECT_SOURCE_DIR} ${GMSH_INCLUDE_DIR})
target_link_libraries(fiberdem_geometry PUBLIC Eigen3::Eigen ${GMSH_LIBRARY} PRIVATE fiberdem_warnings)
