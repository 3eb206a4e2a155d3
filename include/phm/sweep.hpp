// phm::sweep — parameter sweeps over the pipeline and fleet scoring, on threads or MPI ranks,
// resumable, results byte-identical for any executor (docs/sweep.md).
//
// design.hpp: the "phm.sweep" document (grid, points, random, Latin hypercube) and dotted-path
// overrides of "phm.pipeline"; run.hpp: points, the Executor concept, ThreadExecutor and
// run_sweep; fleet.hpp: a fitted indicator mapped over many units' files; mpi.hpp: MpiExecutor
// (library phm::phm_mpi, built only when MPI is found).
#ifndef PHM_SWEEP_HPP
#define PHM_SWEEP_HPP

#include <phm/sweep/design.hpp>
#include <phm/sweep/fleet.hpp>
#include <phm/sweep/mpi_module.hpp>
#include <phm/sweep/run.hpp>

#endif  // PHM_SWEEP_HPP
