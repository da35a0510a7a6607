# Host plugins over the same libraries as the CLI (docs/plugins.md).

# Each plugin is built when its host's development package is installed
# (scripts/install-deps.sh --test installs them; running the CLI needs neither).

# frei0r filter: build/frei0r-1/inkplay.so, found by ffmpeg and melt through FREI0R_PATH.
find_path(FREI0R_INCLUDE_DIR frei0r.h)
if(NOT FREI0R_INCLUDE_DIR)
  message(STATUS "frei0r.h not found (frei0r-plugins-dev): the frei0r filter is not built")
else()
# The same source as a mixer2 (an MLT transition), inkplay_map.so: its second input
# feeds the config's map and matte lines.
foreach(target inkplay_frei0r inkplay_frei0r_map)
  add_library(${target} MODULE frei0r/inkplay_frei0r.cpp)
  target_include_directories(${target} PRIVATE ${FREI0R_INCLUDE_DIR})
  target_link_libraries(${target} PRIVATE inkplay_app)
  # Only the f0r_* entry points are exported: our symbols cannot clash with the host's.
  target_link_options(${target} PRIVATE -Wl,--version-script=${CMAKE_CURRENT_SOURCE_DIR}/frei0r/exports.map
                      -Wl,--no-undefined)
  set_target_properties(${target} PROPERTIES PREFIX "" LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/frei0r-1)
endforeach()
set_target_properties(inkplay_frei0r PROPERTIES OUTPUT_NAME inkplay)
set_target_properties(inkplay_frei0r_map PROPERTIES OUTPUT_NAME inkplay_map)
target_compile_definitions(inkplay_frei0r_map PRIVATE INKPLAY_FREI0R_MIXER2)
endif()

# Python module: build/python/inkplay.cpython-*.so, for Debian's /usr/bin/python3.
set(PYBIND11_FINDPYTHON ON)
set(Python_EXECUTABLE /usr/bin/python3)
find_package(pybind11 2.10 CONFIG QUIET)
if(NOT pybind11_FOUND)
  message(STATUS "pybind11 not found (pybind11-dev python3-dev): the Python module is not built")
  return()
endif()
pybind11_add_module(inkplay_python NO_EXTRAS python/inkplay_module.cpp)  # no LTO: quick links, quiet builds
target_link_libraries(inkplay_python PRIVATE inkplay_app)
target_compile_definitions(inkplay_python PRIVATE INKPLAY_SOURCE_OCIO="${PROJECT_SOURCE_DIR}/ocio/config.ocio")
set_target_properties(inkplay_python PROPERTIES OUTPUT_NAME inkplay
                      LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python)
