/// @file
/// hyperarm/hyperarm.hpp — every public header of the library, for a single include.
///
///     #include <hyperarm/hyperarm.hpp>
///
/// The layers, each using only those above it: core (names, status, rules, quadrature, grid,
/// integrate, convergence, metrics, parallel), kernel (plant, goursat, kernels), observer (fredholm,
/// observer, spectrum), closed loop (control, closed_loop, modal), analysis (robustness, tuning).
/// The verification studies (hyperarm/verification.hpp, hyperarm::verification) and the
/// configuration loader (hyperarm/config/, hyperarm::config) are libraries of their own.
#pragma once

#include "hyperarm/names.hpp"
#include "hyperarm/fields.hpp"
#include "hyperarm/status.hpp"
#include "hyperarm/rules.hpp"
#include "hyperarm/quadrature.hpp"
#include "hyperarm/grid.hpp"
#include "hyperarm/integrate.hpp"
#include "hyperarm/convergence.hpp"
#include "hyperarm/metrics.hpp"
#include "hyperarm/parallel.hpp"
#include "hyperarm/plant.hpp"
#include "hyperarm/taper.hpp"
#include "hyperarm/equilibrium.hpp"
#include "hyperarm/goursat.hpp"
#include "hyperarm/kernels.hpp"
#include "hyperarm/fredholm.hpp"
#include "hyperarm/observer.hpp"
#include "hyperarm/tapered.hpp"
#include "hyperarm/spectrum.hpp"
#include "hyperarm/control.hpp"
#include "hyperarm/closed_loop.hpp"
#include "hyperarm/set_point.hpp"
#include "hyperarm/schedule.hpp"
#include "hyperarm/modal.hpp"
#include "hyperarm/arm.hpp"
#include "hyperarm/coupled.hpp"
#include "hyperarm/environment.hpp"
#include "hyperarm/export.hpp"
#include "hyperarm/robustness.hpp"
#include "hyperarm/tuning.hpp"
#include "hyperarm/studies.hpp"
#include "hyperarm/rod.hpp"
#include "hyperarm/rod_validity.hpp"
#include "hyperarm/version.hpp"
