#pragma once
// A test hook: make one named place of the code fail on one rank, to check that a failure there
// neither hangs a distributed job nor leaves a half-written file (tests/reliability).
//
//   GRANRT_FAULT=<site>:<rank>[:<pass>]    e.g. GRANRT_FAULT=stokes.slab_solve:1:5
//
// fault_point(site) throws RunError("injected fault at <site> ...") on the given rank (the
// launcher's rank, launch.hpp; `*`: every rank) at its <pass>-th call there (default 1), and at
// no other call. Unset (every production run): one getenv at the first call, then nothing.
// Sites: "stokes.slab_solve" (TransverseFlow::solve_slab, before its collectives), "run.output"
// (the continuum's output of a recorded state, on the rank that writes), "h5.write_columns" (one
// rank's block of a cell field in a collective HDF5 file, h5_file.hpp: the error is agreed at close).
namespace granrt {

void fault_point(const char* site);

}  // namespace granrt
