// SPDX-License-Identifier: MIT
#include "engine/io/snapshot_writer.hpp"

#include "engine/io/atomic_file.hpp"
#include "engine/io/hdf5_handle.hpp"

#include <hdf5.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace wcmps::io {

namespace {
void check(herr_t status, const std::string& what) {
    if (status < 0) throw OutputError("HDF5: cannot write " + what + ": " + std::strerror(errno));
}
hid_t checked(hid_t id, const std::string& what) {
    if (id < 0) throw std::runtime_error("HDF5: " + what);
    return id;
}

void string_attribute(hid_t obj, const char* name, const std::string& value) {
    Handle type(checked(H5Tcopy(H5T_C_S1), "type"), H5Tclose);
    check(H5Tset_size(type, value.size() + 1), "string size");
    Handle space(checked(H5Screate(H5S_SCALAR), "space"), H5Sclose);
    Handle attr(checked(H5Acreate2(obj, name, type, space, H5P_DEFAULT, H5P_DEFAULT), name),
                H5Aclose);
    check(H5Awrite(attr, type, value.c_str()), name);
}

template <class T>
void scalar_attribute(hid_t obj, const char* name, hid_t type, T value) {
    Handle space(checked(H5Screate(H5S_SCALAR), "space"), H5Sclose);
    Handle attr(checked(H5Acreate2(obj, name, type, space, H5P_DEFAULT, H5P_DEFAULT), name),
                H5Aclose);
    check(H5Awrite(attr, type, &value), name);
}

void dataset(hid_t file, const std::string& name, hid_t mem_type, hid_t file_type, const void* data,
             hsize_t n, hsize_t cols, const std::string& unit, const std::string& what) {
    const hsize_t dims[2] = {n, cols};
    Handle space(checked(H5Screate_simple(cols > 1 ? 2 : 1, dims, nullptr), "space"), H5Sclose);
    Handle ds(checked(H5Dcreate2(file, name.c_str(), file_type, space, H5P_DEFAULT, H5P_DEFAULT,
                                 H5P_DEFAULT),
                      name),
              H5Dclose);
    if (n > 0) check(H5Dwrite(ds, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), name);
    string_attribute(ds, "units", unit);
    if (!what.empty()) string_attribute(ds, "description", what);
}
}  // namespace

void skip_hdf5_exit_cleanup() {
    H5dont_atexit();
}

RealFieldMask all_output_fields() {
    RealFieldMask m{};
    for (int f = 0; f < kNumRealFields; ++f)
        m[static_cast<std::size_t>(f)] = kRealFieldInfo[f].role != FieldRole::Scratch;
    return m;
}

void write_snapshot(const std::string& path, const ParticleStore& s, double time, long step,
                    const RealFieldMask& fields) {
    const QuietHdf5Errors quiet;
    const std::string tmp = path + ".tmp";
    {
        Handle file(H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose);
        if (!file.valid()) throw OutputError("cannot create " + tmp + ": " + std::strerror(errno));
        scalar_attribute(file, "time_s", H5T_NATIVE_DOUBLE, time);
        scalar_attribute(file, "step", H5T_NATIVE_LONG, step);
        scalar_attribute(file, "count", H5T_NATIVE_INT, static_cast<int>(s.size()));
        string_attribute(file, "engine", "wcmps");
        const auto n = static_cast<hsize_t>(s.size());
        for (int f = 0; f < kNumRealFields; ++f) {
            const FieldInfo& fi = kRealFieldInfo[f];
            if (fi.role == FieldRole::Scratch || !fields[static_cast<std::size_t>(f)]) continue;
            dataset(file, std::string(fi.name), H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE,
                    s.data(static_cast<RealField>(f)), n, 1, std::string(fi.unit), "");
        }
        for (int f = 0; f < kNumIntFields; ++f) {
            const FieldInfo& fi = kIntFieldInfo[f];
            if (fi.role == FieldRole::Scratch) continue;
            dataset(file, std::string(fi.name), H5T_NATIVE_INT32, H5T_STD_I32LE,
                    s.data(static_cast<IntField>(f)), n, 1, std::string(fi.unit),
                    fi.name == "kind" ? "0 fluid, 1 wall, 2 dummy" : "");
        }
        // Points (x, y, 0) for ParaView.
        std::vector<double> xyz(static_cast<std::size_t>(n) * 3);
        const Real* x = s.data(RealField::X);
        const Real* y = s.data(RealField::Y);
        for (hsize_t i = 0; i < n; ++i) {
            xyz[3 * i] = x[i];
            xyz[3 * i + 1] = y[i];
            xyz[3 * i + 2] = 0;
        }
        dataset(file, "points", H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, xyz.data(), n, 3, "m",
                "particle positions (x, y, 0) for visualisation");
        if (H5Fflush(file, H5F_SCOPE_GLOBAL) < 0)
            throw OutputError("cannot write " + tmp + ": " + std::strerror(errno));
    }
    std::filesystem::rename(tmp, path);
}

void write_xdmf(const std::string& path, const std::vector<SnapshotEntry>& entries,
                const RealFieldMask& fields) {
    std::ostringstream os;
    os.precision(10);
    os << "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n<Domain>\n"
       << "<Grid Name=\"particles\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
    for (const SnapshotEntry& e : entries) {
        os << "  <Grid Name=\"step_" << e.step << "\" GridType=\"Uniform\">\n"
           << "    <Time Value=\"" << e.time << "\"/>\n"
           << "    <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << e.count
           << "\" NodesPerElement=\"1\"/>\n"
           << "    <Geometry GeometryType=\"XYZ\">\n"
           << "      <DataItem Dimensions=\"" << e.count
           << " 3\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">" << e.file
           << ":/points</DataItem>\n    </Geometry>\n";
        for (int f = 0; f < kNumRealFields; ++f) {
            const FieldInfo& fi = kRealFieldInfo[f];
            if (fi.role == FieldRole::Scratch || !fields[static_cast<std::size_t>(f)]) continue;
            os << "    <Attribute Name=\"" << fi.name << " [" << fi.unit
               << "]\" AttributeType=\"Scalar\" Center=\"Node\">\n      <DataItem Dimensions=\""
               << e.count << "\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">" << e.file
               << ":/" << fi.name << "</DataItem>\n    </Attribute>\n";
        }
        for (int f = 0; f < kNumIntFields; ++f) {
            const FieldInfo& fi = kIntFieldInfo[f];
            if (fi.role == FieldRole::Scratch) continue;
            os << "    <Attribute Name=\"" << fi.name
               << "\" AttributeType=\"Scalar\" Center=\"Node\">\n      <DataItem Dimensions=\""
               << e.count << "\" NumberType=\"Int\" Precision=\"4\" Format=\"HDF\">" << e.file
               << ":/" << fi.name << "</DataItem>\n    </Attribute>\n";
        }
        os << "  </Grid>\n";
    }
    os << "</Grid>\n</Domain>\n</Xdmf>\n";
    const std::string tmp = path + ".tmp";
    {
        std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
        out << os.str();
        out.flush();
        if (!out) throw OutputError("cannot write " + tmp + ": " + std::strerror(errno));
    }
    std::filesystem::rename(tmp, path);
}

std::vector<double> read_snapshot_field(const std::string& path, const std::string& name) {
    Handle file(checked(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), "cannot open " + path),
                H5Fclose);
    Handle ds(checked(H5Dopen2(file, name.c_str(), H5P_DEFAULT), "no dataset " + name), H5Dclose);
    Handle space(checked(H5Dget_space(ds), "space"), H5Sclose);
    const auto n = static_cast<std::size_t>(H5Sget_simple_extent_npoints(space));
    std::vector<double> out(n);
    if (n > 0)
        check(H5Dread(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()), name);
    return out;
}

double read_snapshot_attribute(const std::string& path, const std::string& name) {
    Handle file(checked(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), "cannot open " + path),
                H5Fclose);
    Handle attr(checked(H5Aopen(file, name.c_str(), H5P_DEFAULT), "no attribute " + name),
                H5Aclose);
    double v = 0;
    check(H5Aread(attr, H5T_NATIVE_DOUBLE, &v), name);
    return v;
}

}  // namespace wcmps::io
