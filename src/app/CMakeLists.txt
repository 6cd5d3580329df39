# The application layers, one folder and one target each (a target sees only
# the headers of the targets it links, so an upward include does not compile):
#   hydroarc::outputs   io/: run directories, the time-series writers, progress,
#                       stop signals, HDF5 tables (libhdf5 linked here only)
#   hydroarc::eval      eval/: the thread pool, the tuner and its tuned files,
#                       profiles, compare
#   hydroarc::campaign  campaign/: specs, draws, the engine and its journal,
#                       aggregates, robust tuning
#   hydroarc_campaign_mpi  the engine across MPI ranks (the CLI only, with MPI)
#   hydroarc::app       all of the above (what the CLI, the bindings and the tests link)
add_subdirectory(io)
add_subdirectory(eval)
add_subdirectory(campaign)
add_library(hydroarc_app INTERFACE)
target_link_libraries(hydroarc_app INTERFACE hydroarc::campaign)
add_library(hydroarc::app ALIAS hydroarc_app)
set_target_properties(hydroarc_app PROPERTIES EXPORT_NAME app)
