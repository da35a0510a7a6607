cmake_minimum_required(VERSION 3.20)
project(InkPlay VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

# Determinism: no fused multiply-adds, no fast-math, anywhere (README "Determinism").
add_compile_options(-Wall -Wextra -Wpedantic -ffp-contract=off -fno-fast-math)

# A CI stage builds everything again with sanitizers (scripts/test-sanitizers.sh).
set(INKPLAY_SANITIZE "" CACHE STRING "sanitizers to build with, e.g. address,undefined")
if(INKPLAY_SANITIZE)
  add_compile_options(-fsanitize=${INKPLAY_SANITIZE} -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${INKPLAY_SANITIZE})
  # No AVX-512/AVX2 kernel versions (sim/vector_clones.h): their ifunc resolvers run
  # before the TSan runtime is up and crash it. So these stages run the baseline
  # versions, which the fast-path test then compares with the plain phases.
  add_compile_definitions(INKPLAY_NO_CLONES)
endif()

# A CI stage builds for one instruction set only (scripts/test-isa.sh: x86-64-v3,
# AVX2), so that the kernel versions this machine would not pick are run and their
# frames compared with the default build's.
set(INKPLAY_ISA "" CACHE STRING "compile for this -march only, without kernel versions (e.g. x86-64-v3)")
if(INKPLAY_ISA)
  add_compile_options(-march=${INKPLAY_ISA})
  add_compile_definitions(INKPLAY_NO_CLONES)
endif()

include(cmake/Dependencies.cmake)

# The host plugins (plugins/) link the same static libraries into shared objects.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

add_subdirectory(src)
add_subdirectory(bench)
add_subdirectory(plugins)

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()

# Fuzz targets: a clang build with -DINKPLAY_FUZZ=ON (scripts/fuzz.sh).
option(INKPLAY_FUZZ "build the libFuzzer targets (clang)" OFF)
if(INKPLAY_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

# cmake --install build [--prefix DIR]: the CLI, its OCIO config where the binary looks
# for it (../share/inkplay), the plugins where their hosts look (frei0r-1/, Python's
# dist-packages), the documentation.
include(GNUInstallDirs)
install(TARGETS inkplay RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES ocio/config.ocio DESTINATION ${CMAKE_INSTALL_DATADIR}/inkplay/ocio)
install(FILES README.md DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/inkplay)
install(DIRECTORY docs/ DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/inkplay)
if(TARGET inkplay_frei0r)
  install(TARGETS inkplay_frei0r inkplay_frei0r_map LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/frei0r-1)
endif()
if(TARGET inkplay_python)
  install(TARGETS inkplay_python LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/python3/dist-packages)
endif()
