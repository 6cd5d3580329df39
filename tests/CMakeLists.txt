find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(hydroarc_tests
  test_rbf.cpp
  test_plant.cpp
  test_observer.cpp
  test_nnarc.cpp
  test_closed_loop.cpp
  test_config.cpp
  test_config_step.cpp
  test_typed_keys.cpp
  test_renamed_keys.cpp
  test_signals.cpp
  test_plant_effects.cpp
  test_sensors.cpp
  test_suite.cpp
  test_real_suite.cpp
  test_faults.cpp
  test_capi.cpp
  test_progress.cpp
  test_outputs.cpp
  test_plant_simulator.cpp
  test_guard.cpp
  test_golden.cpp
  test_servo_valve.cpp
  test_servo_balances.cpp
  test_servo_friction.cpp
  test_servo_config.cpp
  test_servo_simulator.cpp
  test_servo_modes.cpp
  test_servo_truth.cpp
)
target_link_libraries(hydroarc_tests PRIVATE hydroarc::app hydroarc::c GTest::gtest GTest::gtest_main)
target_compile_options(hydroarc_tests PRIVATE ${HYDROARC_WARNINGS})
target_compile_definitions(hydroarc_tests PRIVATE HYDROARC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  HYDROARC_PROJECT_VERSION="${PROJECT_VERSION}")  # what hydroarc_version() must return
gtest_discover_tests(hydroarc_tests DISCOVERY_TIMEOUT 60)

# Baseline controllers (pid, arc, nnarc_state), the controller factory, tuning
# and the comparison.
add_executable(hydroarc_baseline_tests
  test_pid.cpp
  test_arc.cpp
  test_nnarc_state.cpp
  test_nnarc_dc.cpp
  test_comparison.cpp
  test_tuning_profiles.cpp
  test_skeleton.cpp
)
target_link_libraries(hydroarc_baseline_tests PRIVATE hydroarc::app GTest::gtest GTest::gtest_main)
target_compile_options(hydroarc_baseline_tests PRIVATE ${HYDROARC_WARNINGS})
target_compile_definitions(hydroarc_baseline_tests PRIVATE
  HYDROARC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(hydroarc_baseline_tests DISCOVERY_TIMEOUT 60)

# Campaigns: spec, draws, rows, journal, statistics.
add_executable(hydroarc_campaign_tests test_campaign.cpp test_campaign_run.cpp test_campaign_schema.cpp
  test_study.cpp)
target_link_libraries(hydroarc_campaign_tests PRIVATE hydroarc::app GTest::gtest GTest::gtest_main)
target_compile_options(hydroarc_campaign_tests PRIVATE ${HYDROARC_WARNINGS})
target_compile_definitions(hydroarc_campaign_tests PRIVATE HYDROARC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(hydroarc_campaign_tests DISCOVERY_TIMEOUT 60)

# Separate binary: it replaces the global operator new to count allocations.
add_executable(hydroarc_alloc_tests test_alloc.cpp)
target_link_libraries(hydroarc_alloc_tests PRIVATE hydroarc::app GTest::gtest GTest::gtest_main ${CMAKE_DL_LIBS})
target_compile_options(hydroarc_alloc_tests PRIVATE ${HYDROARC_WARNINGS})
gtest_discover_tests(hydroarc_alloc_tests DISCOVERY_TIMEOUT 60)

# One hour of simulated time (~80 s of wall time): its own binary, so it runs
# beside the rest of the suite under ctest -j.
add_executable(hydroarc_long_tests test_long_run.cpp)
target_link_libraries(hydroarc_long_tests PRIVATE hydroarc::app GTest::gtest GTest::gtest_main)
target_compile_options(hydroarc_long_tests PRIVATE ${HYDROARC_WARNINGS})
target_compile_definitions(hydroarc_long_tests PRIVATE HYDROARC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(hydroarc_long_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS long TIMEOUT 1200)

# The golden paper run again with glibc's non-FMA variants of exp and sin (as on
# a CPU without FMA/AVX2): the tolerance path of Golden.* (test_golden.cpp).
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  add_test(NAME golden.paper_without_fma
    COMMAND ${CMAKE_COMMAND} -E env GLIBC_TUNABLES=glibc.cpu.hwcaps=-AVX2,-FMA
            $<TARGET_FILE:hydroarc_tests> --gtest_filter=Golden.*)
endif()

# hydroarc tune and compare end to end (short runs).
add_test(NAME cli.tune_and_compare
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_compare_test.sh $<TARGET_FILE:hydroarc_cli>
          ${PROJECT_SOURCE_DIR})

# The command line as a user meets it: outputs, exit codes, no partial files.
add_test(NAME cli.end_to_end
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:hydroarc_cli>
          ${PROJECT_SOURCE_DIR})

# hydroarc run's outputs: decimation, columns, HDF5, free space, a run directory
# published whole (concurrent runs, stale figures), signals, write errors.
add_test(NAME cli.outputs
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_output_test.sh $<TARGET_FILE:hydroarc_cli>
          ${PROJECT_SOURCE_DIR})

# hydroarc campaign: files, threads, --print-scenario, SIGTERM + --resume, bad specs.
add_test(NAME cli.campaign
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_campaign_test.sh $<TARGET_FILE:hydroarc_cli>
          ${PROJECT_SOURCE_DIR})

# Issue 17's probes: no crash, nothing finished replaced, no temporary or lock
# left, the command line saying what went wrong.
add_test(NAME cli.no_loss
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_no_loss_test.sh $<TARGET_FILE:hydroarc_cli>
          ${PROJECT_SOURCE_DIR})

# No source file over 400 lines (no exceptions).
add_test(NAME layout.file_size
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/file_size_test.sh ${PROJECT_SOURCE_DIR})

# The campaign under mpirun (label mpi: a sanitizer run may leave it out).
add_test(NAME cli.campaign_mpi
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_campaign_mpi_test.sh $<TARGET_FILE:hydroarc_cli>
          ${PROJECT_SOURCE_DIR} ${HYDROARC_WITH_MPI} ${MPIEXEC_EXECUTABLE})
set_tests_properties(cli.campaign_mpi PROPERTIES LABELS mpi)

# cmake --install into a temporary prefix, then consumers of the installed tree:
# find_package(hydroarc) (hydroarc::core, hydroarc::c) and pkg-config (C); and
# the layering of what is installed: hydroarc::core's link interface names no
# toml++ and no threads, libhydroarc_c.so holds nothing of the tuner, the
# comparison or the thread pool.
add_test(NAME install.consumers
  COMMAND ${CMAKE_COMMAND} -E env CMAKE=${CMAKE_COMMAND}
          bash ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${PROJECT_BINARY_DIR}
          ${PROJECT_SOURCE_DIR})

# The configure-time FMA guard (cmake/HydroarcNoFma.cmake): fails with -mfma,
# naming the flag and HYDROARC_ALLOW_FMA, and configures with the option on.
add_test(NAME cmake.fma_guard
  COMMAND ${CMAKE_COMMAND} -E env CMAKE=${CMAKE_COMMAND}
          bash ${CMAKE_CURRENT_SOURCE_DIR}/fma_guard_test.sh ${PROJECT_SOURCE_DIR}
          ${CMAKE_CXX_COMPILER})

# The example C program: runs the controller against the plant through the C API.
add_test(NAME capi.c_loop_example COMMAND c_loop)
set_tests_properties(capi.c_loop_example PROPERTIES PASS_REGULAR_EXPRESSION "bad commands 0")

# Python side (bindings, ctypes, figures, report; Debian's python3-pytest), against
# this build's binary and libraries. Not in sanitizer builds (no Python extension there).
if(HYDROARC_BUILD_PYTHON)
add_test(NAME python.pytest
  COMMAND ${CMAKE_COMMAND} -E env HYDROARC_BIN=$<TARGET_FILE:hydroarc_cli>
          HYDROARC_CAPI=$<TARGET_FILE:hydroarc_c>
          PYTHONPATH=${CMAKE_BINARY_DIR}/python
          ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/tests/python
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
endif()

# Octave through hydroarc_mex.mex (src/matlab, docs/matlab.md): the paper loop
# stepped from Octave (examples/octave/paper_loop.m) has `hydroarc run`'s
# summary.json bit for bit; every error path is an Octave error, never a crash.
# --no-history: Octave 7 otherwise reports a failed history save at exit.
if(TARGET hydroarc_mex AND HYDROARC_OCTAVE_CLI)
  foreach(t paper_loop errors)
    add_test(NAME octave.${t}
      COMMAND ${CMAKE_COMMAND} -E env HYDROARC_MEX_DIR=$<TARGET_FILE_DIR:hydroarc_mex>
              HYDROARC_BIN=$<TARGET_FILE:hydroarc_cli> HYDROARC_SOURCE_DIR=${PROJECT_SOURCE_DIR}
              ${HYDROARC_OCTAVE_CLI} --norc --quiet --no-history
              ${CMAKE_CURRENT_SOURCE_DIR}/octave/test_${t}.m
      WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  endforeach()
endif()

# The notebooks of examples/notebooks, stored without outputs, executed with
# nbclient (Debian's python3-nbclient, python3-ipykernel) against this build's
# package; any error or failed assert fails the test.
if(HYDROARC_BUILD_PYTHON)
  foreach(nb paper campaign)
    add_test(NAME notebooks.${nb}
      COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${CMAKE_BINARY_DIR}/python
              HYDROARC_BIN=$<TARGET_FILE:hydroarc_cli> MPLBACKEND=Agg
              PYDEVD_DISABLE_FILE_VALIDATION=1
              ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/notebooks/run_notebook.py
              ${PROJECT_SOURCE_DIR}/examples/notebooks/${nb}.ipynb 120
      WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  endforeach()
endif()

# Layering enforced by the build: a layer sees only the headers of the layers
# it links. The four probes must fail to compile, for exactly the header they
# reach for; the last (core's and model's headers through hydroarc::sim) must build.
foreach(probe core_includes_model:core:hydroarc/model/swing_cylinder.hpp
              model_includes_control:model:hydroarc/control/controller.hpp
              outputs_includes_eval:outputs:hydroarc/eval/tuning.hpp
              eval_includes_campaign:eval:hydroarc/campaign/engine.hpp)
  string(REPLACE ":" ";" parts ${probe})
  list(GET parts 0 name)
  list(GET parts 1 layer)
  list(GET parts 2 header)
  add_executable(layering_${name} EXCLUDE_FROM_ALL layering/${name}.cpp)
  target_link_libraries(layering_${name} PRIVATE hydroarc::${layer})
  add_test(NAME layering.${name}
    COMMAND bash -c "! out=$(\"$0\" --build \"$1\" --target \"$2\" 2>&1) && grep -q \"$3: No such file\" <<< \"$out\""
            ${CMAKE_COMMAND} ${CMAKE_BINARY_DIR} layering_${name} ${header})
endforeach()
add_executable(layering_sim_includes_both EXCLUDE_FROM_ALL layering/sim_includes_both.cpp)
target_link_libraries(layering_sim_includes_both PRIVATE hydroarc::sim)
add_test(NAME layering.sim_includes_both
  COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target layering_sim_includes_both)
set_tests_properties(layering.core_includes_model layering.model_includes_control
  layering.outputs_includes_eval layering.eval_includes_campaign
  layering.sim_includes_both PROPERTIES RESOURCE_LOCK build_tree)
