// DIR/cases.h5 (sweep_hdf5.h), with HDF5's C API.
#include "sweep_hdf5.h"

#include <cmath>
#include <cstdlib>

#include "kron/engine/error.h"

#ifdef KRON_WITH_HDF5
#include <hdf5.h>
#endif

namespace kron::cli {

bool SweepHdf5::BuiltIn() {
#ifdef KRON_WITH_HDF5
  return true;
#else
  return false;
#endif
}

#ifndef KRON_WITH_HDF5

SweepHdf5::SweepHdf5(const std::string& path, const kron::Sweep&, bool) : path_(path) {
  throw Error(path + ": this kron was built without HDF5 (install libhdf5-dev and build again)");
}
SweepHdf5::~SweepHdf5() = default;
void SweepHdf5::Series(size_t, const SweepSeries&) {}
void SweepHdf5::Table(const std::map<size_t, std::string>&) {}

#else

namespace {

// The HDF5 call's id, or Error naming the file and what failed.
hid_t Must(hid_t id, const std::string& path, const char* what) {
  if (id < 0) throw Error(path + ": HDF5 could not " + what);
  return id;
}

hid_t Utf8() {
  const hid_t t = H5Tcopy(H5T_C_S1);
  H5Tset_size(t, H5T_VARIABLE);
  H5Tset_cset(t, H5T_CSET_UTF8);
  return t;
}

// A dataset `name` in `where` of `dims` (1 or 2) holding `data` of type `type`.
void Write(hid_t where, const char* name, hid_t type, const std::vector<hsize_t>& dims,
           const void* data, const std::string& path) {
  const hid_t space =
      Must(H5Screate_simple(int(dims.size()), dims.data(), nullptr), path, "make a space");
  const hid_t d = Must(H5Dcreate2(where, name, type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                       path, "create a dataset");
  if (H5Dwrite(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0)
    throw Error(path + ": HDF5 could not write " + name);
  H5Dclose(d);
  H5Sclose(space);
}

void StringAttribute(hid_t on, const char* name, const std::vector<std::string>& values,
                     const std::string& path) {
  std::vector<const char*> p;
  for (const std::string& v : values) p.push_back(v.c_str());
  const hsize_t n = p.size();
  const hid_t type = Utf8();
  const hid_t space = H5Screate_simple(1, &n, nullptr);
  const hid_t a = Must(H5Acreate2(on, name, type, space, H5P_DEFAULT, H5P_DEFAULT), path,
                       "create an attribute");
  H5Awrite(a, type, p.data());
  H5Aclose(a);
  H5Sclose(space);
  H5Tclose(type);
}

// `name` in `where` anew: removed first when it is there.
hid_t FreshGroup(hid_t where, const std::string& name, const std::string& path) {
  if (H5Lexists(where, name.c_str(), H5P_DEFAULT) > 0) H5Ldelete(where, name.c_str(), H5P_DEFAULT);
  return Must(H5Gcreate2(where, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), path,
              "create a group");
}

}  // namespace

SweepHdf5::SweepHdf5(const std::string& path, const kron::Sweep& sweep, bool keep)
    : path_(path), columns_(sweep.Columns()) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // errors are reported as Error, not printed
  if (keep) file_ = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  if (file_ < 0)
    file_ = Must(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), path,
                 "create the file");
  if (H5Lexists(file_, "cases", H5P_DEFAULT) <= 0)
    H5Gclose(Must(H5Gcreate2(file_, "cases", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), path,
                  "create /cases"));
  StringAttribute(file_, "sweep", {sweep.path(), sweep.fingerprint()}, path);
}

SweepHdf5::~SweepHdf5() {
  if (file_ >= 0) H5Fclose(file_);
}

void SweepHdf5::Series(size_t index, const SweepSeries& s) {
  const hid_t cases = Must(H5Gopen2(file_, "cases", H5P_DEFAULT), path_, "open /cases");
  const hid_t g = FreshGroup(cases, std::to_string(index), path_);
  Write(g, "t", H5T_NATIVE_DOUBLE, {s.t.size()}, s.t.data(), path_);
  Write(g, "values", H5T_NATIVE_DOUBLE, {s.t.size(), s.columns.size()}, s.values.data(), path_);
  const hid_t values = H5Dopen2(g, "values", H5P_DEFAULT);
  StringAttribute(values, "columns", s.columns, path_);
  H5Dclose(values);
  H5Gclose(g);
  H5Gclose(cases);
}

void SweepHdf5::Table(const std::map<size_t, std::string>& rows) {
  std::vector<std::vector<std::string> > fields;
  for (const auto& [index, line] : rows) fields.push_back(SweepCsvFields(line));
  const hid_t g = FreshGroup(file_, "table", path_);
  const hid_t text = Utf8();
  for (size_t c = 0; c < columns_.size(); ++c) {
    // A column is numeric when every field is a number or empty (NaN).
    std::vector<double> numbers;
    bool numeric = columns_[c] != "status" && columns_[c] != "error";
    for (size_t r = 0; r < fields.size() && numeric; ++r) {
      const std::string& f = fields[r][c];
      char* end = nullptr;
      const double v = f.empty() ? std::nan("") : std::strtod(f.c_str(), &end);
      numeric = f.empty() || (end && *end == '\0');
      numbers.push_back(v);
    }
    if (numeric) {
      Write(g, columns_[c].c_str(), H5T_NATIVE_DOUBLE, {fields.size()}, numbers.data(), path_);
    } else {
      std::vector<const char*> p;
      for (const auto& f : fields) p.push_back(f[c].c_str());
      Write(g, columns_[c].c_str(), text, {fields.size()}, p.data(), path_);
    }
  }
  H5Tclose(text);
  H5Gclose(g);
  H5Fflush(file_, H5F_SCOPE_GLOBAL);
}

#endif

}  // namespace kron::cli
