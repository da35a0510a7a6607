find_package(doctest CONFIG QUIET)
if(NOT doctest_FOUND)
  message(STATUS "doctest not found (doctest-dev): no tests; scripts/install-deps.sh --test installs what they need")
  return()
endif()
include(doctest)

# Unit tests: doctest, one file per unit under test.
# The model's tests are a binary of their own: the ThreadSanitizer stage builds only it.
add_executable(inkplay-sim-unit
  unit/main.cpp
  unit/sim_conservation_test.cpp unit/sim_pigment_conservation_test.cpp unit/sim_flow_test.cpp unit/sim_effects_test.cpp unit/sim_edge_band_test.cpp unit/sim_determinism_test.cpp
  unit/sim_tiles_test.cpp unit/sim_fast_path_test.cpp unit/sim_render_test.cpp unit/sim_stamp_test.cpp
  unit/sim_paper_test.cpp unit/sim_warp_test.cpp unit/sim_carry_test.cpp unit/sim_follow_deposit_test.cpp unit/sim_carried_paper_test.cpp unit/pigment_optics_test.cpp
  unit/plane_test.cpp unit/subsite_shift_test.cpp)
add_executable(inkplay-unit
  unit/main.cpp
  unit/thumbnail_test.cpp unit/config_test.cpp unit/color_test.cpp unit/sequence_test.cpp unit/frame_io_test.cpp
  unit/half_pixels_test.cpp unit/cpu_affinity_test.cpp unit/motion_vectors_test.cpp unit/art_direction_test.cpp
  unit/object_papers_test.cpp unit/checkpoint_layout_test.cpp)
foreach(unit inkplay-sim-unit inkplay-unit)
  target_link_libraries(${unit} PRIVATE inkplay_run doctest::doctest)
  target_compile_definitions(${unit} PRIVATE INKPLAY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  doctest_discover_tests(${unit})
endforeach()

# End-to-end tests: pytest runs the real inkplay binary on files it generates.
find_program(SYSTEM_PYTHON /usr/bin/python3 NO_DEFAULT_PATH)
file(GLOB E2E_TESTS ${CMAKE_CURRENT_SOURCE_DIR}/e2e/test_*.py)
foreach(test_file ${E2E_TESTS})
  get_filename_component(name ${test_file} NAME_WE)
  add_test(NAME e2e.${name}
           COMMAND ${SYSTEM_PYTHON} -m pytest -q -p no:cacheprovider ${test_file})
  set_tests_properties(e2e.${name} PROPERTIES
    ENVIRONMENT "INKPLAY=$<TARGET_FILE:inkplay>;INKPLAY_SOURCE=${PROJECT_SOURCE_DIR};PYTHONDONTWRITEBYTECODE=1;INKPLAY_FREI0R_DIR=$<TARGET_FILE_DIR:inkplay_frei0r>;INKPLAY_PYTHON_DIR=$<TARGET_FILE_DIR:inkplay_python>"
    TIMEOUT 600)
endforeach()

# The look (docs/look.md): the real binary's drops and strokes on the generated papers,
# measured with scripts/look_stats.py.
file(GLOB LOOK_TESTS ${CMAKE_CURRENT_SOURCE_DIR}/look/test_*.py)
foreach(test_file ${LOOK_TESTS})
  get_filename_component(name ${test_file} NAME_WE)
  add_test(NAME look.${name}
           COMMAND ${SYSTEM_PYTHON} -m pytest -q -p no:cacheprovider ${test_file})
  set_tests_properties(look.${name} PROPERTIES
    ENVIRONMENT "INKPLAY=$<TARGET_FILE:inkplay>;INKPLAY_SOURCE=${PROJECT_SOURCE_DIR};PYTHONDONTWRITEBYTECODE=1"
    TIMEOUT 600)
endforeach()

# Every loop of src/sim/ marked `#pragma GCC ivdep` is vectorised (GCC's own report;
# not under the sanitizers, whose instrumentation may keep a loop scalar).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND NOT INKPLAY_SANITIZE)
  add_test(NAME kernels.vectorised
    COMMAND ${SYSTEM_PYTHON} ${PROJECT_SOURCE_DIR}/scripts/check-vectorised.py ${PROJECT_BINARY_DIR})
  set_tests_properties(kernels.vectorised PROPERTIES TIMEOUT 600)
endif()

# The benchmark runs by hand (README "Performance"); here only its smoke test: every
# case runs on small grids and the JSON is well formed.
add_test(NAME bench.quick_json COMMAND ${SYSTEM_PYTHON} -c
  "import json,subprocess,sys; r=json.loads(subprocess.run([sys.argv[1],'--quick','--json'],check=True,capture_output=True,text=True).stdout); cases={x['case'] for x in r}; assert cases=={'full','stroke10','lbm','anchor','paper','follow','pigments','direction','write','e2e','e2e_nowrite','e2e_follow'}, cases; assert all(x['mlups']>0 and x['stream_gbps']>0 and (x['bytes_per_site']>0 or x['case'] in ('paper','follow','write')) for x in r); assert {x['threads'] for x in r}=={1,2}; print(len(r),'results')"
  $<TARGET_FILE:inkplay-bench>)
