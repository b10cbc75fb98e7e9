// The main job's documents (`breach run`): summary.json (the key figures a user compares between
// designs) and report.html (self-contained: the pictures embedded, readable offline and
// printable), from the run's summary.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "breach/report/run.h"

namespace breach::report {

// The key figures: intact equilibrium and GM, the IMO criteria (pass/fail per criterion), the
// damaged equilibrium, GM and SOLAS s-factor, the roll natural periods, the time-domain outcome
// (TTC or survived). Numbers in SI, angles in degrees (keys say so).
nlohmann::json SummaryJson(const RunSummary& run);

// report.html: method, inputs, conventions and units, the figures above in tables, every picture
// of the run embedded (PNG as data: URIs), the warnings collected during the run and the files
// written. Written atomically.
void WriteRunHtml(const std::string& path, const RunSummary& run, const std::vector<std::string>& warnings,
                  const std::vector<std::string>& files);

}  // namespace breach::report
