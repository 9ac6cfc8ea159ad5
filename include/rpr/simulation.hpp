/// \file simulation.hpp
/// \brief Umbrella header of the simulation layer on SUNDIALS CVODE: rpr::Simulator, which adds CVODE BDF and Adams
/// (CMake target rpr::simulation; docs/simulation.md), over the layer it builds on (the fixed-step
/// rpr::FixedStepSimulator, the options and results). The models and algorithms are rpr/rpr.hpp, included beside it.
#pragma once

#include "rpr/simulation/cvode/simulator.hpp"
