#pragma once
// Reading a run's HDF5 file from tests (output/output.hpp's layout), without
// file locking, as the writer disables it too.
#include <hdf5.h>

#include <filesystem>
#include <limits>
#include <string>
#include <vector>

namespace mps2d::h5test {

/// The file opened read-only without locking and with HDF5's error printing
/// off; negative when it cannot be opened.
inline hid_t openReadOnly(const std::filesystem::path& file) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  const hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
  H5Pset_file_locking(fapl, false, true);
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, fapl);
  H5Pclose(fapl);
  return f;
}

/// The string attribute `name` of the object at `object` ("/" for the root,
/// "/snapshots/000003", ...); empty when the file, object or attribute is
/// missing.
inline std::string stringAttribute(const std::filesystem::path& file, const std::string& object,
                                   const std::string& name) {
  const hid_t f = openReadOnly(file);
  if (f < 0) return "";
  std::string value;
  if (H5Aexists_by_name(f, object.c_str(), name.c_str(), H5P_DEFAULT) > 0) {
    const hid_t a = H5Aopen_by_name(f, object.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT);
    const hid_t t = H5Tcopy(H5T_C_S1);
    H5Tset_size(t, H5T_VARIABLE);
    H5Tset_cset(t, H5T_CSET_UTF8);
    char* buf = nullptr;
    if (H5Aread(a, t, &buf) >= 0 && buf) {
      value = buf;
      H5free_memory(buf);
    }
    H5Tclose(t);
    H5Aclose(a);
  }
  H5Fclose(f);
  return value;
}

/// Names of the groups under /snapshots, in write order (zero-padded names
/// sort as written).
inline std::vector<std::string> snapshotNames(const std::filesystem::path& file) {
  std::vector<std::string> names;
  const hid_t f = openReadOnly(file);
  if (f < 0) return names;
  const hid_t g = H5Gopen2(f, "/snapshots", H5P_DEFAULT);
  if (g >= 0) {
    H5G_info_t info;
    H5Gget_info(g, &info);
    for (hsize_t i = 0; i < info.nlinks; ++i) {
      char buf[64];
      if (H5Lget_name_by_idx(g, ".", H5_INDEX_NAME, H5_ITER_INC, i, buf, sizeof buf, H5P_DEFAULT) > 0)
        names.emplace_back(buf);
    }
    H5Gclose(g);
  }
  H5Fclose(f);
  return names;
}

/// The double attribute `name` of `object`; NaN when missing.
inline double doubleAttribute(const std::filesystem::path& file, const std::string& object, const std::string& name) {
  double v = std::numeric_limits<double>::quiet_NaN();
  const hid_t f = openReadOnly(file);
  if (f < 0) return v;
  if (H5Aexists_by_name(f, object.c_str(), name.c_str(), H5P_DEFAULT) > 0) {
    const hid_t a = H5Aopen_by_name(f, object.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT);
    H5Aread(a, H5T_NATIVE_DOUBLE, &v);
    H5Aclose(a);
  }
  H5Fclose(f);
  return v;
}

/// The integer attribute `name` of `object` (read as int64); -1 when missing.
inline long long int64Attribute(const std::filesystem::path& file, const std::string& object, const std::string& name) {
  long long v = -1;
  const hid_t f = openReadOnly(file);
  if (f < 0) return v;
  if (H5Aexists_by_name(f, object.c_str(), name.c_str(), H5P_DEFAULT) > 0) {
    const hid_t a = H5Aopen_by_name(f, object.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT);
    H5Aread(a, H5T_NATIVE_LLONG, &v);
    H5Aclose(a);
  }
  H5Fclose(f);
  return v;
}

}  // namespace mps2d::h5test
