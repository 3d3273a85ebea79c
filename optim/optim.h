#pragma once
// rfekit::optim — drive parameterisations and derivative-free optimisers (knows nothing of cranes).

#include "optim/cubic_spline.h"
#include "optim/drive_function.h"
#include "optim/drive_parameterisation.h"
#include "optim/hooke_jeeves.h"
#include "optim/linear_elimination.h"
#include "optim/minimizer.h"
#include "optim/minimizer_registry.h"
#include "optim/multi_start.h"
#include "optim/nlopt_minimizer.h"
#include "optim/nodal_layout.h"
#include "optim/problem.h"
#include "optim/summary.h"
#include "optim/three_phase_layout.h"
#include "optim/thread_pool.h"
#include "optim/uniform_layout.h"
