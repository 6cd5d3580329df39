# Run outputs: HDF5 (Debian's libhdf5, C API) writes timeseries.h5 and runs.h5:
# linked here only, never by core or the C library.
find_package(HDF5 REQUIRED COMPONENTS C)
hydroarc_layer(outputs STATIC
  SOURCES output.cpp progress.cpp run_directory.cpp timeseries_writer.cpp hdf5_table.cpp
  LINK hydroarc::config Threads::Threads
  PRIVATE_LINK HDF5::HDF5)
