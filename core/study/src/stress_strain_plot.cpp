// SPDX-License-Identifier: MIT
#include "pelletdem/stress_strain_plot.hpp"

#include <algorithm>
#include <cstdio>

#include "pelletdem/gnuplot_plot.hpp"
#include "pelletdem/safe_text.hpp"

namespace pelletdem {
namespace {

/// A gnuplot single-quoted literal of `text` (empty quotes when it cannot be one).
std::string quoted(const std::string& text) {
  std::string out;
  return gnuplot_single_quoted(text, out) ? out : std::string("''");
}

/// The experiment's band (a box of σ_f and ε_f ± σ, the slopes E and E ± σ) or measured
/// curve (datablock $EXPERIMENT); appends its plot terms to `terms`.
void draw_experiment(std::FILE* gp, const ExperimentOverlay& e, const std::string& label,
                     std::string& terms) {
  char term[512];
  if (!e.curve.empty()) {
    std::fprintf(gp, "$EXPERIMENT << EOD\n");
    for (const CurvePoint& p : e.curve) std::fprintf(gp, "%.10g %.10g\n", p.strain, p.stress);
    std::fprintf(gp, "EOD\n");
    std::snprintf(term, sizeof term,
                  "$EXPERIMENT using 1:($2/1e6) with lines lw 2 lc rgb 'black' title %s, ",
                  quoted(label).c_str());
    terms += term;
  }
  if (e.stress) {
    const double lo = (e.stress->mean - e.stress->sd) * 1e-6;
    const double hi = (e.stress->mean + e.stress->sd) * 1e-6;
    if (e.strain) {
      std::fprintf(gp,
                   "set object 3 rect from %.10g, %.10g to %.10g, %.10g fc rgb '#bbbbbb' "
                   "fs solid 0.45 noborder behind\n",
                   e.strain->mean - e.strain->sd, lo, e.strain->mean + e.strain->sd, hi);
      // The axes reach past the box (autoscaling sees data, not objects).
      std::fprintf(gp, "XMAX = XMAX > %.10g ? XMAX : %.10g\nYMAX = YMAX > %.10g ? YMAX : %.10g\n",
                   e.strain->mean + e.strain->sd, e.strain->mean + e.strain->sd, hi, hi);
    } else {
      std::fprintf(gp,
                   "set object 3 rect from graph 0, first %.10g to graph 1, first %.10g "
                   "fc rgb '#bbbbbb' fs solid 0.45 noborder behind\n",
                   lo, hi);
    }
    std::snprintf(term, sizeof term, "1/0 with boxes fs solid 0.45 lc rgb '#bbbbbb' title %s, ",
                  quoted(label + ": " + (e.strain ? "σ_f, ε_f" : "σ_f") + " mean ± σ").c_str());
    terms += term;
  }
  if (e.modulus) {
    const double m = e.modulus->mean * 1e-6, sd = e.modulus->sd * 1e-6;
    std::snprintf(term, sizeof term,
                  "%.10g*x with lines lw 1.5 dt 2 lc rgb 'gray30' title %s, %.10g*x with lines "
                  "lw 1 dt 3 lc rgb 'gray50' title 'E ± σ', %.10g*x with lines lw 1 dt 3 lc rgb "
                  "'gray50' notitle, ",
                  m, quoted(label + ": E (mean)").c_str(), m - sd, m + sd);
    terms += term;
  }
}

}  // namespace

bool plot_stress_strain(const StressStrainFigure& f, const CurveAnalysis& a) {
  GnuplotPlot plot(f.png, f.title, f.curve_csv, f.svg, f.script);
  if (!plot.ok()) return false;
  std::FILE* gp = plot.script();
  const double e_mpa = a.youngs_modulus * 1e-6, c_mpa = a.modulus_intercept * 1e-6;
  const double x0 = a.window_strain_begin, x1 = a.window_strain_end;
  // The fit line from where it crosses zero stress to 1.5 windows past its window's end.
  const double from = e_mpa > 0.0 ? std::max(0.0, -c_mpa / e_mpa) : x0;
  const double to = x1 + 0.5 * (x1 - x0);
  std::fprintf(gp,
               "set xlabel 'strain (-), running maximum of the overlap-corrected strain'\n"
               "set ylabel 'stress (MPa)'\nset grid\nset key outside below center horizontal "
               "maxcols 3 width -2\n"
               "set samples 400\nE=%.10g; C=%.10g\n"
               "line(x) = (x >= %.10g && x <= %.10g) ? C + E*x : 1/0\n",
               e_mpa, c_mpa, from, to);
  if (e_mpa > 0.0 && x1 > x0) {
    std::fprintf(gp,
                 "set object 2 rect from %.10g, graph 0 to %.10g, graph 1 fc rgb '#dde6ff' "
                 "fs solid 0.6 noborder behind\n",
                 x0, x1);
  }
  // The axes: the curve's extent (gnuplot's stats), then anything the experiment adds.
  std::fprintf(gp,
               "stats %s every ::1 using 7:8 nooutput\nXMAX = STATS_max_x\n"
               "YMAX = STATS_max_y/1e6\n",
               plot.data().c_str());
  std::string terms;
  if (f.experiment != nullptr) draw_experiment(gp, *f.experiment, f.experiment->label, terms);
  std::fprintf(gp, "set xrange [0:1.06*XMAX]\nset yrange [0:1.15*YMAX]\n");
  // The peak label on the side of its point with more room (left of a peak in the right half,
  // right-justified; right of one in the left half), so it never leaves the axes.
  std::fprintf(gp,
               "PEAKLABEL = sprintf('peak %%.2f MPa at strain %%.4f', %.10g, %.10g)\n"
               "if (%.10g > 0.5*XMAX) {\n"
               "  set label 1 PEAKLABEL at %.10g, %.10g right point pt 7 ps 1.5 offset -1, 1\n"
               "} else {\n"
               "  set label 1 PEAKLABEL at %.10g, %.10g left point pt 7 ps 1.5 offset 1, 1\n"
               "}\n",
               a.peak_stress * 1e-6, a.strain_at_peak, f.peak_plot_strain, f.peak_plot_strain,
               a.peak_stress * 1e-6, f.peak_plot_strain, a.peak_stress * 1e-6);
  std::fprintf(gp,
               "plot %s%s every ::1 using (m = ($0 == 0 || $7 > m) ? $7 : m):($8/1e6) with lines "
               "lw 2 lc rgb '#1f5fbf' title 'simulated'%s\n",
               terms.c_str(), plot.data().c_str(),
               e_mpa > 0.0 ? ", line(x) with lines lw 2 dt 2 lc rgb '#d04010' title "
                             "sprintf('E = %.0f MPa (fit window shaded)', E)"
                           : "");
  return plot.finish();
}

}  // namespace pelletdem
