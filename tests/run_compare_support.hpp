#pragma once
// Two runs' output files compared byte for byte: every HDF5 dataset (raw
// bytes in the native type), the snapshots' time and step attributes, the
// CSV and the XDMF. For the tests that require a stopped and continued run
// to equal one that never stopped.
#include <gtest/gtest.h>
#include <hdf5.h>

#include <cstring>
#include <filesystem>
#include <map>
#include <string>

#include "test_support.hpp"

namespace mps2d::testing {

/// Every dataset of an HDF5 file (path -> raw bytes in the native type),
/// plus the snapshots' time/step attributes as "path@attr".
struct H5Content {
  std::map<std::string, std::string> items;
  std::size_t bytes = 0;
};

inline herr_t visitH5Object(hid_t obj, const char* name, const H5O_info_t* info, void* data) {
  auto& c = *static_cast<H5Content*>(data);
  if (info->type == H5O_TYPE_DATASET) {
    const hid_t ds = H5Dopen2(obj, name, H5P_DEFAULT);
    const hid_t ft = H5Dget_type(ds);
    const hid_t mt = H5Tget_native_type(ft, H5T_DIR_DEFAULT);
    const hid_t sp = H5Dget_space(ds);
    const hssize_t n = H5Sget_simple_extent_npoints(sp);
    std::string buf(static_cast<std::size_t>(n) * H5Tget_size(mt), '\0');
    if (n > 0) H5Dread(ds, mt, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data());
    c.bytes += buf.size();
    c.items[name] = std::move(buf);
    H5Sclose(sp);
    H5Tclose(mt);
    H5Tclose(ft);
    H5Dclose(ds);
  } else if (info->type == H5O_TYPE_GROUP && std::strncmp(name, "snapshots/", 10) == 0) {
    const hid_t g = H5Gopen2(obj, name, H5P_DEFAULT);
    double t = 0;
    std::int64_t s = 0;
    const hid_t at = H5Aopen(g, "time", H5P_DEFAULT), as = H5Aopen(g, "step", H5P_DEFAULT);
    H5Aread(at, H5T_NATIVE_DOUBLE, &t);
    H5Aread(as, H5T_NATIVE_INT64, &s);
    H5Aclose(at);
    H5Aclose(as);
    H5Gclose(g);
    c.items[std::string(name) + "@time"] = std::string(reinterpret_cast<char*>(&t), 8);
    c.items[std::string(name) + "@step"] = std::string(reinterpret_cast<char*>(&s), 8);
  }
  return 0;
}

inline H5Content readH5(const std::filesystem::path& file) {
  H5Content c;
  const hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
  H5Pset_file_locking(fapl, false, true);
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, fapl);
  H5Pclose(fapl);
  EXPECT_GE(f, 0) << file;
  if (f < 0) return c;
  H5Ovisit(f, H5_INDEX_NAME, H5_ITER_INC, visitH5Object, &c);
  H5Fclose(f);
  return c;
}

/// Compares two runs' files; returns the bytes compared.
inline std::size_t expectSameOutput(const std::filesystem::path& a, const std::filesystem::path& b, const std::string& stem) {
  const H5Content x = readH5(a / (stem + ".h5")), y = readH5(b / (stem + ".h5"));
  EXPECT_GT(x.items.size(), 20u);
  EXPECT_EQ(x.items.size(), y.items.size());
  for (const auto& [k, v] : x.items) {
    const auto it = y.items.find(k);
    if (it == y.items.end()) {
      ADD_FAILURE() << k << " missing in the resumed run";
      continue;
    }
    EXPECT_TRUE(it->second == v) << k << " differs";
  }
  const std::string csv_a = readBytes(a / (stem + "_series.csv")), csv_b = readBytes(b / (stem + "_series.csv"));
  EXPECT_TRUE(csv_a == csv_b) << "CSV differs";
  EXPECT_TRUE(readBytes(a / (stem + ".xdmf")) == readBytes(b / (stem + ".xdmf"))) << "XDMF differs";
  return x.bytes + csv_a.size();
}

}  // namespace mps2d::testing
