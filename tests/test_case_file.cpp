// Case files: the bundled case parses; mistakes are reported with file, line, column and key path.
#include <catch2/catch.hpp>

#include "breach/core/case_file.h"
#include "breach/core/error.h"
#include "test_util.h"

using namespace breach;
using Catch::Matchers::Contains;

namespace {

const char* kMinimal = R"(
[ship]
name = "barge"
mesh = "hull.gdf"
mass_kg = 1.0e6
cog_m = [0.0, 0.0, 1.0]
)";

std::string ErrorOf(const std::string& text) {
  try {
    core::ParseCase(text, "/cases/x/case.toml");
  } catch (const core::InputError& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace

TEST_CASE("The bundled ro-ro case parses completely", "[unit][case]") {
  const auto c = core::LoadCase(std::string(BREACH_SOURCE_DIR) + "/data/cases/roro-demo/case.toml");
  CHECK(c.ship.mass_kg.has_value());
  CHECK(c.ship.draft_m.has_value());
  CHECK(std::filesystem::exists(c.ship.mesh_path));
  CHECK(c.environment.rho_kg_m3 == Approx(1025.0));
  CHECK_FALSE(c.environment.water_depth_m.has_value());
  CHECK(c.compartments.size() >= 1);
  CHECK(c.openings.size() >= 1);
  CHECK(c.openings[0].solas_position_x_m.has_value());
}

TEST_CASE("Defaults and relative paths", "[unit][case]") {
  const auto c = core::ParseCase(kMinimal, "/cases/x/case.toml");
  CHECK(c.ship.mesh_path == "/cases/x/hull.gdf");
  CHECK(c.environment.g_m_s2 == 9.80665);
  CHECK(c.ship.reference_point_m == core::Vec3(0, 0, 1));  // defaults to the centre of gravity
  CHECK_FALSE(c.bem.has_value());
  const auto d = core::ParseCase(std::string(kMinimal) + "[environment]\nwater_depth_m = 50\n", "case.toml");
  REQUIRE(d.environment.water_depth_m.has_value());
  CHECK(*d.environment.water_depth_m == 50.0);
}

TEST_CASE("An unknown key is an error naming its line, column and key path", "[unit][case]") {
  const auto msg = ErrorOf(std::string(kMinimal) + "draught_m = 5.0\n");
  CHECK_THAT(msg, Contains("/cases/x/case.toml:7:1"));
  CHECK_THAT(msg, Contains("unknown key 'ship.draught_m'"));
  CHECK_THAT(ErrorOf(std::string(kMinimal) + "[environment]\nrho = 1000\n"), Contains("unknown key 'environment.rho'"));
  CHECK_THAT(ErrorOf(std::string(kMinimal) + "[shipp]\n"), Contains("unknown key 'shipp'"));
}

TEST_CASE("A mistyped value names the key, what was expected and what was found", "[unit][case]") {
  std::string text = kMinimal;
  text.replace(text.find("1.0e6"), 5, "\"heavy\"");
  const auto msg = ErrorOf(text);
  CHECK_THAT(msg, Contains("case.toml:5:"));
  CHECK_THAT(msg, Contains("'ship.mass_kg': expected a number, found a string"));
  CHECK_THAT(ErrorOf(std::string(kMinimal) + "[environment]\nwater_depth_m = \"deep\"\n"), Contains("\"infinite\""));
  CHECK_THAT(ErrorOf(std::string(kMinimal) + "[[compartment]]\nbox = { x_m = [1, 2], y_m = [0, 1], z_m = [0, 1] }\npermeability = 1.5\n"),
             Contains("permeability"));
  CHECK_THAT(ErrorOf(std::string(kMinimal) + "[[compartment]]\nbox = { x_m = [1, 2], y_m = [0, 1], z_m = [0, 1] }\nair = \"compressed\"\n"),
             Contains("isothermal"));
  CHECK_THAT(ErrorOf(std::string(kMinimal) + "[[compartment]]\nbox = { x_m = [1, 2], y_m = [0, 1], z_m = [0, 1] }\nvent_area_m2 = -1\n"),
             Contains("vent_area_m2"));
}

TEST_CASE("Syntax errors and missing keys", "[unit][case]") {
  CHECK_THAT(ErrorOf("[ship\nname = 1\n"), Contains("case.toml:1:"));
  CHECK_THAT(ErrorOf("[ship]\nname = \"a\"\n"), Contains("missing required key 'ship.mesh'"));
  CHECK_THAT(ErrorOf("[environment]\n"), Contains("missing required section [ship]"));
  std::string both = std::string(kMinimal) + "displacement_m3 = 1000.0\n";
  CHECK_THAT(ErrorOf(both), Contains("exactly one of 'ship.mass_kg' and 'ship.displacement_m3'"));
  CHECK_THROWS_WITH(core::LoadCase("/nonexistent/case.toml"), Contains("/nonexistent/case.toml"));
}

TEST_CASE("The TTC map's and the database's field-point keys: defaults, values, mistakes", "[unit][case]") {
  const std::string base = kMinimal;
  const core::Case plain = core::ParseCase(base + "[simulation]\n[database]\n", "/cases/x/case.toml");
  CHECK(plain.simulation->ttc_map);
  CHECK(plain.simulation->ttc_map_amplitudes_m.empty());
  CHECK(plain.simulation->ttc_map_seeds == 0);
  CHECK(plain.database->field_points_m.empty());
  const core::Case set = core::ParseCase(base + "[simulation]\nttc_map_amplitudes_m = [0.5, 1.0]\nttc_map_tp_s = [9.0]\nttc_map_seeds = 4\n"
                                                "[database]\nfield_points_m = [[0.0, -30.0, 0.0], [5.0, 0.0, -1.0]]\n",
                                         "/cases/x/case.toml");
  CHECK(set.simulation->ttc_map_amplitudes_m == std::vector<double>{0.5, 1.0});
  CHECK(set.simulation->ttc_map_tp_s == std::vector<double>{9.0});
  CHECK(set.simulation->ttc_map_seeds == 4);
  REQUIRE(set.database->field_points_m.size() == 2);
  CHECK(set.database->field_points_m[1].z() == -1.0);
  CHECK_THAT(ErrorOf(base + "[simulation]\nttc_map_periods_s = [10.0, -2.0]\n"), Contains("ttc_map_periods_s") && Contains("periods > 0"));
  CHECK_THAT(ErrorOf(base + "[simulation]\nttc_map_seeds = 2.5\n"), Contains("ttc_map_seeds"));
  CHECK_THAT(ErrorOf(base + "[simulation]\nttc_map = \"yes\"\n"), Contains("ttc_map"));
  CHECK_THAT(ErrorOf(base + "[database]\nfield_points_m = [[0.0, 1.0]]\n"), Contains("field_points_m"));
  CHECK_THAT(ErrorOf(base + "[database]\nfield_point = [[0.0, 1.0, 0.0]]\n"), Contains("field_point"));
}
