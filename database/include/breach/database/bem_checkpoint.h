// The checkpoint of a panel-method sweep (docs/formats.md), an observer of bem::Sweep: the run's key
// (everything that decides its numbers except the frequency list), the two frequency limits and
// every finished frequency, rewritten atomically after each one. A run that stops (an error,
// Ctrl-C, a time limit) loses at most the frequency it was solving; the same run resumes from it.
// The file is removed when the sweep finishes (register the result writer before it).
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "breach/bem/sweep.h"

namespace breach::database {

// Everything that decides a sweep's numbers except its frequency list: program, geometry hash,
// panel counts, rho, g, depth, reference point, headings, field points, symmetry, formulation,
// mass and stiffness.
nlohmann::json SweepKey(const bem::Sweep& sweep, const std::string& program);

class BemCheckpoint : public bem::SweepObserver {
 public:
  // Reads `path` if it exists (unless `restart`): InputError, naming the file, if it cannot be
  // read or was written for another run (the key's differing entries are listed).
  // keep_when_finished: the file stays when the sweep finishes (a database's parts, which its
  // build removes once the database is written).
  BemCheckpoint(std::string path, nlohmann::json key, bool restart, bool keep_when_finished = false);

  const std::string& path() const { return path_; }
  std::size_t loaded_frequencies() const { return loaded_; }
  bool has_limits() const { return limits_.has_value(); }

  // Takes in the limits and the frequencies of another checkpoint of the same run (a rank's part
  // of a distributed sweep) that this one lacks, and saves. InputError, naming the file, for one
  // that cannot be read or belongs to another run.
  void Absorb(const std::string& other_path);

  const bem::FrequencyLimits* StoredLimits() const override { return limits_ ? &*limits_ : nullptr; }
  // The finished frequency equal to omega (bit for bit), or nullptr.
  const bem::FrequencyRecord* Find(double omega_rad_s) const override;
  void OnLimits(const bem::FrequencyLimits& limits, bool stored, double seconds) override;  // saves
  void OnFrequency(const bem::FrequencyRecord& record, bool stored, std::size_t solved,
                   std::size_t to_solve) override;           // saves
  void OnFinished(const bem::SweepResult& result) override;  // removes the file (unless kept)

 private:
  void Save() const;

  std::string path_;
  nlohmann::json key_;
  std::optional<bem::FrequencyLimits> limits_;
  std::vector<bem::FrequencyRecord> done_;
  std::size_t loaded_ = 0;
  bool keep_ = false;
};

}  // namespace breach::database
