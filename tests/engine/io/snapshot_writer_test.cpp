// SPDX-License-Identifier: MIT
#include "engine/io/snapshot_writer.hpp"

#include <gtest/gtest.h>
#include <hdf5.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <unistd.h>

namespace wcmps::io {

namespace {
std::filesystem::path tmpdir() {
    auto p = std::filesystem::temp_directory_path() / ("wcmps_snap_" + std::to_string(getpid()));
    std::filesystem::create_directories(p);
    return p;
}

std::string unit_attribute(const std::string& file, const std::string& ds) {
    const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    const hid_t d = H5Dopen2(f, ds.c_str(), H5P_DEFAULT);
    const hid_t a = H5Aopen(d, "units", H5P_DEFAULT);
    const hid_t t = H5Aget_type(a);
    std::string s(H5Tget_size(t), '\0');
    H5Aread(a, t, s.data());
    H5Tclose(t);
    H5Aclose(a);
    H5Dclose(d);
    H5Fclose(f);
    return s.c_str();
}
}  // namespace

TEST(Snapshot, RoundTripsFieldsWithUnitsTimeAndStep) {
    const auto dir = tmpdir();
    ParticleStore s;
    for (int i = 0; i < 5; ++i) {
        s.append(Kind::Fluid, 0.1 * i, 0.2 * i, -1);
        s.data(RealField::P)[i] = 100.0 * i;
    }
    const std::string file = (dir / "a.h5").string();
    write_snapshot(file, s, 0.125, 42);
    EXPECT_FALSE(std::filesystem::exists(file + ".tmp"));
    EXPECT_EQ(read_snapshot_field(file, "p"), (std::vector<double>{0, 100, 200, 300, 400}));
    EXPECT_EQ(read_snapshot_field(file, "x")[3], 0.1 * 3);
    EXPECT_DOUBLE_EQ(read_snapshot_attribute(file, "time_s"), 0.125);
    EXPECT_DOUBLE_EQ(read_snapshot_attribute(file, "step"), 42);
    EXPECT_EQ(unit_attribute(file, "p"), "Pa");
    EXPECT_EQ(unit_attribute(file, "u"), "m/s");
    EXPECT_EQ(unit_attribute(file, "points"), "m");
    std::filesystem::remove_all(dir);
}

TEST(Snapshot, XdmfListsEverySnapshotAsATimeSeries) {
    const auto dir = tmpdir();
    std::vector<SnapshotEntry> e{{"snapshots/snap_00000.h5", 0.0, 0, 10},
                                 {"snapshots/snap_00001.h5", 0.05, 100, 10}};
    write_xdmf((dir / "p.xdmf").string(), e);
    std::ifstream in(dir / "p.xdmf");
    std::stringstream ss;
    ss << in.rdbuf();
    const std::string x = ss.str();
    EXPECT_NE(x.find("CollectionType=\"Temporal\""), std::string::npos);
    EXPECT_NE(x.find("<Time Value=\"0.05\"/>"), std::string::npos);
    EXPECT_NE(x.find("snapshots/snap_00001.h5:/points"), std::string::npos);
    EXPECT_NE(x.find("p [Pa]"), std::string::npos);
    std::filesystem::remove_all(dir);
}

}  // namespace wcmps::io
