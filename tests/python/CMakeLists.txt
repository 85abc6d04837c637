# Python tests that run the fiberdem executable and read its outputs (meshio, DESIGN.md §6, §8).
set(FIBERDEM_PY_TESTS
  run_outputs_test
  bad_input_test
  breakage_test
  output_files_test
  examples_run_test
  paraview_render_test
  paraview_gui_test
  forced_dt_test
  verify_cli_test
  fiber_insertion_test
  three_point_bending_test
)
foreach(t ${FIBERDEM_PY_TESTS})
  add_test(NAME python_${t}
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/${t}.py
                   $<TARGET_FILE:fiberdem> ${PROJECT_SOURCE_DIR})
endforeach()
