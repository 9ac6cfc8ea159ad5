/// \file simulation.hpp
/// \brief Umbrella header of the simulation layer: the whole library (rpr/rpr.hpp) and the forward-dynamics
/// Simulator on SUNDIALS CVODE (CMake target rpr::simulation; docs/simulation.md).
#pragma once

#include "rpr/rpr.hpp"
#include "rpr/simulation/cvode/simulator.hpp"
