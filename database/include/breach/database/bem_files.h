// The result files of a panel-method sweep (docs/formats.md): one JSON object (what `breach bem
// --json` prints and `-o F.json` writes) or an HDF5 file (`-o F.h5`), both written atomically.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "breach/bem/sweep.h"

namespace breach::database {

// What the files say of the run besides the sweep's own numbers.
struct BemRunInfo {
  std::string input;    // the case or mesh file the run read
  std::string version;  // breach's version, e.g. "0.1.0"
};

// The whole result as JSON: conventions, rho, g, depth (null: infinite), reference point, panel
// counts, symmetry, formulation, headings (deg), A(0), A(inf), mass and stiffness when given, and
// per frequency A, B, excitation and its parts, Haskind, RAO, field points, rcond, seconds and
// from_checkpoint.
nlohmann::json BemResultJson(const bem::Sweep& sweep, const bem::SweepResult& result, const BemRunInfo& info);

// Writes `path` (.json or .h5) atomically; InputError naming the file for another extension.
void WriteBemResult(const std::string& path, const bem::Sweep& sweep, const bem::SweepResult& result,
                    const BemRunInfo& info);

// An observer that writes the result file when the sweep finishes (register it before the
// checkpoint, which removes itself then).
class BemResultWriter : public bem::SweepObserver {
 public:
  BemResultWriter(std::string path, const bem::Sweep& sweep, BemRunInfo info);
  void OnFinished(const bem::SweepResult& result) override { WriteBemResult(path_, sweep_, result, info_); }

 private:
  std::string path_;
  const bem::Sweep& sweep_;
  BemRunInfo info_;
};

}  // namespace breach::database
