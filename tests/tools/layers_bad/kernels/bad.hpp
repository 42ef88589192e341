// A kernel that includes the engine: tools/check_layers.py must refuse it.
#include "engine/simulation.hpp"
