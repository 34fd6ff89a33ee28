// granrt calibrate RUN_DIR... end to end on synthetic DEM run directories with known
// closures (synthetic_dem_run.hpp), and the bad-input contract: missing data, a flow
// that never became steady, too few points -> a clear message and no file.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>

#include "granrt/atomic_file.hpp"
#include "granrt/calibration/calibrate_runs.hpp"
#include "granrt/errors.hpp"
#include "synthetic_dem_run.hpp"

using namespace granrt::calibration;
using granrt::calibration::testing::SyntheticRunSpec;
using granrt::calibration::testing::SyntheticTruth;
using granrt::calibration::testing::write_synthetic_run;
namespace fs = std::filesystem;

namespace {

const std::vector<double> kSlopes = {22, 24, 26, 28, 30};

std::string fmt(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

std::vector<std::string> base_overrides() { return {"geometry.H=10", "geometry.W=10", "geometry.L=8", "run.output_interval=0.25"}; }

// The suite's layout: pure small, pure large and three mixtures at every slope, plus
// segregation runs at R_rho = 1 and 2.
std::vector<std::string> make_set(const fs::path& root, const SyntheticTruth& truth, const std::vector<double>& slopes,
                                  double szz_over_p = 1.0) {
  std::vector<std::string> dirs;
  unsigned seed = 100;
  auto add = [&](const std::string& name, std::vector<std::string> ov, double c_slope, double pure_c) {
    SyntheticRunSpec s;
    s.overrides = base_overrides();
    s.overrides.insert(s.overrides.end(), ov.begin(), ov.end());
    s.overrides.push_back("initial.seed=" + std::to_string(seed));
    s.c_slope = c_slope;
    s.pure_c = pure_c;
    s.szz_over_p = szz_over_p;
    s.seed = seed++;
    const std::string d = (root / name).string();
    write_synthetic_run(d, s, truth);
    dirs.push_back(d);
  };
  for (double th : slopes) {
    const std::string t = "geometry.theta_deg=" + fmt(th);
    add("small_" + fmt(th), {t, "material.size_ratio=1", "material.density_ratio=1"}, 0, 0);
    add("large_" + fmt(th),
        {t, "material.d_small=0.012", "material.rho_small=1962", "material.size_ratio=1", "material.density_ratio=1"}, 0, 1);
    for (double c : {0.25, 0.5, 0.75}) add("mix_" + fmt(c) + "_" + fmt(th), {t, "initial.large_fraction=" + fmt(c)}, 0.6, 0);
  }
  for (double R : {1.0, 2.0})
    add("seg_" + fmt(R), {"geometry.theta_deg=25", "material.density_ratio=" + fmt(R), "initial.large_fraction=0.5"}, 0.8, 0);
  return dirs;
}

class RunCalibrate : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = fs::temp_directory_path() / ("granrt_calib_e2e_" + std::to_string(::getpid()));
    fs::remove_all(root_);
    fs::create_directories(root_);
    dirs_ = make_set(root_ / "runs", truth_, kSlopes);
  }
  static void TearDownTestSuite() { fs::remove_all(root_); }
  static inline fs::path root_;
  static inline std::vector<std::string> dirs_;
  static inline SyntheticTruth truth_;
};

}  // namespace

TEST_F(RunCalibrate, RecoversTheSyntheticClosuresAndWritesALoadableFile) {
  const std::string out = (root_ / "cal" / "synthetic.toml").string();
  ASSERT_EQ(run_calibrate(dirs_, out, false), 0);
  const auto cal = granrt::continuum::load_calibration(out);
  EXPECT_EQ(cal.name, "synthetic");
  auto near = [&](const std::string& name, double truth) {
    const auto& e = cal.entries.at(name);
    EXPECT_GT(e.std_error, 0.0) << name;
    EXPECT_LT(std::abs(e.value - truth), 4 * e.std_error) << name << " = " << e.value << " +- " << e.std_error
                                                          << ", true " << truth;
    EXPECT_EQ(e.source, "granrt DEM calibration") << name;
    EXPECT_FALSE(e.fit_range.empty()) << name;
    EXPECT_NE(e.provenance.find("listed in [provenance]"), std::string::npos) << name << ": " << e.provenance;
  };
  near("rheology.mu_s", truth_.mu_of_i.mu_s);
  near("rheology.mu_2", truth_.mu_of_i.mu_2);
  near("rheology.I_0", truth_.mu_of_i.I_0);
  near("diffusion.kappa_x", truth_.kappa_x);
  near("diffusion.kappa_z", truth_.kappa_z);
  // The fan truth (literature coefficients, l = d_small) is the chosen law.
  EXPECT_EQ(cal.settings.at("segregation.law"), "fan");
  EXPECT_EQ(cal.settings.at("segregation.length_scale"), "d_small");
  EXPECT_EQ(cal.settings.at("segregation.pressure_weakening"), "false");
  near("segregation.C_size", truth_.seg.C_size);
  near("segregation.C_dens", truth_.seg.C_dens);
  // Packing at I_ref = I(tan 23 deg) of the true mu(I): phi(c) + phi_1 I_ref.
  const double I_ref = truth_.mu_of_i.I_of_slope(23.0 * std::numbers::pi / 180.0);
  near("packing.phi_small", truth_.packing.phi_small + truth_.phi_1 * I_ref);
  near("packing.phi_large", truth_.packing.phi_large + truth_.phi_1 * I_ref);
  near("packing.mix_excess", truth_.packing.mix_excess);
  // Not measured: the literature viscosity, said so.
  EXPECT_NE(cal.entries.at("viscosity.factor").provenance.find("not measured"), std::string::npos);
  // I range covered: the five slopes span I(tan 22 deg) .. I(tan 30 deg).
  const std::string fr = cal.entries.at("rheology.mu_s").fit_range;
  EXPECT_NE(fr.find("I in ["), std::string::npos) << fr;
  // Provenance table and figures.
  const std::string text = granrt::read_file(out);
  // Provenance once per file: one row per run in [provenance], not repeated under every entry.
  for (const auto& d : dirs_) EXPECT_NE(text.find(repository_relative(d)), std::string::npos) << d;
  const std::string first_run = repository_relative(dirs_.front());
  size_t count = 0;
  for (size_t pos = text.find(first_run); pos != std::string::npos; pos = text.find(first_run, pos + 1)) ++count;
  EXPECT_EQ(count, 1u) << "the run list is repeated";
  EXPECT_NE(text.find("case_hashes = ["), std::string::npos);
  EXPECT_NE(text.find("seeds = [100, 101"), std::string::npos);
  const fs::path fig = root_ / "cal" / "synthetic-figures";
  EXPECT_TRUE(fs::exists(fig / "fits.json"));
  if (std::system("/usr/bin/python3 -c 'import matplotlib' >/dev/null 2>&1") == 0) {
    for (const char* png : {"mu_of_i.png", "packing.png", "diffusion.png", "segregation.png", "segregation_laws.png"})
      EXPECT_TRUE(fs::exists(fig / png)) << png;
  }
  // An existing output is not replaced without --force, and is with it.
  EXPECT_THROW(run_calibrate(dirs_, out, false), granrt::InputError);
  EXPECT_EQ(run_calibrate(dirs_, out, true), 0);
}

// --law writes the named candidate instead of the AICc choice, and says so.
TEST_F(RunCalibrate, ANamedLawReplacesTheAiccChoice) {
  const std::string out = (root_ / "cal" / "named.toml").string();
  CalibrationOptions opt;
  opt.segregation_law = "fan/d_bar";
  ASSERT_EQ(run_calibrate(dirs_, out, false, opt), 0);
  const auto cal = granrt::continuum::load_calibration(out);
  EXPECT_EQ(cal.settings.at("segregation.law"), "fan");
  EXPECT_EQ(cal.settings.at("segregation.length_scale"), "d_bar");
  EXPECT_EQ(cal.settings.at("segregation.pressure_weakening"), "false");
  const std::string text = granrt::read_file(out);
  EXPECT_NE(text.find("chosen by the user (--law)"), std::string::npos);
  EXPECT_NE(text.find("for the AICc choice fan/d_small"), std::string::npos) << "the synthetic truth is fan/d_small";
  // A law the data reject is refused with the fit's reason, and nothing is written.
  opt.segregation_law = "fan/d_bar/pressure";
  const std::string out2 = (root_ / "cal" / "rejected.toml").string();
  try {
    run_calibrate(dirs_, out2, false, opt);
    FAIL() << "a rejected law was written";
  } catch (const FitRejected& e) {
    EXPECT_NE(std::string(e.what()).find("no pressure weakening in the data"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(out2));
}

// mu(I) is fitted as the ratio the continuum imposes, tau / sigma_zz, with I from sigma_zz: for
// layers with sigma_zz = 1.1 p and tau = mu_true(I_p) p the fit returns mu_s / 1.1, mu_2 / 1.1
// and I_0 / sqrt(1.1); with normal_stress_pressure = false it returns the tau / p truth.
TEST_F(RunCalibrate, MuOfIIsTheRatioTheContinuumImposes) {
  const double k = 1.1;
  const auto dirs = make_set(root_ / "aniso", truth_, kSlopes, k);
  const std::string out = (root_ / "cal" / "aniso.toml").string();
  ASSERT_EQ(run_calibrate(dirs, out, false), 0);
  const auto cal = granrt::continuum::load_calibration(out);
  auto near = [&](const std::string& name, double want) {
    const auto& e = cal.entries.at(name);
    EXPECT_LT(std::abs(e.value - want), 4 * e.std_error) << name << " = " << e.value << " +- " << e.std_error << ", want " << want;
  };
  near("rheology.mu_s", truth_.mu_of_i.mu_s / k);
  near("rheology.mu_2", truth_.mu_of_i.mu_2 / k);
  near("rheology.I_0", truth_.mu_of_i.I_0 / std::sqrt(k));
  CalibrationOptions opt;
  opt.samples.normal_stress_pressure = false;
  ASSERT_EQ(run_calibrate(dirs, (root_ / "cal" / "aniso_p.toml").string(), false, opt), 0);
  const auto cal_p = granrt::continuum::load_calibration((root_ / "cal" / "aniso_p.toml").string());
  const auto& ms = cal_p.entries.at("rheology.mu_s");
  EXPECT_LT(std::abs(ms.value - truth_.mu_of_i.mu_s), 4 * ms.std_error) << ms.value;
}

TEST_F(RunCalibrate, FlowThatNeverBecameSteadyIsRejectedAndNothingWritten) {
  SyntheticRunSpec s;
  s.overrides = base_overrides();
  s.overrides.push_back("geometry.theta_deg=31");
  s.speed_growth = 0.5;  // the mean speed keeps growing by 50% per second
  const std::string bad = (root_ / "accelerating").string();
  write_synthetic_run(bad, s, truth_);
  std::vector<std::string> dirs = dirs_;
  dirs.push_back(bad);
  const std::string out = (root_ / "never.toml").string();
  try {
    run_calibrate(dirs, out, false);
    FAIL() << "an accelerating flow was accepted";
  } catch (const granrt::InputError& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("accelerating"), std::string::npos) << w;
    EXPECT_NE(w.find("never became steady"), std::string::npos) << w;
  }
  EXPECT_FALSE(fs::exists(out));
}

// The suite's mode (SampleOptions::unsteady_segregation_only): an accelerating run and a
// stopped run among steady ones do not abort the calibration. The accelerating run keeps
// only its segregation samples, the stopped one gives none; both are named in the file's
// notes, and the coefficients still come out within 4 stderr of the truth.
TEST_F(RunCalibrate, SuiteModeExcludesUnsteadyRunsAndSaysSo) {
  SyntheticRunSpec acc;
  acc.overrides = base_overrides();
  acc.overrides.push_back("geometry.theta_deg=31");
  acc.speed_growth = 0.5;
  const std::string fast = (root_ / "suite_accelerating").string();
  write_synthetic_run(fast, acc, truth_);
  SyntheticRunSpec stop;
  stop.overrides = base_overrides();
  stop.speed_growth = -1.0 / 7.5;  // U(t) = U0 (1 - t/7.5): mean zero over the window t in [5, 10] s
  const std::string slow = (root_ / "suite_stopping").string();
  write_synthetic_run(slow, stop, truth_);
  std::vector<std::string> dirs = dirs_;
  dirs.push_back(fast);
  dirs.push_back(slow);
  const std::string out = (root_ / "suite_mode.toml").string();
  CalibrationOptions opt;
  opt.samples.unsteady_segregation_only = true;
  ASSERT_EQ(run_calibrate(dirs, out, false, opt), 0);
  const std::string text = granrt::read_file(out);
  EXPECT_NE(text.find("suite_accelerating: segregation samples only (the flow never became steady"), std::string::npos)
      << text.substr(0, 2000);
  EXPECT_NE(text.find("suite_stopping: excluded from every fit (the flow has stopped"), std::string::npos)
      << text.substr(0, 2000);
  const auto cal = granrt::continuum::load_calibration(out);
  for (const auto& [name, truth] : std::vector<std::pair<std::string, double>>{
           {"rheology.mu_s", truth_.mu_of_i.mu_s}, {"diffusion.kappa_z", truth_.kappa_z}, {"segregation.C_size", truth_.seg.C_size}}) {
    const auto& e = cal.entries.at(name);
    EXPECT_LT(std::abs(e.value - truth), 4 * e.std_error) << name << " = " << e.value << " +- " << e.std_error;
  }
}

// Transversely forced runs (dem.transverse_forcing != 0) measure viscosity.factor: two pure-phase
// runs whose synthetic transverse viscosity is 0.8 x secant, added to the set. The file then
// holds the measured factor (within 4 stderr of 0.8, source granrt DEM calibration, fit range
// naming the layers) instead of the literature default; the forced runs feed no other fit.
TEST_F(RunCalibrate, ForcedRunsMeasureTheViscosityFactor) {
  std::vector<std::string> dirs = dirs_;
  for (double th : {24.0, 26.0}) {
    SyntheticRunSpec f;
    f.overrides = base_overrides();
    f.overrides.push_back("material.size_ratio=1");
    f.overrides.push_back("material.density_ratio=1");
    f.overrides.push_back("geometry.theta_deg=" + fmt(th));
    f.overrides.push_back("dem.transverse_forcing=0.3");
    f.viscosity_factor = 0.8;
    f.seed = static_cast<unsigned>(900 + th);
    const std::string d = (root_ / ("forced_th" + fmt(th))).string();
    write_synthetic_run(d, f, truth_);
    dirs.push_back(d);
  }
  const std::string out = (root_ / "forced.toml").string();
  ASSERT_EQ(run_calibrate(dirs, out, false), 0);
  const auto cal = granrt::continuum::load_calibration(out);
  const auto& e = cal.entries.at("viscosity.factor");
  std::printf("[forced] viscosity.factor = %.4f +- %.4f (truth 0.8); %s\n", e.value, e.std_error, e.fit_range.c_str());
  EXPECT_GT(e.std_error, 0.0);
  EXPECT_LT(std::abs(e.value - 0.8), 4 * e.std_error);
  EXPECT_EQ(e.source, "granrt DEM calibration");
  EXPECT_NE(e.fit_range.find("transverse forcing"), std::string::npos) << e.fit_range;
  // The other fits are those of the unforced set: mu_s unchanged to round-off.
  ASSERT_EQ(run_calibrate(dirs_, (root_ / "unforced.toml").string(), true), 0);
  const auto base = granrt::continuum::load_calibration((root_ / "unforced.toml").string());
  EXPECT_DOUBLE_EQ(cal.entries.at("rheology.mu_s").value, base.entries.at("rheology.mu_s").value);
}

TEST_F(RunCalibrate, StoppedFlowIsRejected) {
  SyntheticRunSpec s;
  s.overrides = base_overrides();
  s.speed_growth = -1.0 / 2.0;  // U(t) = 0.3 (1 - t/2): zero at the end of the 2 s run
  const std::string bad = (root_ / "stopping").string();
  write_synthetic_run(bad, s, truth_);
  try {
    run_calibrate({bad}, (root_ / "stop.toml").string(), false);
    FAIL();
  } catch (const granrt::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("stopping"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(root_ / "stop.toml"));
}

TEST_F(RunCalibrate, MissingDataIsNamed) {
  // No /layers in data.h5.
  const fs::path d = root_ / "nolayers";
  fs::create_directories(d);
  fs::copy_file(fs::path(dirs_[0]) / "case.resolved.toml", d / "case.resolved.toml");
  fs::copy_file(fs::path(dirs_[0]) / "timeseries.csv", d / "timeseries.csv");
  {
    granrt::H5File f((d / "data.h5").string());
    f.write_attribute("/", "solver", std::string("dem"));
    f.write_attribute("/", "case_name", std::string("nolayers"));
    f.write("/grid/x", std::vector<double>{0.5}, {1});
    f.write_attribute("/grid", "W", 0.06);
    f.close();
  }
  try {
    run_calibrate({d.string()}, (root_ / "x.toml").string(), false);
    FAIL();
  } catch (const granrt::InputError& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("no /layers"), std::string::npos) << w;
    EXPECT_NE(w.find("/layers/large/dz_mean"), std::string::npos) << w;
  }
  // No timeseries.csv.
  const fs::path d2 = root_ / "nots";
  fs::create_directories(d2);
  fs::copy_file(fs::path(dirs_[0]) / "case.resolved.toml", d2 / "case.resolved.toml");
  fs::copy_file(fs::path(dirs_[0]) / "data.h5", d2 / "data.h5");
  try {
    run_calibrate({d2.string()}, (root_ / "x.toml").string(), false);
    FAIL();
  } catch (const granrt::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("timeseries.csv"), std::string::npos) << e.what();
  }
  EXPECT_THROW(run_calibrate({(root_ / "does_not_exist").string()}, (root_ / "x.toml").string(), false),
               granrt::InputError);
  EXPECT_THROW(run_calibrate({}, (root_ / "x.toml").string(), false), granrt::InputError);
  EXPECT_FALSE(fs::exists(root_ / "x.toml"));
}

TEST_F(RunCalibrate, OneSlopeCannotDetermineMuOfI) {
  // Every run at 25 deg: one inertial number -> the mu(I) fit is rejected, no file.
  const auto dirs = make_set(root_ / "one_slope", truth_, {25.0});
  const std::string out = (root_ / "one.toml").string();
  try {
    run_calibrate(dirs, out, false);
    FAIL() << "mu(I) from one slope accepted";
  } catch (const FitRejected& e) {
    EXPECT_NE(std::string(e.what()).find("mu(I)"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(out));
}

// --fit segregation,diffusion --base default: only the segregation runs (one slope: mu(I) could
// not be fitted from them) give segregation and diffusion; rheology and packing are the base's,
// value and stderr unchanged, and say where they came from.
TEST_F(RunCalibrate, FitSubsetKeepsTheOtherClosuresFromTheBase) {
  std::vector<std::string> seg_runs;
  for (const auto& d : dirs_)
    if (fs::path(d).filename().string().rfind("seg_", 0) == 0) seg_runs.push_back(d);
  ASSERT_EQ(seg_runs.size(), 2u);
  const std::string out = (root_ / "subset.toml").string();
  CalibrationOptions opt;
  opt.fit = parse_fit_list("segregation,diffusion");
  EXPECT_THROW(run_calibrate(seg_runs, out, false, opt), granrt::InputError);  // no --base
  EXPECT_FALSE(fs::exists(out));
  opt.base = "default";
  ASSERT_EQ(run_calibrate(seg_runs, out, false, opt), 0);
  const auto cal = granrt::continuum::load_calibration(out);
  const auto def = granrt::continuum::load_calibration("default");
  for (const char* k : {"rheology.mu_s", "rheology.mu_2", "rheology.I_0", "packing.phi_small", "packing.phi_large",
                        "packing.mix_excess"}) {
    EXPECT_EQ(cal.entries.at(k).value, def.entries.at(k).value) << k;
    EXPECT_EQ(cal.entries.at(k).std_error, def.entries.at(k).std_error) << k;
    EXPECT_NE(cal.entries.at(k).provenance.find("from calibration 'default'"), std::string::npos)
        << k << ": " << cal.entries.at(k).provenance;
  }
  for (const char* k : {"diffusion.kappa_z", "segregation.C_size", "segregation.C_dens"}) {
    EXPECT_EQ(cal.entries.at(k).source, "granrt DEM calibration") << k;
    EXPECT_NE(cal.entries.at(k).provenance.find("listed in [provenance]"), std::string::npos) << k;
  }
  EXPECT_LT(std::abs(cal.entries.at("diffusion.kappa_z").value - truth_.kappa_z),
            4 * cal.entries.at("diffusion.kappa_z").std_error);
  EXPECT_THROW(parse_fit_list("segregation,viscosity"), granrt::InputError);
  EXPECT_THROW(parse_fit_list(""), granrt::InputError);
}

// --fit packing --base default: phi(c, I) from the layer history in blocks of outputs, in flows
// whose speed still drifts (segregating columns): the synthetic mixtures at every slope, made
// unsteady, recover the true packing; rheology comes from the base, and the packing is written
// at I(tan 23 deg) of the base's mu(I).
TEST_F(RunCalibrate, PackingFromTheLayerHistoryOfUnsteadyFlows) {
  const fs::path root = root_ / "packing_unsteady";
  std::vector<std::string> runs;
  unsigned seed = 500;
  for (double th : kSlopes)
    for (double c : {0.25, 0.5, 0.75}) {
      SyntheticRunSpec s;
      s.overrides = base_overrides();
      s.overrides.push_back("geometry.theta_deg=" + fmt(th));
      s.overrides.push_back("initial.large_fraction=" + fmt(c));
      s.overrides.push_back("initial.seed=" + std::to_string(seed));
      s.c_slope = 0.6;
      s.speed_growth = 0.05;  // 5 %/s: never steady by the rheology's criterion
      s.seed = seed++;
      const std::string d = (root / ("mix_" + fmt(c) + "_" + fmt(th))).string();
      write_synthetic_run(d, s, truth_);
      runs.push_back(d);
    }
  CalibrationOptions opt;
  opt.fit = parse_fit_list("rheology");
  opt.base = "default";
  EXPECT_THROW(calibrate_runs(runs, opt), granrt::InputError);  // the steady-window packing refuses them
  opt.fit = parse_fit_list("packing");
  const CalibrationReport rep = calibrate_runs(runs, opt);
  const PackingFit& pf = rep.packing_fit;
  ASSERT_TRUE(pf.dilatancy);
  EXPECT_GT(rep.packing.size(), 100u);
  const std::pair<const char*, double> truth[] = {{"phi_small", truth_.packing.phi_small},
                                                  {"phi_large", truth_.packing.phi_large},
                                                  {"mix_excess", truth_.packing.mix_excess},
                                                  {"phi_I", truth_.phi_1}};
  for (const auto& [name, v] : truth)
    EXPECT_LT(std::abs(pf.fit.value(name) - v), 4 * pf.fit.std_error(name))
        << name << " = " << pf.fit.value(name) << " +- " << pf.fit.std_error(name) << ", true " << v;
  const auto def = granrt::continuum::load_calibration("default");
  const double ms = def.entries.at("rheology.mu_s").value, m2 = def.entries.at("rheology.mu_2").value,
               I0 = def.entries.at("rheology.I_0").value, mu_ref = std::tan(23.0 * std::numbers::pi / 180.0);
  EXPECT_NEAR(rep.I_ref, I0 * (mu_ref - ms) / (m2 - mu_ref), 1e-12);
  EXPECT_EQ(rep.results.entries.at("rheology.mu_s").value, ms);
  EXPECT_NEAR(rep.results.entries.at("packing.phi_large").value,
              pf.fit.value("phi_large") + pf.fit.value("phi_I") * rep.I_ref, 1e-12);
  // A run whose layers bin phi some other way is refused, naming the run and the method.
  SyntheticRunSpec bad;
  bad.overrides = base_overrides();
  bad.phi_method = "centre";
  const std::string bad_dir = (root / "centre_binned").string();
  write_synthetic_run(bad_dir, bad, truth_);
  try {
    calibrate_runs({bad_dir}, opt);
    FAIL() << "a centre-binned run was accepted";
  } catch (const granrt::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("centre_binned"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("phi_method 'centre'"), std::string::npos) << e.what();
  }
}

// --from with the layer segregation samples: columns whose drift was 3x the law's over the
// first 5 s (a transient that segregates faster than the late state at the same local c,
// gammadot, p). Fitted over the whole run, C_size comes out biased high by many standard
// errors; from t >= 5 s on, the late law is recovered within 4 standard errors, with only the
// late samples and a note that says so.
// (Not on the fixture: it needs only its own four runs.)
TEST(RunCalibrateFrom, KeepsOnlyTheLateLayerDriftsOfAnAgeingColumn) {
  const fs::path root = fs::temp_directory_path() / ("granrt_calib_ageing_" + std::to_string(::getpid()));
  fs::remove_all(root);
  const SyntheticTruth truth_;
  std::vector<std::string> runs;
  unsigned seed = 700;
  for (double R : {1.0, 2.0})
    for (double c : {0.4, 0.6}) {
      SyntheticRunSpec s;
      s.overrides = base_overrides();
      s.overrides.push_back("geometry.theta_deg=25");
      s.overrides.push_back("material.density_ratio=" + fmt(R));
      s.overrides.push_back("initial.large_fraction=" + fmt(c));
      s.overrides.push_back("initial.seed=" + std::to_string(seed));
      s.c_slope = 0.8;
      s.early_factor = 3.0;
      s.early_until_s = 5.0;
      s.seed = seed++;
      const std::string d = (root / ("seg_" + fmt(R) + "_" + fmt(c))).string();
      write_synthetic_run(d, s, truth_);
      runs.push_back(d);
    }
  CalibrationOptions opt;
  opt.fit = parse_fit_list("segregation");
  opt.base = "default";
  opt.segregation_law = "fan/d_small";
  const CalibrationReport all = calibrate_runs(runs, opt);
  opt.from_s = 5.0;
  const CalibrationReport late = calibrate_runs(runs, opt);
  auto entry = [](const CalibrationReport& r, const char* k) { return r.results.entries.at(k); };
  const auto all_size = entry(all, "segregation.C_size"), late_size = entry(late, "segregation.C_size");
  EXPECT_GT(all_size.value - truth_.seg.C_size, 10 * all_size.std_error)
      << "whole run: C_size " << all_size.value << " +- " << all_size.std_error << ", late truth " << truth_.seg.C_size;
  for (const char* k : {"segregation.C_size", "segregation.C_dens"}) {
    const auto e = entry(late, k);
    const double truth = std::string(k) == "segregation.C_size" ? truth_.seg.C_size : truth_.seg.C_dens;
    EXPECT_LT(std::abs(e.value - truth), 4 * e.std_error) << k << " = " << e.value << " +- " << e.std_error << ", true " << truth;
  }
  size_t n_all = 0, n_late = 0;
  for (const auto& r : all.runs) n_all += r.segregation.size();
  for (const auto& r : late.runs) n_late += r.segregation.size();
  // Outputs every 0.25 s to 10 s: the intervals ending at t >= 5 s are 21 of the 40.
  EXPECT_NEAR(static_cast<double>(n_late) / static_cast<double>(n_all), 21.0 / 40.0, 0.02);
  bool noted = false;
  for (const auto& n : late.notes) noted = noted || n.find("layer segregation samples at t >= 5 s only") != std::string::npos;
  EXPECT_TRUE(noted);
  // With the packing fitted from the same layer history, --from restricts both.
  opt.fit = parse_fit_list("packing,segregation");
  const CalibrationReport both = calibrate_runs(runs, opt);
  size_t n_both = 0;
  for (const auto& r : both.runs) n_both += r.segregation.size();
  EXPECT_EQ(n_both, n_late);
  EXPECT_DOUBLE_EQ(entry(both, "segregation.C_size").value, late_size.value);
  fs::remove_all(root);
}
