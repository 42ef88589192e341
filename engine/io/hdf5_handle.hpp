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

}  // namespace wcmps::io
