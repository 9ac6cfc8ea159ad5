/// \file rpr.hpp
/// \brief Umbrella header: closed-form kinematics and dynamics of the three R-P-R manipulator schemes.
#pragma once

#include "rpr/version.hpp"
#include "rpr/types.hpp"
#include "rpr/errors.hpp"
#include "rpr/parameters.hpp"
#include "rpr/validation.hpp"
#include "rpr/presets.hpp"
#include "rpr/scheme.hpp"
#include "rpr/trig.hpp"
#include "rpr/model.hpp"
#include "rpr/dispatch.hpp"
#include "rpr/kinematics.hpp"
#include "rpr/jacobian.hpp"
#include "rpr/mass_matrix.hpp"
#include "rpr/coriolis.hpp"
#include "rpr/gravity.hpp"
#include "rpr/friction.hpp"
#include "rpr/inverse_dynamics.hpp"
#include "rpr/forward_dynamics.hpp"
#include "rpr/energy.hpp"
