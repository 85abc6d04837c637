# Python tests that run the fiberdem executable and read its outputs (meshio, DESIGN.md §6, §8).
set(FIBERDEM_PY_TESTS
  run_outputs_test
  bad_input_test
  breakage_test
  strength_test
  plastic_test
  empty_sets_test
  output_files_test
  examples_run_test
  paraview_render_test
  paraview_gui_test
  forced_dt_test
  verify_cli_test
  fiber_insertion_test
  three_point_bending_test
  threads_test
  hostile_catalogue_test
  output_thread_test
  bond_lanes_test
  scene_breadth_bad_input_test
)
# resume_test.py's cases run inside hostile_catalogue_test (its catalogue()); alone:
# python3 tests/python/resume_test.py build/fiberdem .
foreach(t ${FIBERDEM_PY_TESTS})
  add_test(NAME python_${t}
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/${t}.py
                   $<TARGET_FILE:fiberdem> ${PROJECT_SOURCE_DIR})
endforeach()

# Every example's README figure (examples/*/check.py), one test per example; and that every
# example has one. Full runs of all: scripts/check-examples.sh.
set(FIBERDEM_EXAMPLE_CHECKS arc_relax arcs_drop cantilever fiber_break fiber_bundle fiber_pile
    helix_drop helix_spring incline_friction tensile_test torsion_test tapered_cantilever
    fibers_in_granular_bed)
foreach(e ${FIBERDEM_EXAMPLE_CHECKS})
  add_test(NAME example_${e}
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/example_check_test.py
                   $<TARGET_FILE:fiberdem> ${PROJECT_SOURCE_DIR} ${e})
endforeach()
add_test(NAME example_checks_complete
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/example_check_test.py
                 $<TARGET_FILE:fiberdem> ${PROJECT_SOURCE_DIR} --complete)

# The benchmark driver and the machine-peak program on tiny sizes (bench/README.md, issue 7):
# they must not rot. The speed itself is measured by bench/run.sh, not asserted here.
add_test(NAME bench_tiny
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/bench_smoke_test.py tiny
                 $<TARGET_FILE:fiberdem> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/bench_tiny_work)
add_test(NAME peak_smoke
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/bench_smoke_test.py peak
                 $<TARGET_FILE:fiberdem_peak>)
# The paired 1-thread (on each core) and 2-thread runs (bench/paired.sh) on an example, 20 steps, once.
add_test(NAME bench_paired_smoke
         COMMAND ${PROJECT_SOURCE_DIR}/bench/paired.sh ${PROJECT_SOURCE_DIR}/examples/fiber_pile/scene.toml
                 20 1 $<TARGET_FILE:fiberdem>)
set_tests_properties(bench_paired_smoke PROPERTIES
  PASS_REGULAR_EXPRESSION "median speed-up [0-9]+\\.[0-9]+, bound [0-9]+\\.[0-9]+, use [0-9]+\\.[0-9]+ \\(1 thread [0-9.]+ s on the faster core")
set_tests_properties(bench_tiny peak_smoke bench_paired_smoke PROPERTIES TIMEOUT 300)
