# libFuzzer targets (clang only): scripts/fuzz.sh builds them in build-fuzz and runs
# each for a short while in CI, seeded with tests/fuzz/corpus/.
foreach(target fuzz_config fuzz_frame_reader)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE inkplay_app)
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
