// SPDX-License-Identifier: MIT
/// \file
/// \brief Wet-bed dam break with a lifting gate (WC-MPS). Default: Janosi et al. (2004).
#include "apps/common/app_main.hpp"

#include "embedded_case.hpp"

int main(int argc, char** argv) {
    const wcmps::app::AppInfo info{
        "dambreak_wet", "WC-MPS dam break on a wet bed with a moving gate (Janosi 2004, ...).",
        wcmps::app::kEmbeddedCaseName, wcmps::app::kEmbeddedCaseDir, wcmps::app::kEmbeddedCaseText};
    return wcmps::app::app_main(info, argc, argv);
}
