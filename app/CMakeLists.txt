# The CLI, scene parsing, run orchestration and all file output.
set(VTK_HINT_DIR "/usr/lib/x86_64-linux-gnu/cmake/paraview-5.11/vtk")
find_package(VTK 9 CONFIG REQUIRED COMPONENTS CommonCore CommonDataModel IOXML HINTS ${VTK_HINT_DIR})
find_package(CLI11 CONFIG REQUIRED)
find_package(tomlplusplus CONFIG REQUIRED)
find_package(nlohmann_json 3 CONFIG REQUIRED)

add_library(fiberdem_app STATIC
  scene.cpp
  build_model.cpp
  run.cpp
  cli.cpp
  output/vtu_writer.cpp
  output/pvd_collection.cpp
  output/series_writer.cpp
  output/energy_csv.cpp
)
target_include_directories(fiberdem_app PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(fiberdem_app PUBLIC FIBERDEM_VERSION="${PROJECT_VERSION}")
target_link_libraries(fiberdem_app
  PUBLIC fiberdem_lib fiberdem_geometry
  PRIVATE ${VTK_LIBRARIES} CLI11::CLI11 tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json
          fiberdem_warnings)
