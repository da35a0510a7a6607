#pragma once
/// \file frame_loop.h
/// The frame loop: sequence -> stamp -> simulate -> render -> write.

#include "run/job.h"
#include "run/reporter.h"

namespace inkplay::app {

/// Runs the whole job. Throws inkplay::Error on any failure, after which every
/// frame written before it is intact and no partial file is left.
void run_job(const Job& job, Reporter& reporter);

}  // namespace inkplay::app
