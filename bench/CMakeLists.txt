# inkplay-bench: issue #4's benchmark, built by default, run by hand (README).
add_executable(inkplay-bench main.cpp cases.cpp stream_triad.cpp)
target_link_libraries(inkplay-bench PRIVATE inkplay_app)
set_target_properties(inkplay-bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
add_dependencies(inkplay-bench inkplay)
