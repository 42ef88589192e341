// SPDX-License-Identifier: MIT
#include "engine/driver/restart.hpp"

#include "engine/case/loader.hpp"
#include "engine/scene/scene.hpp"

#include <bit>
#include <cmath>
#include <sstream>
#include <unordered_map>

namespace wcmps {

namespace {

/// The first line in which two texts differ (for the restart refusal).
std::string first_difference(const std::string& a, const std::string& b) {
    std::istringstream ia(a), ib(b);
    std::string la, lb;
    while (true) {
        const bool ga = static_cast<bool>(std::getline(ia, la));
        const bool gb = static_cast<bool>(std::getline(ib, lb));
        if (!ga && !gb) return "";
        if (!ga) la = "(nothing)";
        if (!gb) lb = "(nothing)";
        if (la != lb || !ga || !gb) return "checkpoint '" + la + "', this run '" + lb + "'";
    }
}

/// A particle's identity in a scene: what it is and where the scene put it at t = 0. Built
/// from the same lattice formulas, a particle of both scenes has bit-identical coordinates.
struct Place {
    std::uint64_t x, y;
    std::int32_t fluid, body;
    bool operator==(const Place&) const = default;
};
struct PlaceHash {
    std::size_t operator()(const Place& p) const {
        return std::hash<std::uint64_t>()(p.x * 0x9E3779B97F4A7C15ull ^ p.y) ^
               static_cast<std::size_t>(p.body * 31 + p.fluid);
    }
};
Place place_of(const ParticleStore& s, Index i) {
    return {std::bit_cast<std::uint64_t>(s.data(RealField::X)[i]),
            std::bit_cast<std::uint64_t>(s.data(RealField::Y)[i]),
            s.data(IntField::Kind)[i] == kFluid ? 1 : 0, s.data(IntField::Body)[i]};
}

/// Index by particle id of a store (-1: absent).
std::vector<Index> by_id(const ParticleStore& s) {
    const std::int32_t* id = s.data(IntField::Id);
    std::int32_t max_id = -1;
    for (Index i = 0; i < s.size(); ++i)
        max_id = std::max(max_id, id[i]);
    std::vector<Index> at(static_cast<std::size_t>(max_id + 1), -1);
    for (Index i = 0; i < s.size(); ++i)
        at[static_cast<std::size_t>(id[i])] = i;
    return at;
}

/// Copies every non-scratch field of particle j of `src` to the end of `dst`.
void append_copy(ParticleStore& dst, const ParticleStore& src, Index j) {
    const Index i = dst.append(Kind::Fluid, 0, 0, -1);
    for (int f = 0; f < kNumRealFields; ++f)
        if (kRealFieldInfo[f].role != FieldRole::Scratch)
            dst.data(static_cast<RealField>(f))[i] = src.data(static_cast<RealField>(f))[j];
    for (int f = 0; f < kNumIntFields; ++f)
        if (kIntFieldInfo[f].role != FieldRole::Scratch)
            dst.data(static_cast<IntField>(f))[i] = src.data(static_cast<IntField>(f))[j];
}

/// The checkpoint's particles in the scene of `sim` (a longer channel), and its state with the
/// particle ids of that scene.
void restore_into_longer_channel(Simulation& sim, const RestartSource& r) {
    const Derived& d = sim.derived();
    // The scene the checkpoint's run started from, for each old id's initial place.
    CaseConfig oc = r.original;
    if (oc.method != Method::Wcmps) oc.hydrostatic_init = false;  // as Simulation::derive
    ParticleStore old0;
    build_scene(oc, d.re, d.stiffness, d.kappa, old0);
    const ParticleStore& now = sim.particles();  // the longer scene at t = 0
    std::unordered_map<Place, std::int32_t, PlaceHash> new_id;
    for (Index i = 0; i < now.size(); ++i)
        new_id.emplace(place_of(now, i), now.data(IntField::Id)[i]);
    // old id -> new id (-1: no place in the longer scene, the old cut's end wall).
    std::vector<std::int32_t> map(static_cast<std::size_t>(old0.size()), -1);
    std::vector<char> accounted(static_cast<std::size_t>(now.size()), 0);
    for (Index i = 0; i < old0.size(); ++i) {
        const auto it = new_id.find(place_of(old0, i));
        if (it == new_id.end()) continue;
        map[static_cast<std::size_t>(old0.data(IntField::Id)[i])] = it->second;
        accounted[static_cast<std::size_t>(it->second)] = 1;
    }
    const std::vector<Index> now_at = by_id(now);
    const ParticleStore& ck = r.ck.particles;
    ParticleStore out;
    // The checkpoint's particles in its order (the sort is stable, so the neighbours of every
    // particle are summed in the order of the uninterrupted run), with the longer scene's ids;
    // a boundary particle takes that scene's description of it (kind, parent, normal).
    for (Index j = 0; j < ck.size(); ++j) {
        const std::int32_t oid = ck.data(IntField::Id)[j];
        if (oid < 0 || static_cast<std::size_t>(oid) >= map.size())
            throw CaseError("--restart " + r.path + ": particle id " + std::to_string(oid) +
                            " does not belong to the checkpoint's scene");
        const std::int32_t nid = map[static_cast<std::size_t>(oid)];
        if (nid < 0) continue;
        append_copy(out, ck, j);
        const Index k = out.size() - 1;
        const Index src = now_at[static_cast<std::size_t>(nid)];
        out.data(IntField::Id)[k] = nid;
        if (ck.data(IntField::Kind)[j] != kFluid) {
            out.data(IntField::Kind)[k] = now.data(IntField::Kind)[src];
            out.data(IntField::Parent)[k] = now.data(IntField::Parent)[src];
            out.data(RealField::WallNx)[k] = now.data(RealField::WallNx)[src];
            out.data(RealField::WallNy)[k] = now.data(RealField::WallNy)[src];
        }
    }
    // The channel beyond the old cut: the longer scene's particles that the old one did not
    // have, at rest as at t = 0.
    for (Index i = 0; i < now.size(); ++i)
        if (!accounted[static_cast<std::size_t>(now.data(IntField::Id)[i])])
            append_copy(out, now, i);
    nlohmann::json st = nlohmann::json::parse(r.ck.sim_state);
    Index fluid = 0;
    for (Index i = 0; i < out.size(); ++i)
        fluid += out.data(IntField::Kind)[i] == kFluid ? 1 : 0;
    st["fluid"] = fluid;
    for (auto& e : st.at("lost")) {
        const auto oid = e[0].get<std::int32_t>();
        if (oid >= 0 && static_cast<std::size_t>(oid) < map.size())
            e[0] = map[static_cast<std::size_t>(oid)];
    }
    sim.restore_state(out, st.dump());
}

}  // namespace

RestartSource read_restart(const std::string& path, const CaseConfig& cfg) {
    RestartSource r;
    r.path = path;
    try {
        r.ck = io::read_checkpoint(path);
    } catch (const io::CheckpointError& e) {
        throw CaseError(std::string("--restart: ") + e.what());
    }
    r.original = load_case_text(r.ck.case_toml, "<checkpoint " + path + ">", r.ck.case_dir);
    const std::string a = restart_signature(r.original), b = restart_signature(cfg);
    if (a != b)
        throw CaseError("--restart: " + path + " is a checkpoint of another case ('" +
                        r.ck.case_name +
                        "') or of other settings; first difference: " + first_difference(a, b) +
                        " (a restart may change only time.end, case.description and the "
                        "[output], [reference] and [oscillation] keys)");
    if (cfg.t_end < r.ck.time * (1 - 1e-12)) {
        std::ostringstream os;
        os << "--restart: time.end = " << cfg.t_end << " s lies before the checkpoint's time "
           << r.ck.time << " s (step " << r.ck.step
           << "): a restart continues a run, so time.end must be at least " << r.ck.time << " s";
        throw CaseError(os.str());
    }
    r.run_state = nlohmann::json::parse(r.ck.run_state);
    return r;
}

bool restore_from_checkpoint(Simulation& sim, const RestartSource& r) {
    const SceneInfo before = scene_extent(r.original, sim.derived().re);
    const bool longer = sim.derived().scene.length != before.length;
    try {
        if (longer)
            restore_into_longer_channel(sim, r);
        else
            sim.restore_state(r.ck.particles, r.ck.sim_state);
    } catch (const CaseError&) {
        throw;
    } catch (const std::exception& e) {
        throw CaseError("--restart " + r.path + ": " + e.what());
    }
    return longer;
}

}  // namespace wcmps
