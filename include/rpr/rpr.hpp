/// \file rpr.hpp
/// \brief Umbrella header: closed-form kinematics and dynamics of the R-P-R manipulator schemes, in the order of the
/// layers (docs/architecture.md). Needs only Eigen; the CVODE simulator is added by rpr/simulation.hpp.
#pragma once

#include "rpr/core/errors.hpp"
#include "rpr/core/format.hpp"
#include "rpr/core/scalar.hpp"
#include "rpr/core/types.hpp"
#include "rpr/core/version.hpp"

#include "rpr/math/axes.hpp"
#include "rpr/math/lanes.hpp"
#include "rpr/math/symmetric3.hpp"
#include "rpr/math/trig.hpp"

#include "rpr/model/coefficients.hpp"
#include "rpr/model/model.hpp"
#include "rpr/model/parameters.hpp"
#include "rpr/model/presets.hpp"
#include "rpr/model/validation.hpp"

#include "rpr/schemes/registry.hpp"

#include "rpr/algorithm/coriolis.hpp"
#include "rpr/algorithm/derivatives.hpp"
#include "rpr/algorithm/energy.hpp"
#include "rpr/algorithm/forward_dynamics.hpp"
#include "rpr/algorithm/friction.hpp"
#include "rpr/algorithm/gravity.hpp"
#include "rpr/algorithm/inverse_dynamics.hpp"
#include "rpr/algorithm/inverse_kinematics.hpp"
#include "rpr/algorithm/jacobian.hpp"
#include "rpr/algorithm/kinematics.hpp"
#include "rpr/algorithm/mass_matrix.hpp"
#include "rpr/algorithm/regressor.hpp"

#include "rpr/batch/batch.hpp"
