// HDF5 files: round trip of datasets and attributes, atomic writing, clear errors.
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

#include "breach/core/error.h"
#include "breach/database/hdf5.h"

using namespace breach;

TEST_CASE("HDF5 datasets and attributes survive a round trip", "[unit][database]") {
  const auto dir = std::filesystem::temp_directory_path() / "breach-test-h5";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "round.h5").string();
  std::vector<double> cube;
  for (int i = 0; i < 2 * 3 * 4; ++i) cube.push_back(0.5 * i - 3.0);
  {
    database::H5Writer w(path);
    w.Dataset("added_mass", {2, 3, 4}, cube, "kg");
    w.Dataset("excitation/re", {3}, {1.0, -2.0, 1e300}, "N/m");
    w.Attribute("/", "conventions", std::string("e^{+i omega t}"));
    w.Attribute("/", "water_depth_m", std::numeric_limits<double>::infinity());
    w.Attribute("excitation/re", "note", std::string("real part"));
    CHECK_FALSE(std::filesystem::exists(path));  // only the temporary file until Commit
    w.Commit();
  }
  REQUIRE(std::filesystem::exists(path));
  const auto a = database::ReadDataset(path, "added_mass");
  CHECK(a.shape == std::vector<std::uint64_t>{2, 3, 4});
  CHECK(a.data == cube);
  CHECK(a.units == "kg");
  const auto e = database::ReadDataset(path, "excitation/re");
  CHECK(e.data == std::vector<double>{1.0, -2.0, 1e300});
  CHECK(database::ReadStringAttribute(path, "/", "conventions") == "e^{+i omega t}");
  CHECK(std::isinf(database::ReadDoubleAttribute(path, "/", "water_depth_m")));
  CHECK(database::ReadStringAttribute(path, "excitation/re", "note") == "real part");
  std::filesystem::remove_all(dir);
}

TEST_CASE("HDF5: an unfinished file leaves nothing behind; bad files give clear errors", "[unit][database]") {
  const auto dir = std::filesystem::temp_directory_path() / "breach-test-h5-bad";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "never.h5").string();
  {
    database::H5Writer w(path);
    w.Dataset("x", {2}, {1.0, 2.0}, "m");
    // no Commit: an error elsewhere unwound the writer
  }
  CHECK(std::filesystem::is_empty(dir));
  {
    database::H5Writer w(path);
    CHECK_THROWS_WITH(w.Dataset("x", {3}, {1.0, 2.0}, "m"), Catch::Contains("2 values for a shape of 3"));
  }
  CHECK_THROWS_WITH(database::ReadDataset((dir / "missing.h5").string(), "x"), Catch::Contains("no such file"));
  const std::string text = (dir / "text.h5").string();
  std::ofstream(text) << "not hdf5\n";
  CHECK_THROWS_WITH(database::ReadDataset(text, "x"), Catch::Contains("not an HDF5 file"));
  {
    database::H5Writer w(path);
    w.Dataset("x", {1}, {1.0}, "m");
    w.Commit();
  }
  CHECK_THROWS_WITH(database::ReadDataset(path, "y"), Catch::Contains("no dataset 'y'"));
  CHECK_THROWS_WITH(database::ReadStringAttribute(path, "x", "colour"), Catch::Contains("no attribute 'colour'"));
  CHECK_THROWS_WITH(database::H5Writer((dir / "no" / "such" / "dir.h5").string()), Catch::Contains("cannot create"));
  std::filesystem::remove_all(dir);
}
