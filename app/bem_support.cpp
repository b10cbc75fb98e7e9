#include "bem_support.h"

#include <filesystem>

#include "breach/core/atomic_file.h"
#include "breach/core/error.h"

namespace breach::app {

void CheckBemRequest(const BemRequest& a) {
  using core::InputError;
  const bool source = a.formulation == "source";
  if (!source && a.formulation != "potential") throw InputError("--formulation: expected 'potential' or 'source', found '" + a.formulation + "'");
  const std::string lid_mode = a.lid.empty() ? (source ? "none" : "auto") : a.lid;  // the source formulation has no lid
  const bool lid_file = lid_mode != "auto" && lid_mode != "none";
  if (lid_file && !std::filesystem::exists(lid_mode))
    throw InputError("--lid: expected auto, none or a mesh file of lid panels, found '" + lid_mode + "' (no such file)");
  if (source && lid_mode == "auto")
    throw InputError("--lid auto: the source formulation has no irregular-frequency removal; use --lid none or the potential formulation");
  const std::string out_ext = core::FileExtension(a.output);
  if (!a.output.empty() && out_ext != "json" && out_ext != "h5")
    throw InputError("-o: the result file must end in .json or .h5, found '" + a.output + "'", {a.output, 0, 0, -1});
  if (!a.plot.empty() && core::FileExtension(a.plot) != "png") throw InputError("--plot: the picture must end in .png, found '" + a.plot + "'", {a.plot, 0, 0, -1});
  if (a.time_limit_s && a.output.empty())
    throw InputError("--time-limit: needs -o (the finished frequencies are kept in the checkpoint next to the result file)");
  if (a.time_limit_s && !(*a.time_limit_s >= 0.0)) throw InputError("--time-limit: expected seconds >= 0, found " + std::to_string(*a.time_limit_s));
}

}  // namespace breach::app
