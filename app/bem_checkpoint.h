// The checkpoint of a `breach bem` sweep (docs/formats.md): the run's key (everything that decides
// its numbers except the frequency list), the two frequency limits and every finished frequency,
// rewritten atomically after each one. A run that stops (an error, Ctrl-C, --time-limit) loses at
// most the frequency it was solving; the same command resumes from it.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "breach/bem/solver.h"

namespace breach::app {

// Pressure and elevation at the field points (points x headings): body held fixed, and free in its
// RAO motions (empty without a mass matrix).
struct BemFieldResult {
  Eigen::MatrixXcd p_fixed, p_free, eta_fixed, eta_free;
};

struct BemFrequencyRecord {
  bem::FrequencyResult result;  // without the panel potentials
  std::optional<bem::Matrix6Xcd> rao;
  std::optional<BemFieldResult> field;
};

class BemCheckpoint {
 public:
  // Reads `path` if it exists (unless `restart`): InputError, naming the file, if it cannot be
  // read or was written for another run (the key's differing entries are listed).
  BemCheckpoint(std::string path, nlohmann::json key, bool restart);

  const std::string& path() const { return path_; }
  std::size_t loaded_frequencies() const { return loaded_; }

  bool has_limits() const { return limits_.has_value(); }
  const bem::Matrix6d& zero_frequency() const { return limits_->first; }
  const bem::Matrix6d& infinite_frequency() const { return limits_->second; }
  void SetLimits(const bem::Matrix6d& zero, const bem::Matrix6d& infinite);  // and saves

  // The finished frequency equal to omega (bit for bit), or nullptr.
  const BemFrequencyRecord* Find(double omega) const;
  void Add(BemFrequencyRecord record);  // and saves (potentials are not kept: leave them empty)

  // After the results are written: the checkpoint is no longer needed.
  void Remove();

 private:
  void Save() const;

  std::string path_;
  nlohmann::json key_;
  std::optional<std::pair<bem::Matrix6d, bem::Matrix6d>> limits_;
  std::vector<BemFrequencyRecord> done_;
  std::size_t loaded_ = 0;
};

}  // namespace breach::app
