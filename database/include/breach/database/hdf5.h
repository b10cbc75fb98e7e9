// HDF5 files of the database (plain interface; the HDF5 library stays inside hdf5.cpp).
// Datasets are double arrays of any rank with a "units" attribute; groups come from the path
// ("excitation/re"); attributes are strings or doubles. A file is written to a temporary name next
// to its target and renamed on Commit, so that an error or a crash never leaves half a file.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace breach::database {

class H5Writer {
 public:
  // Throws InputError naming the path if the temporary file cannot be created.
  explicit H5Writer(std::string path);
  ~H5Writer();  // without Commit: the temporary file is removed
  H5Writer(const H5Writer&) = delete;
  H5Writer& operator=(const H5Writer&) = delete;

  // object: "/" or a dataset or group path written before.
  void Attribute(const std::string& object, const std::string& name, const std::string& value);
  void Attribute(const std::string& object, const std::string& name, double value);
  // data in C order (last index fastest), size the product of shape.
  void Dataset(const std::string& path, const std::vector<std::uint64_t>& shape, const std::vector<double>& data, const std::string& units);
  // A scalar fixed-length string (no units attribute): names and codes of other formats.
  void StringDataset(const std::string& path, const std::string& value);
  // netCDF-4 conventions (what xarray and h5netcdf read as labelled axes): a dimension is a 1-D
  // dataset at "/name" marked as an HDF5 dimension scale; a variable names its dimensions (each
  // written by Dimension first, its shape theirs) and is attached to their scales.
  void Dimension(const std::string& name, const std::vector<double>& values, const std::string& units);
  void Variable(const std::string& path, const std::vector<std::string>& dims, const std::vector<double>& data, const std::string& units);
  void Commit();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

struct H5Array {
  std::vector<std::uint64_t> shape;
  std::vector<double> data;
  std::string units;
};
// Throw InputError naming the file and the object if either is missing or of another type.
H5Array ReadDataset(const std::string& file, const std::string& path);
// Whether `path` (one level below the root, or a full path whose groups exist) names an object.
bool HasDataset(const std::string& file, const std::string& path);
// A scalar fixed-length string dataset (as StringDataset writes and BEMIO files hold).
std::string ReadStringDataset(const std::string& file, const std::string& path);
std::string ReadStringAttribute(const std::string& file, const std::string& object, const std::string& name);
double ReadDoubleAttribute(const std::string& file, const std::string& object, const std::string& name);

}  // namespace breach::database
