# The CLI, scene parsing, run orchestration and all file output.
set(VTK_HINT_DIR "/usr/lib/x86_64-linux-gnu/cmake/paraview-5.11/vtk")
find_package(VTK 9 CONFIG REQUIRED COMPONENTS CommonCore CommonDataModel IOCore IOXML HINTS ${VTK_HINT_DIR})
find_package(CLI11 CONFIG REQUIRED)
find_package(tomlplusplus CONFIG REQUIRED)
find_package(nlohmann_json 3 CONFIG REQUIRED)
# zlib for the particles and bonds files (output/vtu_stream.cpp).
find_package(ZLIB REQUIRED)

add_library(fiberdem_app STATIC
  scene/toml_reader.cpp
  scene/scene_schema.cpp
  scene/material_schema.cpp
  scene/fiber_schema.cpp
  scene/sphere_schema.cpp
  scene/placement_schema.cpp
  scene/wall_schema.cpp
  build_model.cpp
  clamp_ends.cpp
  fiber_source.cpp
  run.cpp
  run_setup.cpp
  run_outputs.cpp
  run_loop.cpp
  run_report.cpp
  run_limits.cpp
  output/run_folder.cpp
  cli.cpp
  checkpoint.cpp
  resume.cpp
  resume_command.cpp
  stop_signal.cpp
  output/vtu_writer.cpp
  output/vtu_stream.cpp
  output/pvd_collection.cpp
  output/series_writer.cpp
  output/output_thread.cpp
  output/breaks_csv.cpp
  output/energy_csv.cpp
  output/csv_cut.cpp
  verify/verify.cpp
  verify/verify_case.cpp
  verify/cases.cpp
  verify/small_systems.cpp
  verify/linearised.cpp
  verify/pair_cases.cpp
  verify/chain_case.cpp
  verify/modal_cases.cpp
  verify/cantilever_cases.cpp
  verify/tapered_cantilever_case.cpp
  verify/hertz_case.cpp
  verify/advanced_cases.cpp
  verify/critical_step_study.cpp
  verify/stability_study.cpp
  verify/report.cpp
)
target_include_directories(fiberdem_app PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(fiberdem_app PUBLIC FIBERDEM_VERSION="${PROJECT_VERSION}")
# `fiberdem verify` draws its work-precision plot with this script (/usr/bin/python3, matplotlib).
set_property(SOURCE verify/report.cpp APPEND PROPERTY COMPILE_DEFINITIONS
  FIBERDEM_VERIFY_PLOT_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/verify/plot_work_precision.py")
target_link_libraries(fiberdem_app
  PUBLIC fiberdem_lib fiberdem_geometry
  PRIVATE ${VTK_LIBRARIES} CLI11::CLI11 tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json
          ZLIB::ZLIB fiberdem_warnings)
