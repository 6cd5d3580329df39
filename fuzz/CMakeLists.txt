# libFuzzer targets; configure with clang (see `make fuzz`).
foreach(target fuzz_config fuzz_set)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE hydroarc::config)
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()
# The campaign spec loader (app layer).
add_executable(fuzz_campaign fuzz_campaign.cpp)
target_link_libraries(fuzz_campaign PRIVATE hydroarc::app)
target_compile_options(fuzz_campaign PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_options(fuzz_campaign PRIVATE -fsanitize=fuzzer,address,undefined)
