# libFuzzer targets; configure with clang (see `make fuzz`).
foreach(target fuzz_config fuzz_set)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE hydroarc::config)
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()
