#pragma once
// The campaign engine across MPI ranks (OpenMPI; built into the CLI only when
// CMake finds MPI, HYDROARC_WITH_MPI; never in the library layers). Under
// `mpirun -np K hydroarc campaign ...`:
//  - every rank loads the spec and plans the campaign; the plans' hashes must
//    agree (a rank that sees other files aborts the job);
//  - rank 0 is the coordinator: it alone holds the lock, the journal and the
//    final files; its main thread answers requests, its --threads workers take
//    items like the threads-only engine;
//  - every other rank runs --threads workers fed from a local queue that its
//    main thread refills by asking rank 0 for a small chunk of item indices
//    (dynamic load balancing: runs differ in length); the request carries the
//    rows finished since the last one, as their serialized lines;
//  - a row is the same bits whichever rank computes it, so runs.csv is the same
//    for any ranks x threads. A stop signal ends the dispatching on every rank;
//    the rows done are in rank 0's journal and --resume completes them. A rank
//    that dies takes the job down (mpirun aborts it); --resume then continues.
// This header needs no mpi.h.

#include <functional>

#include "hydroarc/campaign/engine.hpp"

namespace hydroarc {

/// Whether this process was started by mpirun/mpiexec (OpenMPI's or PMI's
/// environment). Outside of it the CLI never calls MPI_Init.
bool launchedUnderMpi();

/// Runs the campaign over the ranks (MPI_Init here, MPI_Finalize at the end).
/// `plan` is called on every rank; errors are printed by rank 0 as the CLI
/// prints them; `on_plan` (if given) sees the plan on rank 0 only (the CLI's
/// warnings, said once, not once a rank). Returns the process's exit code (0,
/// 1, 2 or 128 + signal).
int runCampaignMpi(const std::function<CampaignPlan()>& plan, const CampaignOptions& opt,
                   const std::function<void(const CampaignPlan&)>& on_plan = {});

}  // namespace hydroarc
