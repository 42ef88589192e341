// SPDX-License-Identifier: MIT
/// \file
/// \brief The one registry of per-particle fields: name, SI unit, role.
///
/// Every per-particle array of the engine is listed here. The Morton sort permutes every
/// persistent field, the HDF5 writer writes every field marked for output, and a checkpoint
/// holds every persistent field, so adding a field here is all it takes for sorting, output and
/// restart to handle it.
#pragma once

#include <array>
#include <string_view>

namespace wcmps {

/// Real-valued per-particle fields.
enum class RealField : int {
    X,       ///< position x [m]
    Y,       ///< position y [m]
    U,       ///< velocity x [m/s]
    V,       ///< velocity y [m/s]
    P,       ///< pressure [Pa] (persistent: the implicit solvers start from the last step's)
    N,       ///< particle number density at the predicted positions n* [1] (every step)
    AxP,     ///< pressure acceleration x of the last corrector, -grad(p)_x / rho0 [m/s^2]
    AyP,     ///< pressure acceleration y of the last corrector [m/s^2]
    WallNx,  ///< wall-layer particles: outward unit normal of the wall (into the wall), x [1]
    WallNy,  ///< y component; 0 for fluid and dummies
    NuT,     ///< SPS eddy viscosity nu_t of the last step [m^2/s] (its gradient enters the next)
    NC,      ///< number density evolved by the continuity equation (remedies.pnd) [1]
    DivU,    ///< velocity divergence at t^n (diagnostic) [1/s]
    Rho,     ///< SPH density of IISPH (method.md §5 step 1) [kg/m^3]; 0 for the MPS methods
    // ---- scratch: valid only inside one step, never permuted, never checkpointed ----
    Xs,     ///< predicted position x* [m]
    Ys,     ///< predicted position y* [m]
    Us,     ///< predicted velocity u* [m/s]
    Vs,     ///< predicted velocity v* [m/s]
    PMin,   ///< neighbourhood minimum pressure p-hat [Pa]
    LapU,   ///< Laplacian of u [1/(m s)]
    LapV,   ///< Laplacian of v [1/(m s)]
    Dudx,   ///< velocity gradient du/dx [1/s]
    Shear,  ///< du/dy + dv/dx [1/s]
    Dvdy,   ///< dv/dy [1/s]
    AxS,    ///< SPS acceleration 2 S.grad(nu_t), x [m/s^2]
    AyS,    ///< SPS acceleration, y [m/s^2]
    DU,     ///< collision velocity change x [m/s]
    DV,     ///< collision velocity change y [m/s]
    GnX,    ///< number-density gradient x at r* [1/m]
    GnY,    ///< number-density gradient y at r* [1/m]
    Mxx,    ///< moment matrix of the corrected gradient [1]
    Mxy,    ///< (off-diagonal)
    Myy,    ///< (yy)
    DivS,   ///< divergence of u* at r* [1/s]
    Dsum,   ///< PND diffusion sum [1]
    NCs,    ///< continuity number density at the end of the step [1]
    AvX,    ///< acoustic viscosity sum x [m/s]
    AvY,    ///< acoustic viscosity sum y [m/s]
    KindR,  ///< the kind as a Real (0 fluid, 1 wall, 2 dummy; kernels/kinds.hpp): every sort [1]
    PoN,    ///< p / n of the pnd-weighted gradient (GradientExtras::p_over_n) [Pa]
    // IISPH (kernels/iisph.hpp, method.md §5)
    Vb,      ///< Akinci boundary volume [m^2]
    DiiX,    ///< d_ii x (d_ii p is a displacement) [m/Pa]
    DiiY,    ///< d_ii y [m/Pa]
    RhoAdv,  ///< density predicted from the advection velocity [kg/m^3]
    Aii,     ///< diagonal of the IISPH system [s^2/m^2]
    JSx,     ///< Jacobi sum S_i = sum_j d_ij p_j, x [m]
    JSy,     ///< y [m]
    JErr,    ///< predicted density error of the iterate [kg/m^3]
    PTmp,    ///< second pressure buffer of the Jacobi iteration [Pa]
    GncX,    ///< renormalised gradient of the continuity PND, x [1/m]
    GncY,    ///< y [1/m]
    Count
};

/// Integer per-particle fields.
enum class IntField : int {
    Kind,     ///< wcmps::Kind
    Id,       ///< original particle id (index at creation), stable across sorts
    Body,     ///< rigid body of wall/dummy particles: 0 tank, 1 gate; -1 for fluid
    Parent,   ///< dummies: original id of the wall-layer particle they take pressure from; else -1
    Surface,  ///< 1 if free-surface particle (n* < beta n0) in the last step, else 0
    Near,     ///< 1 if the collision step may concern the particle (scratch)
    Cell,     ///< rank of the particle's cell in the current cell list (scratch)
    Count
};

enum class FieldRole { Persistent, Derived, Scratch };
//  Persistent: carries state from step to step: permuted by the sort, checkpointed, output.
//  Derived:    recomputed every step from persistent fields, written to snapshots.
//  Scratch:    internal work arrays.

struct FieldInfo {
    std::string_view name;  ///< dataset name in HDF5
    std::string_view unit;  ///< SI unit written as an HDF5 attribute
    FieldRole role;
};

inline constexpr int kNumRealFields = static_cast<int>(RealField::Count);
inline constexpr int kNumIntFields = static_cast<int>(IntField::Count);

// clang-format off
inline constexpr std::array<FieldInfo, kNumRealFields> kRealFieldInfo{{
    {"x", "m", FieldRole::Persistent},
    {"y", "m", FieldRole::Persistent},
    {"u", "m/s", FieldRole::Persistent},
    {"v", "m/s", FieldRole::Persistent},
    {"p", "Pa", FieldRole::Persistent},
    {"n", "1", FieldRole::Derived},
    {"ax_p", "m/s^2", FieldRole::Persistent},
    {"ay_p", "m/s^2", FieldRole::Persistent},
    {"wall_nx", "1", FieldRole::Persistent},
    {"wall_ny", "1", FieldRole::Persistent},
    {"nu_t", "m^2/s", FieldRole::Persistent},
    {"n_continuity", "1", FieldRole::Persistent},
    {"div_u", "1/s", FieldRole::Derived},
    {"rho", "kg/m^3", FieldRole::Derived},
    {"x_star", "m", FieldRole::Scratch},
    {"y_star", "m", FieldRole::Scratch},
    {"u_star", "m/s", FieldRole::Scratch},
    {"v_star", "m/s", FieldRole::Scratch},
    {"p_min", "Pa", FieldRole::Scratch},
    {"lap_u", "1/(m s)", FieldRole::Scratch},
    {"lap_v", "1/(m s)", FieldRole::Scratch},
    {"du_dx", "1/s", FieldRole::Scratch},
    {"shear_rate", "1/s", FieldRole::Scratch},
    {"dv_dy", "1/s", FieldRole::Scratch},
    {"ax_sps", "m/s^2", FieldRole::Scratch},
    {"ay_sps", "m/s^2", FieldRole::Scratch},
    {"du_coll", "m/s", FieldRole::Scratch},
    {"dv_coll", "m/s", FieldRole::Scratch},
    {"grad_n_x", "1/m", FieldRole::Scratch},
    {"grad_n_y", "1/m", FieldRole::Scratch},
    {"m_xx", "1", FieldRole::Scratch},
    {"m_xy", "1", FieldRole::Scratch},
    {"m_yy", "1", FieldRole::Scratch},
    {"div_u_star", "1/s", FieldRole::Scratch},
    {"pnd_diffusion", "1", FieldRole::Scratch},
    {"n_continuity_star", "1", FieldRole::Scratch},
    {"av_x", "m/s", FieldRole::Scratch},
    {"av_y", "m/s", FieldRole::Scratch},
    {"kind_real", "1", FieldRole::Scratch},
    {"p_over_n", "Pa", FieldRole::Scratch},
    {"boundary_volume", "m^2", FieldRole::Scratch},
    {"d_ii_x", "m/Pa", FieldRole::Scratch},
    {"d_ii_y", "m/Pa", FieldRole::Scratch},
    {"rho_adv", "kg/m^3", FieldRole::Scratch},
    {"a_ii", "s^2/m^2", FieldRole::Scratch},
    {"jacobi_sx", "m", FieldRole::Scratch},
    {"jacobi_sy", "m", FieldRole::Scratch},
    {"jacobi_err", "kg/m^3", FieldRole::Scratch},
    {"p_tmp", "Pa", FieldRole::Scratch},
    {"grad_nc_x", "1/m", FieldRole::Scratch},
    {"grad_nc_y", "1/m", FieldRole::Scratch},
}};
// clang-format on

inline constexpr std::array<FieldInfo, kNumIntFields> kIntFieldInfo{{
    {"kind", "1", FieldRole::Persistent},
    {"id", "1", FieldRole::Persistent},
    {"body", "1", FieldRole::Persistent},
    {"parent", "1", FieldRole::Persistent},
    {"free_surface", "1", FieldRole::Derived},
    {"near", "1", FieldRole::Scratch},
    {"cell", "1", FieldRole::Scratch},
}};

constexpr const FieldInfo& info(RealField f) {
    return kRealFieldInfo[static_cast<int>(f)];
}
constexpr const FieldInfo& info(IntField f) {
    return kIntFieldInfo[static_cast<int>(f)];
}

}  // namespace wcmps
