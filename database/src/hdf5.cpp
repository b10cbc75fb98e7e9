#include "breach/database/hdf5.h"

#include <hdf5.h>
#include <hdf5_hl.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <functional>
#include <map>

#include "breach/core/error.h"

namespace breach::database {

namespace {

// Silence HDF5's own error printing: failures become one InputError of ours.
void Quiet() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }

// Closes an HDF5 handle on scope exit.
struct Handle {
  hid_t id = -1;
  herr_t (*close)(hid_t) = nullptr;
  Handle(hid_t i, herr_t (*c)(hid_t)) : id(i), close(c) {}
  ~Handle() {
    if (id >= 0 && close) close(id);
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
};

[[noreturn]] void Fail(const std::string& file, const std::string& what) { throw core::InputError("hdf5: " + file + ": " + what); }

void WriteAttribute(hid_t obj, const std::string& name, hid_t type, const void* data, hid_t space, const std::string& file) {
  if (H5Aexists(obj, name.c_str()) > 0) H5Adelete(obj, name.c_str());
  Handle a(H5Acreate2(obj, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  if (a.id < 0 || H5Awrite(a.id, type, data) < 0) Fail(file, "cannot write attribute '" + name + "'");
}

}  // namespace

struct H5Writer::Impl {
  std::string path, temp;
  hid_t file = -1;
  bool committed = false;
  std::map<std::string, std::uint64_t> dimensions;  // name -> size
};

H5Writer::H5Writer(std::string path) : impl_(std::make_unique<Impl>()) {
  Quiet();
  impl_->path = std::move(path);
  impl_->temp = impl_->path + ".tmp-" + std::to_string(::getpid());
  impl_->file = H5Fcreate(impl_->temp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (impl_->file < 0) Fail(impl_->path, "cannot create the file (is the folder writable?)");
}

H5Writer::~H5Writer() {
  if (impl_->file >= 0) H5Fclose(impl_->file);
  if (!impl_->committed) std::remove(impl_->temp.c_str());
}

void H5Writer::Attribute(const std::string& object, const std::string& name, const std::string& value) {
  Handle obj(H5Oopen(impl_->file, object.c_str(), H5P_DEFAULT), H5Oclose);
  if (obj.id < 0) Fail(impl_->path, "no object '" + object + "' for attribute '" + name + "'");
  Handle type(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(type.id, std::max<std::size_t>(1, value.size()));
  H5Tset_strpad(type.id, H5T_STR_NULLPAD);
  Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  WriteAttribute(obj.id, name, type.id, value.data(), space.id, impl_->path);
}

void H5Writer::Attribute(const std::string& object, const std::string& name, double value) {
  Handle obj(H5Oopen(impl_->file, object.c_str(), H5P_DEFAULT), H5Oclose);
  if (obj.id < 0) Fail(impl_->path, "no object '" + object + "' for attribute '" + name + "'");
  Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  WriteAttribute(obj.id, name, H5T_NATIVE_DOUBLE, &value, space.id, impl_->path);
}

void H5Writer::Dataset(const std::string& path, const std::vector<std::uint64_t>& shape, const std::vector<double>& data, const std::string& units) {
  std::uint64_t count = 1;
  for (auto s : shape) count *= s;
  if (count != data.size()) Fail(impl_->path, "dataset '" + path + "': " + std::to_string(data.size()) + " values for a shape of " + std::to_string(count));
  std::vector<hsize_t> dims(shape.begin(), shape.end());
  Handle space(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr), H5Sclose);
  Handle lcpl(H5Pcreate(H5P_LINK_CREATE), H5Pclose);
  H5Pset_create_intermediate_group(lcpl.id, 1);
  Handle d(H5Dcreate2(impl_->file, path.c_str(), H5T_IEEE_F64LE, space.id, lcpl.id, H5P_DEFAULT, H5P_DEFAULT), H5Dclose);
  if (d.id < 0 || H5Dwrite(d.id, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()) < 0)
    Fail(impl_->path, "cannot write dataset '" + path + "'");
  Attribute(path, "units", units);
}

void H5Writer::StringDataset(const std::string& path, const std::string& value) {
  Handle type(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(type.id, std::max<std::size_t>(1, value.size()));
  H5Tset_strpad(type.id, H5T_STR_NULLPAD);
  Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  Handle lcpl(H5Pcreate(H5P_LINK_CREATE), H5Pclose);
  H5Pset_create_intermediate_group(lcpl.id, 1);
  Handle d(H5Dcreate2(impl_->file, path.c_str(), type.id, space.id, lcpl.id, H5P_DEFAULT, H5P_DEFAULT), H5Dclose);
  if (d.id < 0 || H5Dwrite(d.id, type.id, H5S_ALL, H5S_ALL, H5P_DEFAULT, value.data()) < 0)
    Fail(impl_->path, "cannot write dataset '" + path + "'");
}

void H5Writer::Dimension(const std::string& name, const std::vector<double>& values, const std::string& units) {
  const std::string path = "/" + name;
  Dataset(path, {values.size()}, values, units);
  Handle d(H5Dopen2(impl_->file, path.c_str(), H5P_DEFAULT), H5Dclose);
  if (d.id < 0 || H5DSset_scale(d.id, name.c_str()) < 0) Fail(impl_->path, "cannot make '" + name + "' a dimension scale");
  impl_->dimensions[name] = values.size();
}

void H5Writer::Variable(const std::string& path, const std::vector<std::string>& dims, const std::vector<double>& data, const std::string& units) {
  std::vector<std::uint64_t> shape;
  for (const auto& dim : dims) {
    const auto it = impl_->dimensions.find(dim);
    if (it == impl_->dimensions.end()) Fail(impl_->path, "variable '" + path + "': no dimension '" + dim + "' written before it");
    shape.push_back(it->second);
  }
  Dataset(path, shape, data, units);
  Handle d(H5Dopen2(impl_->file, path.c_str(), H5P_DEFAULT), H5Dclose);
  for (std::size_t i = 0; i < dims.size(); ++i) {
    const std::string scale = "/" + dims[i];
    Handle s(H5Dopen2(impl_->file, scale.c_str(), H5P_DEFAULT), H5Dclose);
    if (d.id < 0 || s.id < 0 || H5DSattach_scale(d.id, s.id, static_cast<unsigned>(i)) < 0)
      Fail(impl_->path, "cannot attach dimension '" + dims[i] + "' to '" + path + "'");
  }
}

void H5Writer::Commit() {
  if (H5Fflush(impl_->file, H5F_SCOPE_GLOBAL) < 0 || H5Fclose(impl_->file) < 0) {
    impl_->file = -1;
    Fail(impl_->path, "cannot finish writing the file");
  }
  impl_->file = -1;
  std::error_code ec;
  std::filesystem::rename(impl_->temp, impl_->path, ec);
  if (ec) Fail(impl_->path, "cannot move the finished file into place: " + ec.message());
  impl_->committed = true;
}

namespace {

hid_t OpenRead(const std::string& file) {
  Quiet();
  if (!std::filesystem::exists(file)) Fail(file, "no such file");
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) Fail(file, "not an HDF5 file (or a truncated one)");
  return f;
}

}  // namespace

bool HasDataset(const std::string& file, const std::string& path) {
  Handle f(OpenRead(file), H5Fclose);
  return H5Lexists(f.id, path.c_str(), H5P_DEFAULT) > 0;
}

H5Array ReadDataset(const std::string& file, const std::string& path) {
  Handle f(OpenRead(file), H5Fclose);
  if (H5Lexists(f.id, path.c_str(), H5P_DEFAULT) <= 0) Fail(file, "no dataset '" + path + "'");
  Handle d(H5Dopen2(f.id, path.c_str(), H5P_DEFAULT), H5Dclose);
  if (d.id < 0) Fail(file, "'" + path + "' is not a dataset");
  Handle type(H5Dget_type(d.id), H5Tclose);
  if (H5Tget_class(type.id) != H5T_FLOAT) Fail(file, "dataset '" + path + "': expected floating-point values");
  Handle space(H5Dget_space(d.id), H5Sclose);
  const int rank = H5Sget_simple_extent_ndims(space.id);
  std::vector<hsize_t> dims(static_cast<std::size_t>(std::max(rank, 0)));
  H5Sget_simple_extent_dims(space.id, dims.data(), nullptr);
  H5Array out;
  std::uint64_t count = 1;
  for (auto x : dims) {
    out.shape.push_back(x);
    count *= x;
  }
  out.data.resize(count);
  if (count > 0 && H5Dread(d.id, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data.data()) < 0)
    Fail(file, "cannot read dataset '" + path + "'");
  if (H5Aexists(d.id, "units") > 0) out.units = ReadStringAttribute(file, path, "units");
  return out;
}

std::string ReadStringDataset(const std::string& file, const std::string& path) {
  Handle f(OpenRead(file), H5Fclose);
  if (H5Lexists(f.id, path.c_str(), H5P_DEFAULT) <= 0) Fail(file, "no dataset '" + path + "'");
  Handle d(H5Dopen2(f.id, path.c_str(), H5P_DEFAULT), H5Dclose);
  if (d.id < 0) Fail(file, "'" + path + "' is not a dataset");
  Handle type(H5Dget_type(d.id), H5Tclose);
  if (H5Tget_class(type.id) != H5T_STRING || H5Tis_variable_str(type.id) > 0) Fail(file, "dataset '" + path + "': expected a fixed-length string");
  Handle space(H5Dget_space(d.id), H5Sclose);
  if (H5Sget_simple_extent_npoints(space.id) != 1) Fail(file, "dataset '" + path + "': expected one string");
  const std::size_t size = H5Tget_size(type.id);
  std::string value(size, '\0');
  Handle mem(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(mem.id, size);
  H5Tset_strpad(mem.id, H5T_STR_NULLPAD);
  if (H5Dread(d.id, mem.id, H5S_ALL, H5S_ALL, H5P_DEFAULT, value.data()) < 0) Fail(file, "cannot read dataset '" + path + "'");
  while (!value.empty() && value.back() == '\0') value.pop_back();
  return value;
}

std::string ReadStringAttribute(const std::string& file, const std::string& object, const std::string& name) {
  Handle f(OpenRead(file), H5Fclose);
  Handle obj(H5Oopen(f.id, object.c_str(), H5P_DEFAULT), H5Oclose);
  if (obj.id < 0) Fail(file, "no object '" + object + "'");
  if (H5Aexists(obj.id, name.c_str()) <= 0) Fail(file, "'" + object + "' has no attribute '" + name + "'");
  Handle a(H5Aopen(obj.id, name.c_str(), H5P_DEFAULT), H5Aclose);
  Handle type(H5Aget_type(a.id), H5Tclose);
  if (H5Tget_class(type.id) != H5T_STRING) Fail(file, "attribute '" + name + "' of '" + object + "': expected a string");
  const std::size_t size = H5Tget_size(type.id);
  std::string value(size, '\0');
  Handle mem(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(mem.id, size);
  H5Tset_strpad(mem.id, H5T_STR_NULLPAD);
  if (H5Aread(a.id, mem.id, value.data()) < 0) Fail(file, "cannot read attribute '" + name + "'");
  while (!value.empty() && value.back() == '\0') value.pop_back();
  return value;
}

double ReadDoubleAttribute(const std::string& file, const std::string& object, const std::string& name) {
  Handle f(OpenRead(file), H5Fclose);
  Handle obj(H5Oopen(f.id, object.c_str(), H5P_DEFAULT), H5Oclose);
  if (obj.id < 0) Fail(file, "no object '" + object + "'");
  if (H5Aexists(obj.id, name.c_str()) <= 0) Fail(file, "'" + object + "' has no attribute '" + name + "'");
  Handle a(H5Aopen(obj.id, name.c_str(), H5P_DEFAULT), H5Aclose);
  double v = 0.0;
  if (H5Aread(a.id, H5T_NATIVE_DOUBLE, &v) < 0) Fail(file, "attribute '" + name + "' of '" + object + "': expected a number");
  return v;
}

}  // namespace breach::database
