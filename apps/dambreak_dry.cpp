// SPDX-License-Identifier: MIT
/// \file
/// \brief Dry-bed dam break with WC-MPS. Default: Zhou et al. (1999), cases/zhou_1999.
#include "apps/common/app_main.hpp"

#include "embedded_case.hpp"

int main(int argc, char** argv) {
    const wcmps::app::AppInfo info{
        "dambreak_dry", "WC-MPS dam break on a dry bed (Zhou 1999, Martin & Moyce 1952, ...).",
        wcmps::app::kEmbeddedCaseName, wcmps::app::kEmbeddedCaseDir, wcmps::app::kEmbeddedCaseText};
    return wcmps::app::app_main(info, argc, argv);
}
