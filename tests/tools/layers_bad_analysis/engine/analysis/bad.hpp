// An analysis file that includes the driver (a layer above it): tools/check_layers.py must
// refuse it.
#include "engine/driver/run.hpp"
