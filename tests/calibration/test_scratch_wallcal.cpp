#include "closure_column_support.hpp"
TEST(Scratch, WallCal) {
  for (const char* name : {"column_H20_R1", "column_H20_R1.25", "column_H20_R1.5", "column_H20_R1.5_seed2", "column_H20_R1.5_W16", "column_H20_R2", "column_H20_R1.5_27deg", "column_H30_R1.5"}) {
    const fs::path ref = kSource / "cases/closure/reference" / name;
    const Table si = read_csv(ref / "si.csv");
    std::vector<double> t, sd;
    for (const auto& r : si.rows) t.push_back(r[si.col("t")]), sd.push_back(r[si.col("si")]);
    std::printf("[wallcal] %-24s", name);
    for (const char* cal : {"calibration/columns_si.toml", "/work/data/columns_si_wall.toml"}) {
      const std::string cp = cal[0] == '/' ? std::string(cal) : (kSource / cal).string();
      const granrt::Case c = granrt::load_case((kSource / (std::string("cases/closure/") + name + ".toml")).string(), {"continuum.calibration=" + cp});
      const int nz = 200;
      const st::ColumnModel m0 = st::ColumnModel::from_case(c);
      const DemColumnState s0 = dem_column_state(ref / "run", st::BaseColumn(c, m0, nz), t.front());
      auto r = run_column(c, t, nz, s0.c, [](st::ColumnModel&) {});
      const size_t n_last = std::max<size_t>(1, t.size() / 5);
      double fd = 0, fc = 0;
      for (size_t i = t.size() - n_last; i < t.size(); ++i) fd += sd[i] / n_last, fc += r.si[i] / n_last;
      std::printf(" | %s t_half %.2f / %.2f = %.3f, final %.3f / %.3f", cal[0] == '/' ? "wall" : "si", half_time(t, r.si, fc), half_time(t, sd, fd), half_time(t, r.si, fc) / half_time(t, sd, fd), fc, fd);
      std::fflush(stdout);
    }
    std::printf("\n");
  }
}
