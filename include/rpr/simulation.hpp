/// \file simulation.hpp
/// \brief Umbrella header of the simulation layer on SUNDIALS CVODE: the whole library (rpr/rpr.hpp, with the
/// fixed-step rpr::FixedStepSimulator) and rpr::Simulator, which adds CVODE BDF and Adams (CMake target
/// rpr::simulation; docs/simulation.md).
#pragma once

#include "rpr/rpr.hpp"
#include "rpr/simulation/cvode/simulator.hpp"
