// SPDX-License-Identifier: MIT
#include <spdlog/spdlog.h>

#include <Eigen/Dense>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlopt.hpp>

#include "pelletdem/calibration.hpp"
#include "pelletdem/design.hpp"
#include "pelletdem/error.hpp"
#include "pelletdem/safe_text.hpp"

namespace pelletdem {
namespace {

using Json = nlohmann::json;
namespace fs = std::filesystem;

/// Objective of a point none of whose runs gave KPIs (unstable everywhere).
constexpr double kNoResultObjective = 1e6;

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.8g", v);
  return buf;
}

const KpiDefinition& kpi_definition(const std::string& name) {
  for (const auto& k : compression_kpis())
    if (name == k.name) return k;
  throw std::logic_error("unknown KPI " + name);
}

class Calibrator {
 public:
  Calibrator(const CalibrationSpec& spec, PluginRegistry& registry, const CalibrationContext& c)
      : spec_(spec), registry_(registry), context_(c) {}

  std::vector<double> values_at(const std::vector<double>& unit) const {
    std::vector<double> v;
    for (std::size_t k = 0; k < unit.size(); ++k)
      v.push_back(spec_.parameters[k].from_unit(std::clamp(unit[k], 0.0, 1.0)));
    return v;
  }

  std::vector<SweepRun> runs_for(const std::vector<double>& values, std::size_t point) const {
    std::vector<SweepRun> runs;
    for (const auto& [test, base] : spec_.tests) {
      for (auto seed : spec_.seeds) {
        SweepRun r = make_sweep_run(base, spec_.parameters, values, seed, std::nullopt, registry_,
                                    "/parameters");
        r.point = point;
        r.label = test;
        runs.push_back(std::move(r));
      }
    }
    return runs;
  }

  Evaluation evaluate(const std::vector<double>& values, const std::vector<SweepRun>& runs,
                      const std::vector<RunOutcome>& outcomes, const std::string& phase) const {
    Evaluation e;
    e.phase = phase;
    e.values = values;
    e.runs = runs.size();
    std::map<std::string, std::map<std::string, std::vector<double>>> samples;
    for (std::size_t i = 0; i < runs.size(); ++i) {
      e.run_hashes.push_back(runs[i].hash);
      const RunOutcome& o = outcomes[i];
      if (o.summary.is_object() && o.summary.contains("wall_time_s"))
        e.run_wall_time_s += o.summary["wall_time_s"].get<double>();
      if (!o.finished() || !o.summary.contains("peak_stress_Pa")) {
        ++e.unfinished;
        continue;
      }
      for (const auto& k : spec_.kpis) {
        const auto& def = kpi_definition(k);
        if (o.summary[def.summary_key].is_number())
          samples[runs[i].label][k].push_back(o.summary[def.summary_key].get<double>());
      }
    }
    double sum = 0.0;
    std::size_t terms = 0;
    bool missing = false;
    for (const auto& [test, base] : spec_.tests) {
      for (const auto& k : spec_.kpis) {
        const auto& x = samples[test][k];
        if (x.empty()) {
          missing = true;
          continue;
        }
        const SampleStatistics s = sample_statistics(x);
        const Target& t = spec_.targets.at(test).at(k);
        const double z = (s.mean - t.mean) / t.sd;
        e.kpis[test][k] = s;
        e.z[test][k] = z;
        sum += z * z;
        e.max_abs_z = std::max(e.max_abs_z, std::fabs(z));
        ++terms;
      }
    }
    e.objective = missing || terms == 0 ? kNoResultObjective : sum / static_cast<double>(terms);
    return e;
  }

  Evaluation evaluate_point(const std::vector<double>& unit, const std::string& phase) {
    const auto values = values_at(unit);
    const auto runs = runs_for(values, history_.size());
    const auto outcomes = context_.execute(runs);
    Evaluation e = evaluate(values, runs, outcomes, phase);
    record(e);
    return e;
  }

  void record(Evaluation e) {
    e.index = history_.size();
    if (!context_.quiet && context_.write_outputs) {
      std::string v;
      for (std::size_t k = 0; k < e.values.size(); ++k)
        v += (k ? ", " : "") + spec_.parameters[k].name + " = " + num(e.values[k]);
      spdlog::info("calibrate: {} #{}: J = {:.4g}, max |z| = {:.3g} ({}){}", e.phase, e.index,
                   e.objective, e.max_abs_z, v,
                   e.unfinished ? " — " + std::to_string(e.unfinished) + " runs without KPIs" : "");
    }
    history_.push_back(std::move(e));
    if (context_.write_outputs) write_history();
  }

  void screening() {
    if (spec_.screening_points == 0) return;
    const int d = static_cast<int>(spec_.parameters.size());
    const DesignPoints u =
        spec_.screening_design == "sobol"
            ? sobol_design(spec_.screening_points, d, spec_.screening_seed)
            : latin_hypercube_design(spec_.screening_points, d, spec_.screening_seed);
    // The whole design in one batch, so every job and rank is busy.
    std::vector<SweepRun> all;
    std::vector<std::vector<double>> values;
    for (std::size_t i = 0; i < u.size(); ++i) {
      values.push_back(values_at(u[i]));
      for (auto& r : runs_for(values.back(), i)) all.push_back(std::move(r));
    }
    const auto outcomes = context_.execute(all);
    const std::size_t per_point = all.size() / u.size();
    for (std::size_t i = 0; i < u.size(); ++i) {
      const std::vector<SweepRun> runs(all.begin() + i * per_point,
                                       all.begin() + (i + 1) * per_point);
      const std::vector<RunOutcome> outs(outcomes.begin() + i * per_point,
                                         outcomes.begin() + (i + 1) * per_point);
      record(evaluate(values[i], runs, outs, "screening"));
      screening_unit_.push_back(u[i]);
    }
  }

  /// SRC of every test × KPI on every parameter, from the screening points.
  Json sensitivity() const {
    Json out = Json::array();
    const std::size_t n = screening_unit_.size(), d = spec_.parameters.size();
    if (n < d + 2) return out;
    for (const auto& [test, base] : spec_.tests) {
      for (const auto& k : spec_.kpis) {
        std::vector<std::size_t> rows;
        for (std::size_t i = 0; i < n; ++i)
          if (history_[i].kpis.count(test) && history_[i].kpis.at(test).count(k)) rows.push_back(i);
        if (rows.size() < d + 2) continue;
        Eigen::MatrixXd a(rows.size(), d + 1);
        Eigen::VectorXd y(rows.size());
        for (std::size_t r = 0; r < rows.size(); ++r) {
          a(r, 0) = 1.0;
          for (std::size_t j = 0; j < d; ++j) a(r, j + 1) = screening_unit_[rows[r]][j];
          y(r) = history_[rows[r]].kpis.at(test).at(k).mean;
        }
        const Eigen::VectorXd b = a.colPivHouseholderQr().solve(y);
        const double ybar = y.mean();
        const double sy =
            std::sqrt((y.array() - ybar).square().sum() / (static_cast<double>(y.size()) - 1.0));
        const Eigen::VectorXd fit = a * b;
        const double ss_res = (y - fit).squaredNorm();
        const double ss_tot = (y.array() - ybar).square().sum();
        Json row{{"test", test},
                 {"kpi", k},
                 {"points", rows.size()},
                 {"r2", ss_tot > 0 ? 1.0 - ss_res / ss_tot : 0.0}};
        for (std::size_t j = 0; j < d; ++j) {
          const Eigen::VectorXd col = a.col(j + 1);
          const double m = col.mean();
          const double sx =
              std::sqrt((col.array() - m).square().sum() / (static_cast<double>(col.size()) - 1.0));
          row["src"][spec_.parameters[j].name] = sy > 0 ? b(j + 1) * sx / sy : 0.0;
        }
        out.push_back(row);
      }
    }
    return out;
  }

  void optimise() {
    if (spec_.max_evaluations == 0) return;
    const std::size_t d = spec_.parameters.size();
    std::vector<double> x = spec_.start;
    if (!history_.empty()) {
      std::size_t b = best();
      x = std::vector<double>(d);
      for (std::size_t j = 0; j < d; ++j) x[j] = spec_.parameters[j].to_unit(history_[b].values[j]);
    }
    for (double& u : x) u = std::clamp(u, 0.0, 1.0);  // a rounded integer value may sit outside
    nlopt::algorithm alg = nlopt::LN_BOBYQA;
    if (spec_.algorithm == "subplex") alg = nlopt::LN_SBPLX;
    if (spec_.algorithm == "neldermead") alg = nlopt::LN_NELDERMEAD;
    if (spec_.algorithm == "cobyla") alg = nlopt::LN_COBYLA;
    if (alg == nlopt::LN_BOBYQA && d < 2) alg = nlopt::LN_SBPLX;  // BOBYQA needs two dimensions
    nlopt::opt opt(alg, static_cast<unsigned>(d));
    opt.set_lower_bounds(std::vector<double>(d, 0.0));
    opt.set_upper_bounds(std::vector<double>(d, 1.0));
    opt.set_maxeval(static_cast<int>(spec_.max_evaluations));
    opt.set_xtol_abs(spec_.xtol);
    if (spec_.stop_objective > 0) opt.set_stopval(spec_.stop_objective);
    // BOBYQA's trust region must fit twice inside the bounds, and BOBYQA moves a start that
    // lies closer than its first step to a bound: shrink the step to keep the start (down to
    // 0.05 of the range), and say so when the start must still move.
    double first_step = spec_.initial_step;
    if (alg == nlopt::LN_BOBYQA) {
      first_step = std::min(first_step, 0.49);
      double room = 1.0;
      for (double u : x) room = std::min({room, u, 1.0 - u});
      constexpr double kSmallestStep = 0.05;
      if (room < first_step) {
        first_step = std::max(room, kSmallestStep);
        if (room < kSmallestStep)
          spdlog::warn(
              "calibrate: the start lies within {:.3g} of a bound (in units of the range); "
              "BOBYQA moves it {:.3g} inside. Widen the bounds to keep it.",
              room, kSmallestStep);
        else
          spdlog::info("calibrate: first step {:.3g} of the range, to keep the start", first_step);
      }
    }
    opt.set_initial_step(std::vector<double>(d, first_step));
    // NLopt turns any exception of the objective into a bare "nlopt failure": keep the real one
    // and stop the optimiser, then rethrow it.
    std::exception_ptr failure;
    struct Context {
      Calibrator* self;
      std::exception_ptr* failure;
    } context{this, &failure};
    opt.set_min_objective(
        [](unsigned n, const double* u, double*, void* data) {
          auto* c = static_cast<Context*>(data);
          Evaluation e;
          try {
            e = c->self->evaluate_point(std::vector<double>(u, u + n), "optimizer");
          } catch (...) {
            *c->failure = std::current_exception();
            throw nlopt::forced_stop();
          }
          if (c->self->inside_stop_band(e)) {
            c->self->stopped_inside_band_ = true;
            throw nlopt::forced_stop();
          }
          return e.objective;
        },
        &context);
    double f = 0.0;
    try {
      opt.optimize(x, f);
      stop_reason_ = "nlopt result " + std::to_string(static_cast<int>(opt.last_optimize_result()));
    } catch (const nlopt::roundoff_limited&) {
      stop_reason_ = "nlopt: roundoff limited";
    } catch (const std::exception& e) {
      if (failure) std::rethrow_exception(failure);
      stop_reason_ = stopped_inside_band_ ? "every KPI mean within stop_max_abs_z sigma"
                                          : std::string("nlopt: ") + e.what();
    }
    if (failure) std::rethrow_exception(failure);
  }

  /// Whether every KPI mean of a complete evaluation lies within the optimizer's stop band
  /// (stop_max_abs_z experimental standard deviations of its target; never when it is 0).
  bool inside_stop_band(const Evaluation& e) const {
    return spec_.stop_max_abs_z > 0 && e.unfinished == 0 && e.max_abs_z <= spec_.stop_max_abs_z;
  }

  /// The evaluation reported as the result: the lowest objective among those inside the stop
  /// band when any is, else the lowest objective.
  std::size_t best() const {
    std::size_t b = 0;
    for (std::size_t i = 1; i < history_.size(); ++i) {
      const bool in_i = inside_stop_band(history_[i]), in_b = inside_stop_band(history_[b]);
      if ((in_i && !in_b) || (in_i == in_b && history_[i].objective < history_[b].objective)) b = i;
    }
    return b;
  }

  void write_history() const {
    const fs::path file = context_.out_dir / "history.csv";
    std::ofstream csv(file.string() + ".tmp");
    csv << "evaluation,phase";
    for (const auto& p : spec_.parameters) csv << ',' << csv_field(p.name);
    csv << ",objective,max_abs_z,runs,runs_without_kpis";
    for (const auto& [test, base] : spec_.tests)
      for (const auto& k : spec_.kpis) {
        const std::string unit = k == "strain_at_peak" ? "" : "_Pa";
        csv << ',' << test << '_' << k << "_mean" << unit << ',' << test << '_' << k << "_sd"
            << unit << ',' << test << '_' << k << "_n," << test << '_' << k << "_z";
      }
    csv << '\n';
    for (const auto& e : history_) {
      csv << e.index << ',' << e.phase;
      for (double v : e.values) csv << ',' << num(v);
      csv << ',' << num(e.objective) << ',' << num(e.max_abs_z) << ',' << e.runs << ','
          << e.unfinished;
      for (const auto& [test, base] : spec_.tests)
        for (const auto& k : spec_.kpis) {
          if (e.kpis.count(test) && e.kpis.at(test).count(k)) {
            const auto& s = e.kpis.at(test).at(k);
            csv << ',' << num(s.mean) << ',' << num(s.sd) << ',' << s.n << ','
                << num(e.z.at(test).at(k));
          } else {
            csv << ",,,0,";
          }
        }
      csv << '\n';
    }
    csv.close();
    fs::rename(file.string() + ".tmp", file);
  }

  Json calibration_json(double wall) const {
    const Evaluation& e = history_[best()];
    Json params = Json::object(), factors = Json::object();
    // The overrides every run was made with first, so that `parameters` applied to the base
    // scenarios as they are gives the calibrated runs; the free parameters then on top.
    if (spec_.document.contains("overrides"))
      for (const auto& [pointer, value] : spec_.document["overrides"].items())
        params[pointer] = value;
    for (std::size_t j = 0; j < spec_.parameters.size(); ++j) {
      const SweepParameter& p = spec_.parameters[j];
      if (!p.pointer.empty()) params[p.pointer] = e.values[j];
      for (const auto& m : p.multiply) {
        // The absolute value the factor gives, the same in every test's base scenario.
        const Json::json_pointer ptr(m);
        // (load_calibration_file checked that every test's base has the same value there.)
        params[m] = spec_.tests.begin()->second.document[ptr].get<double>() * e.values[j];
      }
      factors[p.name] = e.values[j];
    }
    Json bases = Json::object();
    for (const auto& [test, b] : spec_.tests)
      bases[test] =
          fs::absolute(b.file).lexically_normal().lexically_relative(fs::current_path()).string();
    Json kpis = Json::object(), targets = Json::object(), z = Json::object();
    for (const auto& [test, m] : e.kpis)
      for (const auto& [k, s] : m) {
        kpis[test][k] = {{"mean", s.mean}, {"sd", s.sd}, {"n", s.n}, {"cov", s.cov()}};
        z[test][k] = e.z.at(test).at(k);
      }
    for (const auto& [test, m] : spec_.targets)
      for (const auto& [k, t] : m) targets[test][k] = {{"mean", t.mean}, {"sd", t.sd}};
    std::size_t runs = 0;
    double run_wall = 0.0;
    for (const auto& h : history_) {
      runs += h.runs;
      run_wall += h.run_wall_time_s;
    }
    return Json{{"name", spec_.name},
                {"base_scenarios", bases},
                {"parameters", params},
                {"parameter_values", factors},
                {"kpis", kpis},
                {"targets", targets},
                {"z_scores", z},
                {"objective", e.objective},
                {"max_abs_z", e.max_abs_z},
                {"every_kpi_within_1_sigma", e.max_abs_z <= 1.0 && e.unfinished == 0},
                {"realisations", spec_.seeds},
                {"best_evaluation", e.index},
                {"evaluations", history_.size()},
                {"runs", runs},
                {"optimizer", spec_.algorithm},
                {"optimizer_stop", stop_reason_},
                {"wall_time_s", wall},
                {"runs_wall_time_s", run_wall},
                {"sensitivity", sensitivity()}};
  }

  void write_sensitivity(const Json& rows) const {
    std::ofstream md(context_.out_dir / "sensitivity.md");
    md << "# Screening sensitivity: standardised regression coefficients\n\n"
       << "SRC of each KPI (realisation mean per point) on each parameter's unit coordinate, "
       << screening_unit_.size() << " " << spec_.screening_design
       << " points; R² of the linear fit.\n\n| test | KPI |";
    for (const auto& p : spec_.parameters) md << ' ' << markdown_cell(p.name) << " |";
    md << " R² |\n|---|---|";
    for (std::size_t j = 0; j <= spec_.parameters.size(); ++j) md << "---|";
    md << '\n';
    std::ofstream csv(context_.out_dir / "sensitivity.csv");
    csv << "test,kpi";
    for (const auto& p : spec_.parameters) csv << ",src_" << csv_field(p.name);
    csv << ",r2,points\n";
    for (const auto& r : rows) {
      md << "| " << r["test"].get<std::string>() << " | " << r["kpi"].get<std::string>() << " |";
      csv << r["test"].get<std::string>() << ',' << r["kpi"].get<std::string>();
      for (const auto& p : spec_.parameters) {
        char buf[32];
        std::snprintf(buf, sizeof buf, "%+.3f", r["src"][p.name].get<double>());
        md << ' ' << buf << " |";
        csv << ',' << num(r["src"][p.name].get<double>());
      }
      char buf[32];
      std::snprintf(buf, sizeof buf, "%.3f", r["r2"].get<double>());
      md << ' ' << buf << " |\n";
      csv << ',' << num(r["r2"].get<double>()) << ',' << r["points"].get<std::size_t>() << '\n';
    }
  }

  /// calibrated_<test>.png: the best point's curves (all realisations) over the experimental
  /// band (mean ± σ of σ_f and ε_f as a box, and the line σ = E ε of the mean modulus).
  void plot_best() const {
    const Evaluation& e = history_[best()];
    for (const auto& [test, base] : spec_.tests) {
      std::vector<std::string> curves;
      for (std::size_t i = 0; i < e.run_hashes.size(); ++i) {
        // The runs of a point are ordered test by test, seed by seed (runs_for).
        const std::string& t =
            std::next(spec_.tests.begin(), static_cast<long>(i / spec_.seeds.size()))->first;
        if (t != test) continue;
        const fs::path c = context_.out_dir / "runs" / e.run_hashes[i] / "curve.csv";
        std::string lit;
        if (fs::is_regular_file(c) && gnuplot_file_literal(c, lit)) curves.push_back(lit);
      }
      std::string png;
      const fs::path png_path = context_.out_dir / ("calibrated_" + test + ".png");
      if (curves.empty() || !gnuplot_file_literal(png_path, png)) continue;
      const auto& tg = spec_.targets.at(test);
      const Target s = tg.count("peak_stress") ? tg.at("peak_stress") : Target{};
      const Target eps = tg.count("strain_at_peak") ? tg.at("strain_at_peak") : Target{};
      const Target mod = tg.count("youngs_modulus") ? tg.at("youngs_modulus") : Target{};
      FILE* gp = popen("gnuplot 2>/dev/null", "w");
      if (!gp) return;
      std::fprintf(
          gp,
          "set terminal pngcairo size 900,600 noenhanced\nset output %s\n"
          "set datafile separator ','\nset title '%s: %s, calibrated (%zu realisations)'\n"
          "set xlabel 'strain (-)'\nset ylabel 'stress (MPa)'\nset grid\nset key top left\n"
          "set object 1 rect from %.8g,%.8g to %.8g,%.8g fc rgb '#bbbbbb' fs solid 0.4 "
          "noborder behind\n"
          "E=%.8g; Elo=%.8g; Ehi=%.8g\n",
          png.c_str(), spec_.name.c_str(), test.c_str(), curves.size(), eps.mean - eps.sd,
          (s.mean - s.sd) * 1e-6, eps.mean + eps.sd, (s.mean + s.sd) * 1e-6, mod.mean * 1e-6,
          (mod.mean - mod.sd) * 1e-6, (mod.mean + mod.sd) * 1e-6);
      std::fprintf(gp, "set xrange [0:%.6g]\nset yrange [0:%.6g]\nplot ", 1.6 * (eps.mean + eps.sd),
                   1.4 * (s.mean + s.sd) * 1e-6);
      for (std::size_t c = 0; c < curves.size(); ++c)
        std::fprintf(gp, "%s every ::1 using 7:($8/1e6) with lines lw 1.5 title '%s', ",
                     curves[c].c_str(), c == 0 ? "simulated (each realisation)" : "");
      std::fprintf(gp,
                   "E*x with lines lw 2 dt 2 lc rgb 'black' title 'experiment: E (mean)', "
                   "Elo*x with lines lw 1 dt 3 lc rgb 'gray40' title 'E ± σ', Ehi*x with lines "
                   "lw 1 dt 3 lc rgb 'gray40' notitle, 1/0 with boxes fs solid 0.4 lc rgb "
                   "'#bbbbbb' title 'experiment: σ_f, ε_f mean ± σ'\n");
      pclose(gp);
    }
  }

  CalibrationResult run() {
    const auto t0 = std::chrono::steady_clock::now();
    screening();
    optimise();
    if (history_.empty()) evaluate_point(spec_.start, "start");
    CalibrationResult result;
    result.history = history_;
    result.best = best();
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    result.calibration = calibration_json(wall);
    if (context_.write_outputs) {
      std::ofstream(context_.out_dir / "calibration.json") << result.calibration.dump(2) << '\n';
      write_sensitivity(result.calibration["sensitivity"]);
      plot_best();
    }
    return result;
  }

 private:
  const CalibrationSpec& spec_;
  PluginRegistry& registry_;
  const CalibrationContext& context_;
  std::vector<Evaluation> history_;
  std::vector<std::vector<double>> screening_unit_;
  std::string stop_reason_ = "screening only";
  bool stopped_inside_band_ = false;
};

}  // namespace

CalibrationResult run_calibration(const CalibrationSpec& spec, PluginRegistry& registry,
                                  const CalibrationContext& context) {
  Calibrator c(spec, registry, context);
  return c.run();
}

}  // namespace pelletdem
