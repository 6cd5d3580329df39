# The application layer: run outputs, progress, tuning, comparison, thread pool.
# HDF5 (Debian's libhdf5, C API) writes timeseries.h5: linked here only, never
# by core or the C library.
find_package(HDF5 REQUIRED COMPONENTS C)
hydroarc_layer(app STATIC
  SOURCES io/output.cpp io/progress.cpp io/run_directory.cpp io/timeseries_writer.cpp io/hdf5_table.cpp eval/parallel.cpp eval/tuning.cpp eval/tuned_file.cpp
          eval/comparison.cpp eval/starting_gains.cpp eval/profiles.cpp campaign/spec.cpp campaign/spec_draw.cpp
          campaign/draw.cpp campaign/engine.cpp campaign/journal.cpp campaign/rows.cpp campaign/footprint.cpp campaign/aggregate.cpp campaign/robust_tuning.cpp
  LINK hydroarc::config Threads::Threads
  PRIVATE_LINK HDF5::HDF5 tomlplusplus::tomlplusplus)
# config's TOML helpers (toml_text.hpp: value display, quoting, syntax errors),
# shared with the campaign spec; private, never installed (they need toml++).
target_include_directories(hydroarc_app PRIVATE ${PROJECT_SOURCE_DIR}/src/config/shared)
