# The reference bits (the paper run's RMS 1.054e-5, scripts/behaviour-check.sh,
# the bit-identity tests) rest on a target without fused multiply-add: GCC
# contracts a * b + c into one FMA whenever the target has it (even with
# -std=c++20), and Eigen calls FMA itself, so every result would change in
# its last bits (docs/performance.md, "What would change bits"). Checked here
# with the flags the targets are built with; -DHYDROARC_ALLOW_FMA=ON builds
# anyway, with results that differ from the reference.
option(HYDROARC_ALLOW_FMA
       "Build even when the compiler flags enable fused multiply-add (results then differ from the reference bits)"
       OFF)
include(CheckCXXSourceCompiles)
string(TOUPPER "${CMAKE_BUILD_TYPE}" _hydroarc_config)
set(_hydroarc_flags "${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${_hydroarc_config}}")
set(CMAKE_TRY_COMPILE_CONFIGURATION "${CMAKE_BUILD_TYPE}")
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)  # compiled, not linked (sanitizer flags)
unset(HYDROARC_TARGET_WITHOUT_FMA CACHE)  # checked again at every configure: the flags may have changed
# __FMA__: GCC and clang with FMA (clang also with AVX-512F); __FP_FAST_FMA: GCC
# whenever it may emit FMA (also with -mavx512f, without __FMA__).
check_cxx_source_compiles([=[
#if defined(__FMA__) || defined(__FP_FAST_FMA)
#error "fused multiply-add"
#endif
int hydroarc_no_fma() { return 0; }
]=] HYDROARC_TARGET_WITHOUT_FMA)
unset(CMAKE_TRY_COMPILE_CONFIGURATION)
unset(CMAKE_TRY_COMPILE_TARGET_TYPE)
if(NOT HYDROARC_TARGET_WITHOUT_FMA)
  if(HYDROARC_ALLOW_FMA)
    message(WARNING
      "The compiler flags (\"${_hydroarc_flags}\") enable fused multiply-add: with "
      "HYDROARC_ALLOW_FMA=ON the build goes on, and its results differ from the reference "
      "bits (paper run, behaviour check, bit-identity tests).")
  else()
    message(FATAL_ERROR
      "The compiler flags (CMAKE_CXX_FLAGS and CMAKE_CXX_FLAGS_${_hydroarc_config}: "
      "\"${_hydroarc_flags}\") enable fused multiply-add (e.g. -march=native, "
      "-march=x86-64-v3, -mfma, -mavx512f). hydroarc's results are reproduced bit for bit "
      "on the baseline -march=x86-64, without FMA: remove that flag, or configure with "
      "-DHYDROARC_ALLOW_FMA=ON to build anyway, knowing that every result then differs "
      "from the reference bits (docs/performance.md).")
  endif()
endif()
unset(_hydroarc_config)
unset(_hydroarc_flags)
