#pragma once
// A fixture of the layer check (unit_layers_catches_upward): core/ including a layer above it.
#include "mps_sim/sim/stepper.hpp"
