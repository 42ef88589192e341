// SPDX-License-Identifier: MIT
#include "engine/io/checkpoint.hpp"

#include "engine/io/hdf5_handle.hpp"

#include <hdf5.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <vector>

namespace wcmps::io {

namespace {

[[noreturn]] void fail(const std::string& path, const std::string& what) {
    throw CheckpointError("checkpoint " + path + ": " + what);
}

/// The field layout: every non-scratch field name in registry order. A checkpoint written
/// with another layout cannot be restored field by field.
std::string layout() {
    std::string s;
    for (const FieldInfo& f : kRealFieldInfo)
        if (f.role != FieldRole::Scratch) s += std::string(f.name) + ";";
    s += "|";
    for (const FieldInfo& f : kIntFieldInfo)
        if (f.role != FieldRole::Scratch) s += std::string(f.name) + ";";
    return s;
}

void put_string(hid_t obj, const char* name, const std::string& value, const std::string& path) {
    // Variable-length strings: the case text and the JSON state may be megabytes.
    Handle type(H5Tcopy(H5T_C_S1), H5Tclose);
    if (!type.valid() || H5Tset_size(type, H5T_VARIABLE) < 0) fail(path, "string type");
    Handle space(H5Screate(H5S_SCALAR), H5Sclose);
    Handle ds(H5Dcreate2(obj, name, type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Dclose);
    const char* p = value.c_str();
    if (!ds.valid() || H5Dwrite(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, &p) < 0)
        fail(path, std::string("cannot write ") + name);
}

std::string get_string(hid_t obj, const char* name, const std::string& path) {
    if (H5Lexists(obj, name, H5P_DEFAULT) <= 0) fail(path, std::string("no ") + name);
    Handle ds(H5Dopen2(obj, name, H5P_DEFAULT), H5Dclose);
    Handle type(H5Tcopy(H5T_C_S1), H5Tclose);
    H5Tset_size(type, H5T_VARIABLE);
    char* p = nullptr;
    if (!ds.valid() || H5Dread(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, &p) < 0 || !p)
        fail(path, std::string("cannot read ") + name);
    std::string s(p);
    Handle space(H5Dget_space(ds), H5Sclose);
    H5Dvlen_reclaim(type, space, H5P_DEFAULT, &p);
    return s;
}

template <class T>
void put_scalar(hid_t obj, const char* name, hid_t type, T v, const std::string& path) {
    Handle space(H5Screate(H5S_SCALAR), H5Sclose);
    Handle a(H5Acreate2(obj, name, type, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
    if (!a.valid() || H5Awrite(a, type, &v) < 0) fail(path, std::string("cannot write ") + name);
}

template <class T>
T get_scalar(hid_t obj, const char* name, hid_t type, const std::string& path) {
    if (H5Aexists(obj, name) <= 0) fail(path, std::string("no attribute ") + name);
    Handle a(H5Aopen(obj, name, H5P_DEFAULT), H5Aclose);
    T v{};
    if (!a.valid() || H5Aread(a, type, &v) < 0) fail(path, std::string("cannot read ") + name);
    return v;
}

void put_array(hid_t file, const std::string& name, hid_t mem, hid_t ftype, const void* data,
               hsize_t n, const std::string& path) {
    Handle space(H5Screate_simple(1, &n, nullptr), H5Sclose);
    Handle ds(H5Dcreate2(file, name.c_str(), ftype, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
              H5Dclose);
    if (!ds.valid() || (n > 0 && H5Dwrite(ds, mem, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0))
        fail(path, "cannot write field " + name);
}

void get_array(hid_t file, const std::string& name, hid_t mem, void* data, hsize_t n,
               const std::string& path) {
    if (H5Lexists(file, name.c_str(), H5P_DEFAULT) <= 0) fail(path, "no field " + name);
    Handle ds(H5Dopen2(file, name.c_str(), H5P_DEFAULT), H5Dclose);
    Handle space(H5Dget_space(ds), H5Sclose);
    hsize_t dims = 0;
    if (!ds.valid() || H5Sget_simple_extent_ndims(space) != 1 ||
        H5Sget_simple_extent_dims(space, &dims, nullptr) < 0 || dims != n)
        fail(path, "field " + name + " does not hold " + std::to_string(n) + " particles");
    if (n > 0 && H5Dread(ds, mem, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0)
        fail(path, "cannot read field " + name);
}

constexpr hsize_t kPiece = 1 << 20;  // bytes copied at a time

/// The first `bytes` bytes of the file `src` as a 1-D byte dataset, copied in pieces.
void put_text_file(hid_t file, const char* name, const std::string& src, std::uint64_t bytes,
                   const std::string& path) {
    hsize_t n = bytes;
    Handle space(H5Screate_simple(1, &n, nullptr), H5Sclose);
    Handle ds(H5Dcreate2(file, name, H5T_NATIVE_CHAR, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
              H5Dclose);
    if (!ds.valid()) fail(path, std::string("cannot write ") + name);
    if (n == 0) return;
    std::FILE* in = std::fopen(src.c_str(), "rb");
    if (!in) fail(path, "cannot read " + src + ": " + std::strerror(errno));
    std::vector<char> buf(kPiece);
    for (hsize_t at = 0; at < n;) {
        const hsize_t len = std::min(kPiece, n - at);
        if (std::fread(buf.data(), 1, len, in) != len) {
            std::fclose(in);
            fail(path, "cannot read " + src + " (shorter than " + std::to_string(n) + " bytes)");
        }
        Handle mem(H5Screate_simple(1, &len, nullptr), H5Sclose);
        Handle sel(H5Dget_space(ds), H5Sclose);
        H5Sselect_hyperslab(sel, H5S_SELECT_SET, &at, nullptr, &len, nullptr);
        if (H5Dwrite(ds, H5T_NATIVE_CHAR, mem, sel, H5P_DEFAULT, buf.data()) < 0) {
            std::fclose(in);
            fail(path, std::string("cannot write ") + name + ": " + std::strerror(errno));
        }
        at += len;
    }
    std::fclose(in);
}

}  // namespace

void write_checkpoint(const std::string& path, const Checkpoint& c) {
    const QuietHdf5Errors quiet;
    const std::string tmp = path + ".tmp";
    {
        Handle file(H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose);
        if (!file.valid()) fail(path, "cannot create " + tmp + ": " + std::strerror(errno));
        put_string(file, "engine", "wcmps", path);
        put_scalar(file, "checkpoint_version", H5T_NATIVE_INT, kCheckpointVersion, path);
        put_scalar(file, "time_s", H5T_NATIVE_DOUBLE, c.time, path);
        put_scalar(file, "step", H5T_NATIVE_LONG, c.step, path);
        put_scalar(file, "count", H5T_NATIVE_LONG, static_cast<long>(c.particles.size()), path);
        put_string(file, "field_layout", layout(), path);
        put_string(file, "case_name", c.case_name, path);
        put_string(file, "case_toml", c.case_toml, path);
        put_string(file, "case_dir", c.case_dir, path);
        put_string(file, "simulation_state", c.sim_state, path);
        put_string(file, "run_state", c.run_state, path);
        const auto n = static_cast<hsize_t>(c.particles.size());
        {
            Handle g(H5Gcreate2(file, "fields", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
            if (!g.valid()) fail(path, "cannot create the fields group");
        }
        for (int f = 0; f < kNumRealFields; ++f)
            if (kRealFieldInfo[f].role != FieldRole::Scratch)
                put_array(file, "fields/" + std::string(kRealFieldInfo[f].name), H5T_NATIVE_DOUBLE,
                          H5T_IEEE_F64LE, c.particles.data(static_cast<RealField>(f)), n, path);
        for (int f = 0; f < kNumIntFields; ++f)
            if (kIntFieldInfo[f].role != FieldRole::Scratch)
                put_array(file, "fields/" + std::string(kIntFieldInfo[f].name), H5T_NATIVE_INT32,
                          H5T_STD_I32LE, c.particles.data(static_cast<IntField>(f)), n, path);
        put_text_file(file, "probes_csv", c.probes_file, c.probes_bytes, path);
        if (H5Fflush(file, H5F_SCOPE_GLOBAL) < 0)
            fail(path, std::string("cannot write ") + tmp + ": " + std::strerror(errno));
    }
    std::filesystem::rename(tmp, path);
}

Checkpoint read_checkpoint(const std::string& path) {
    if (!std::filesystem::is_regular_file(path)) fail(path, "no such file");
    // An HDF5 file that is not ours (or not HDF5) must give a message, not a library trace.
    const QuietHdf5Errors quiet;

    Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
    if (!file.valid()) fail(path, "not a readable HDF5 file");
    if (H5Lexists(file, "engine", H5P_DEFAULT) <= 0 || get_string(file, "engine", path) != "wcmps")
        fail(path, "not a wcmps checkpoint");
    const int version = get_scalar<int>(file, "checkpoint_version", H5T_NATIVE_INT, path);
    if (version != kCheckpointVersion)
        fail(path, "written by checkpoint version " + std::to_string(version) +
                       ", this engine reads version " + std::to_string(kCheckpointVersion));
    if (get_string(file, "field_layout", path) != layout())
        fail(path, "its particle fields differ from this engine's (another engine version)");
    Checkpoint c;
    c.time = get_scalar<double>(file, "time_s", H5T_NATIVE_DOUBLE, path);
    c.step = get_scalar<long>(file, "step", H5T_NATIVE_LONG, path);
    const long n = get_scalar<long>(file, "count", H5T_NATIVE_LONG, path);
    if (n < 0 || n > (1L << 31)) fail(path, "impossible particle count " + std::to_string(n));
    c.case_name = get_string(file, "case_name", path);
    c.case_toml = get_string(file, "case_toml", path);
    c.case_dir = get_string(file, "case_dir", path);
    c.sim_state = get_string(file, "simulation_state", path);
    c.run_state = get_string(file, "run_state", path);
    if (H5Lexists(file, "probes_csv", H5P_DEFAULT) <= 0) fail(path, "no probes_csv");
    {
        Handle ds(H5Dopen2(file, "probes_csv", H5P_DEFAULT), H5Dclose);
        Handle space(H5Dget_space(ds), H5Sclose);
        hsize_t dims = 0;
        if (!ds.valid() || H5Sget_simple_extent_ndims(space) != 1 ||
            H5Sget_simple_extent_dims(space, &dims, nullptr) < 0)
            fail(path, "cannot read probes_csv");
        c.probes_bytes = dims;
    }
    c.particles.resize(static_cast<Index>(n));
    for (int f = 0; f < kNumRealFields; ++f)
        if (kRealFieldInfo[f].role != FieldRole::Scratch)
            get_array(file, "fields/" + std::string(kRealFieldInfo[f].name), H5T_NATIVE_DOUBLE,
                      c.particles.data(static_cast<RealField>(f)), static_cast<hsize_t>(n), path);
    for (int f = 0; f < kNumIntFields; ++f)
        if (kIntFieldInfo[f].role != FieldRole::Scratch)
            get_array(file, "fields/" + std::string(kIntFieldInfo[f].name), H5T_NATIVE_INT32,
                      c.particles.data(static_cast<IntField>(f)), static_cast<hsize_t>(n), path);
    return c;
}

void read_checkpoint_probes(const std::string& path,
                            const std::function<void(const char*, std::size_t)>& sink) {
    const QuietHdf5Errors quiet;
    Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
    if (!file.valid()) fail(path, "not a readable HDF5 file");
    Handle ds(H5Dopen2(file, "probes_csv", H5P_DEFAULT), H5Dclose);
    Handle space(H5Dget_space(ds), H5Sclose);
    hsize_t n = 0;
    if (!ds.valid() || H5Sget_simple_extent_dims(space, &n, nullptr) < 0)
        fail(path, "cannot read probes_csv");
    std::vector<char> buf(kPiece);
    for (hsize_t at = 0; at < n;) {
        const hsize_t len = std::min(kPiece, n - at);
        Handle mem(H5Screate_simple(1, &len, nullptr), H5Sclose);
        Handle sel(H5Dget_space(ds), H5Sclose);
        H5Sselect_hyperslab(sel, H5S_SELECT_SET, &at, nullptr, &len, nullptr);
        if (H5Dread(ds, H5T_NATIVE_CHAR, mem, sel, H5P_DEFAULT, buf.data()) < 0)
            fail(path, "cannot read probes_csv");
        sink(buf.data(), static_cast<std::size_t>(len));
        at += len;
    }
}

}  // namespace wcmps::io
