# Monte Carlo campaigns: the spec (TOML, with config's private TOML helpers),
# draws, the engine and its journal, aggregates, robust tuning.
hydroarc_layer(campaign STATIC
  SOURCES spec.cpp spec_draw.cpp draw.cpp engine.cpp journal.cpp rows.cpp footprint.cpp
          aggregate.cpp robust_tuning.cpp
  LINK hydroarc::eval
  PRIVATE_LINK tomlplusplus::tomlplusplus)
# config's TOML helpers (toml_text.hpp: value display, quoting, syntax errors),
# shared with the campaign spec; private, never installed (they need toml++).
target_include_directories(hydroarc_campaign PRIVATE ${PROJECT_SOURCE_DIR}/src/config/shared)
# The engine across MPI ranks (OpenMPI from Debian), for the CLI only: MPI_Init
# is never linked into a library layer, the bindings or the tests.
if(HYDROARC_WITH_MPI)
  add_library(hydroarc_campaign_mpi STATIC mpi_backend.cpp)
  target_link_libraries(hydroarc_campaign_mpi PUBLIC hydroarc::campaign MPI::MPI_CXX)
  target_compile_options(hydroarc_campaign_mpi PRIVATE ${HYDROARC_WARNINGS})
endif()
