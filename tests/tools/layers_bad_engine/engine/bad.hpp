// An engine file that includes the analysis (a layer above it): tools/check_layers.py must
// refuse it.
#include "engine/analysis/probes.hpp"
