// granrt compare RUN_DIR...: the same diagnostics side by side (table + overlay figures).
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "commands.hpp"
#include "granrt/diagnostics/summary.hpp"
#include "granrt/errors.hpp"
#include "granrt/run_directory.hpp"
#include "granrt/run_output.hpp"
#include "granrt/run_record.hpp"

namespace fs = std::filesystem;

namespace granrt::cmd {

int compare(const cli::Args& a) {
  std::vector<RunRecord> runs;
  for (const auto& d : a.positional) runs.push_back(load_run(d));
  // "The same case" means the same physics: warn when the case hashes differ.
  const std::vector<std::string> ignore = {"run.", "title", "description", "continuum.", "dem.", "stability.", "diagnostics."};
  for (size_t j = 1; j < runs.size(); ++j) {
    if (runs[j].the_case.hash(ignore) != runs[0].the_case.hash(ignore)) {
      std::string keys;
      for (const auto& k : runs[0].the_case.differing_keys(runs[j].the_case)) {
        bool skip = false;
        for (const auto& p : ignore) skip |= k.rfind(p, 0) == 0;
        if (!skip) keys += " " + k;
      }
      std::cerr << "granrt compare: warning: " << runs[j].dir << " is not the same physical case as " << runs[0].dir
                << " (differs in:" << keys << ")\n";
    }
  }
  std::string out = a.run.out_dir;
  if (out.empty()) {
    out = "runs/compare";
    for (const auto& r : runs) out += "-" + fs::path(r.dir).filename().string();
  }
  RunDirectory dir(out, a.run.force);
  std::ostringstream csv;
  csv << "run,solver,case,t_end_s,si_initial,si_max,si_final,unstable,onset_time_s,wavelength_over_H,"
         "final_wavelength_over_H,mean_downslope_speed_m_s,max_transverse_speed_over_mean_downslope\n";
  Json all = Json::object();
  Json list = Json::array();
  auto num = [](Json& j, const char* k) { return j[k].dump(0).substr(0, j[k].dump(0).size() - 1); };
  for (const auto& r : runs) {
    Json s = summarize(r);
    s["run_dir"] = r.dir;
    csv << r.dir << "," << r.solver << "," << r.the_case.name;
    for (const char* k : {"t_end_s", "si.initial", "si.max", "si.final", "unstable", "onset_time_s", "wavelength_over_H",
                          "final_wavelength_over_H", "mean_downslope_speed_m_s", "max_transverse_speed_over_mean_downslope"})
      csv << "," << num(s, k);
    csv << "\n";
    list.push_back(s);
  }
  all["runs"] = list;
  dir.write_text("compare.csv", csv.str());
  dir.write_text("compare.json", all.dump());
  std::string listfile;
  for (const auto& r : runs) listfile += fs::absolute(r.dir).string() + "\n";
  dir.write_text("runs.txt", listfile);
  // Overlay figures (SI(t), A(t)) through the same plotting script.
  std::string py = fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
  const std::string script = std::string(GRANRT_SOURCE_DIR) + "/scripts/plot_compare.py";
  std::string cmd = py + " '" + script + "' '" + dir.path() + "' > '" + dir.path() + "/figures/plot.log' 2>&1";
  if (std::system(cmd.c_str()) != 0) std::cerr << "granrt compare: figures failed; see " << dir.path() << "/figures/plot.log\n";
  std::cout << csv.str() << "granrt compare: table in " << dir.path() << "/compare.csv\n";
  return 0;
}

}  // namespace granrt::cmd
