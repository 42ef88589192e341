// SPDX-License-Identifier: MIT
/// \file
/// \brief RAII for HDF5 identifiers, shared by the snapshot writer and the checkpoints.
#pragma once

#include <hdf5.h>

namespace wcmps::io {

/// Closes an HDF5 identifier (file, dataset, space, type, attribute, group) with the function
/// given, unless the identifier is invalid (< 0).
class Handle {
  public:
    Handle(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
    ~Handle() {
        if (id_ >= 0) close_(id_);
    }
    Handle(const Handle&) = delete;
    Handle& operator=(const Handle&) = delete;
    operator hid_t() const { return id_; }
    bool valid() const { return id_ >= 0; }

  private:
    hid_t id_;
    herr_t (*close_)(hid_t);
};

/// Silences HDF5's own error printing for its lifetime: the engine reports a failure itself, in
/// one line that names the file and the system error.
class QuietHdf5Errors {
  public:
    QuietHdf5Errors() {
        H5Eget_auto2(H5E_DEFAULT, &func_, &data_);
        H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    }
    ~QuietHdf5Errors() { H5Eset_auto2(H5E_DEFAULT, func_, data_); }
    QuietHdf5Errors(const QuietHdf5Errors&) = delete;
    QuietHdf5Errors& operator=(const QuietHdf5Errors&) = delete;

  private:
    H5E_auto2_t func_ = nullptr;
    void* data_ = nullptr;
};

}  // namespace wcmps::io
