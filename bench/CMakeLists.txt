# inkplay-bench: the project's benchmark (docs/performance.md), built by default, run by hand (README).
add_executable(inkplay-bench main.cpp cases.cpp follow_cases.cpp measure.cpp lattice_cases.cpp stream_triad.cpp anchor_lbm.cpp)
target_link_libraries(inkplay-bench PRIVATE inkplay_run)
set_target_properties(inkplay-bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
add_dependencies(inkplay-bench inkplay)
# The anchor's kernels under the simulation's own flags (src/CMakeLists.txt): without
# them sqrt's errno and the traps are control flow that keeps their loops scalar.
set_source_files_properties(anchor_lbm.cpp PROPERTIES COMPILE_OPTIONS "-fno-trapping-math;-fno-math-errno")
