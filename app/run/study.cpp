// `feedzone study` (see study_command.hpp): parses the knobs, expands them one at a time around
// the case, hands the distinct runs to the sweep's Batch, and after every run rereads the finished
// runs' summary.json and results.h5 to rewrite study.csv, study.json and study.md; pareto.png is
// drawn at the end by scripts/study_report.py.
#include "app/run/study.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include "app/config/case_config.hpp"
#include "app/config/schema.hpp"
#include "app/run/check_config.hpp"
#include "app/scene/dem_scene.hpp"
#include "app/output/hdf5_handle.hpp"
#include "app/output/figures.hpp"

#ifndef FZ_SOURCE_DIR
#define FZ_SOURCE_DIR ""
#endif

namespace fz::coupling {

namespace fs = std::filesystem;
using ojson = nlohmann::ordered_json;

namespace {

const double kNaN = std::nan("");

// "walls[2].friction" -> section "walls", key "friction"; "run.dt" -> "run", "dt".
bool is_case_key(const std::string& key) {
  const auto dot = key.find('.');
  if (dot == std::string::npos) return false;
  std::string section = key.substr(0, dot);
  if (const auto br = section.find('['); br != std::string::npos) section = section.substr(0, br);
  const SectionSpec* s = find_section(section);
  return s && find_key(*s, key.substr(dot + 1));
}

std::pair<std::string, std::string> split_key_value(const std::string& arg, const char* option) {
  const auto eq = arg.find('=');
  if (eq == std::string::npos)
    throw InputError(
        {fmt::format("study: {} {} has no '=': give {} KEY=...", option, arg, option)});
  std::string key = arg.substr(0, eq);
  while (!key.empty() && (key.back() == ' ' || key.back() == '\t')) key.pop_back();
  if (key.empty())
    throw InputError({fmt::format("study: {} {} has no key before '='", option, arg)});
  return {key, arg.substr(eq + 1)};
}

void check_pseudo_value(const std::string& key, const std::string& v) {
  const auto x = parse_real(v);
  if (key == "threads") {
    if (!x || *x < 1 || *x != std::floor(*x))
      throw InputError(
          {fmt::format("study: --knob threads: {} is not a thread count (an integer "
                       ">= 1)",
                       v)});
  } else if (!x || *x <= 0) {
    throw InputError({fmt::format("study: --knob {}: {} is not a positive number", key, v)});
  }
}

// 12 significant digits: 3 x 0.0508 is written 0.1524, not 0.15239999999999998.
std::string real_text(double v) { return fmt::format("{:.12g}", v); }

// Mean of squares helpers for the RMS metric.
struct Sums {
  double dd = 0, rr = 0;  // sum of squared differences, of squared reference values
  double rel() const { return rr > 0 ? std::sqrt(dd / rr) : kNaN; }
};

}  // namespace

bool is_pseudo_knob(std::string_view key) {
  return key == "stiffness_scale" || key == "turns" || key == "threads";
}

StudySpec parse_study_args(const std::vector<std::string>& knobs,
                           const std::vector<std::string>& references,
                           const std::vector<std::string>& sets) {
  StudySpec spec;
  std::set<std::string> keys;
  for (const auto& arg : knobs) {
    auto [key, rest] = split_key_value(arg, "--knob");
    if (!is_pseudo_knob(key) && !is_case_key(key))
      throw InputError({fmt::format(
          "study: --knob {}: unknown key {} (neither a case key, see docs/parameters.md, nor one "
          "of stiffness_scale, turns, threads)",
          arg, key)});
    if (!keys.insert(key).second)
      throw InputError(
          {fmt::format("study: --knob {} is given twice (give its values once, separated by "
                       "commas)",
                       key)});
    Knob k{key, split_values(rest), 0};
    std::set<std::string> seen;
    for (const auto& v : k.values) {
      if (v.empty()) throw InputError({fmt::format("study: --knob {} has an empty value", arg)});
      if (!seen.insert(v).second)
        throw InputError({fmt::format("study: --knob {} gives the value {} twice", key, v)});
      if (is_pseudo_knob(key)) check_pseudo_value(key, v);
    }
    if (k.values.size() < 2)
      throw InputError({fmt::format(
          "study: --knob {} has one value: a knob needs its reference and at least one value to "
          "compare with it",
          arg)});
    spec.knobs.push_back(std::move(k));
  }
  if (spec.knobs.empty())
    throw InputError({"study: nothing to study: give at least one --knob KEY=v1,v2,..."});

  std::set<std::string> referenced;
  for (const auto& arg : references) {
    const auto [key, value] = split_key_value(arg, "--reference");
    auto it = std::find_if(spec.knobs.begin(), spec.knobs.end(),
                           [&](const Knob& k) { return k.key == key; });
    if (it == spec.knobs.end())
      throw InputError(
          {fmt::format("study: --reference {}: {} is not a --knob of this study", arg, key)});
    if (!referenced.insert(key).second)
      throw InputError({fmt::format("study: --reference {} is given twice", key)});
    std::string v = value;
    const auto a = v.find_first_not_of(" \t");
    const auto b = v.find_last_not_of(" \t");
    v = a == std::string::npos ? std::string() : v.substr(a, b - a + 1);
    const auto pos = std::find(it->values.begin(), it->values.end(), v);
    if (pos == it->values.end())
      throw InputError(
          {fmt::format("study: --reference {}: {} is not among the values of --knob "
                       "{} ({})",
                       arg, v, key, fmt::join(it->values, ", "))});
    it->reference = static_cast<std::size_t>(pos - it->values.begin());
  }

  for (const auto& arg : sets) {
    const auto [key, value] = split_key_value(arg, "--set");
    if (keys.count(key))
      throw InputError({fmt::format("study: --set {}: {} is a --knob of this study", arg, key)});
    (void)value;
    spec.fixed.push_back(arg);
  }
  return spec;
}

std::vector<StudyRun> study_runs(const StudySpec& spec, const Case& base, int threads) {
  std::vector<StudyRun> runs;
  const CaseConfig cfg = read_config(base);
  for (const auto& k : spec.knobs) {
    if (k.key == "turns" && !cfg.screw)
      throw InputError(
          {"study: --knob turns needs a case with [screw] (screw.length = turns "
           "times screw.lead)"});
    for (std::size_t i = 0; i < k.values.size(); ++i) {
      const std::string& v = k.values[i];
      StudyRun r{k.key, v, i == k.reference, spec.fixed, threads, folder_part(k.key, v)};
      if (k.key == "stiffness_scale") {
        const double f = *parse_real(v);
        r.overrides.push_back("contact.stiffness=" + real_text(cfg.contact.value().stiffness * f));
        r.overrides.push_back("run.dt=0");  // the automatic step follows the stiffness
      } else if (k.key == "turns") {
        r.overrides.push_back("screw.length=" +
                              real_text(*parse_real(v) * cfg.screw->lead));
      } else if (k.key == "threads") {
        r.threads = static_cast<int>(*parse_real(v));
      } else {
        r.overrides.push_back(k.key + "=" + v);
      }
      runs.push_back(std::move(r));
    }
  }
  return runs;
}

double total_variation(const std::vector<double>& contacts_a, const std::vector<double>& freq_a,
                       const std::vector<double>& contacts_b, const std::vector<double>& freq_b) {
  std::map<double, std::pair<double, double>> p;  // contact number -> (a, b)
  double sa = 0, sb = 0;
  for (std::size_t k = 0; k < std::min(contacts_a.size(), freq_a.size()); ++k) {
    p[contacts_a[k]].first += freq_a[k];
    sa += freq_a[k];
  }
  for (std::size_t k = 0; k < std::min(contacts_b.size(), freq_b.size()); ++k) {
    p[contacts_b[k]].second += freq_b[k];
    sb += freq_b[k];
  }
  if (!(sa > 0) || !(sb > 0)) return kNaN;
  double tv = 0;
  for (const auto& [n, ab] : p) tv += std::abs(ab.first / sa - ab.second / sb);
  return 0.5 * tv;
}

VelocityDeviation velocity_deviation(const AlongProfile& run, const AlongProfile& ref) {
  const auto ok = [](const AlongProfile& p, std::size_t k) {
    return k < p.packing.size() && k < p.v_down.size() && k < p.v_cross.size() &&
           p.packing[k] > 0 && std::isfinite(p.v_down[k]) && std::isfinite(p.v_cross[k]);
  };
  const bool by_x = !run.x_LD.empty() && !ref.x_LD.empty();
  Sums down, cross, both;
  VelocityDeviation d;
  for (std::size_t k = 0; k < ref.packing.size(); ++k) {
    if (!ok(ref, k)) continue;
    std::size_t j = k;
    if (by_x) {
      if (k >= ref.x_LD.size()) continue;
      // Bins of equal binning share their centres up to rounding.
      const auto it = std::find_if(run.x_LD.begin(), run.x_LD.end(), [&](double x) {
        return std::abs(x - ref.x_LD[k]) <= 1e-9 * std::max(1.0, std::abs(ref.x_LD[k]));
      });
      if (it == run.x_LD.end()) continue;
      j = static_cast<std::size_t>(it - run.x_LD.begin());
    }
    if (!ok(run, j)) continue;
    const double dd = run.v_down[j] - ref.v_down[k], dc = run.v_cross[j] - ref.v_cross[k];
    down.dd += dd * dd;
    down.rr += ref.v_down[k] * ref.v_down[k];
    cross.dd += dc * dc;
    cross.rr += ref.v_cross[k] * ref.v_cross[k];
    ++d.bins;
  }
  both.dd = down.dd + cross.dd;
  both.rr = down.rr + cross.rr;
  d.down = down.rel();
  d.cross = cross.rel();
  d.both = both.rel();
  return d;
}

namespace {

// A real dataset of results.h5 as a flat vector (integers converted); empty when the file or
// the dataset is missing.
std::vector<double> read_reals(hid_t file, const std::string& path) {
  h5::Dataset d(H5Dopen2(file, path.c_str(), H5P_DEFAULT));
  if (!d) return {};
  h5::Space s(H5Dget_space(d.get()));
  const hssize_t n = s ? H5Sget_simple_extent_npoints(s.get()) : -1;
  if (n <= 0) return {};
  std::vector<double> v(static_cast<std::size_t>(n));
  if (H5Dread(d.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) < 0) return {};
  return v;
}

}  // namespace

RunFigures read_run_figures(const fs::path& run_dir) {
  RunFigures f;
  const fs::path summary = run_dir / "summary.json";
  std::error_code ec;
  f.finished = fs::is_regular_file(summary, ec);
  if (!f.finished) return f;
  f.wall_seconds = summary_number(summary, "wall_seconds");
  f.particle_steps_per_second = summary_number(summary, "particle_steps_per_second");
  f.dt_s = summary_number(summary, "dt_s");
  f.steps = summary_number(summary, "steps");
  f.mass_flow_kg_per_h = summary_number(summary, "mass_flow_kg_per_h");
  f.packing_fraction_mean = summary_number(summary, "packing_fraction_mean");
  const fs::path results = run_dir / "results.h5";
  if (!fs::is_regular_file(results, ec)) return f;
  h5::ErrorSilencer quiet;
  h5::File file(H5Fopen(results.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
  if (!file) return f;
  f.contacts = read_reals(file.get(), "coordination/contacts");
  f.frequency_end = read_reals(file.get(), "coordination/frequency_end");
  f.along.x_LD = read_reals(file.get(), "profiles/along_channel/x_LD");
  f.along.packing = read_reals(file.get(), "profiles/along_channel/packing");
  f.along.v_down = read_reals(file.get(), "profiles/along_channel/v_down_m_s");
  f.along.v_cross = read_reals(file.get(), "profiles/along_channel/v_cross_m_s");
  return f;
}

Deviation deviation(const RunFigures& run, const RunFigures& ref) {
  Deviation d;
  if (!run.finished || !ref.finished) {
    d.output_rel = d.packing_abs = d.coordination_tv = d.cost_rel = kNaN;
    d.velocity = {kNaN, kNaN, kNaN, 0};
    return d;
  }
  const double m = run.mass_flow_kg_per_h, m0 = ref.mass_flow_kg_per_h;
  d.output_rel = std::isfinite(m0) && m0 != 0 && std::isfinite(m) ? (m - m0) / std::abs(m0) : kNaN;
  d.packing_abs = run.packing_fraction_mean - ref.packing_fraction_mean;  // NaN propagates
  d.coordination_tv =
      total_variation(run.contacts, run.frequency_end, ref.contacts, ref.frequency_end);
  d.velocity = velocity_deviation(run.along, ref.along);
  const double c0 = run_cost(ref, run);
  d.cost_rel = c0 > 0 ? run_cost(run, ref) / c0 : kNaN;
  return d;
}

double run_cost(const RunFigures& run, const RunFigures& ref) {
  return std::isfinite(run.cpu_seconds) && std::isfinite(ref.cpu_seconds) ? run.cpu_seconds
                                                                          : run.wall_seconds;
}

bool within_tolerances(const RunFigures& run, const Deviation& d, const StudyTolerances& tol) {
  if (!run.finished) return false;
  // NaN compares false: a quantity that cannot be compared does not count against the run.
  return !(std::abs(d.output_rel) > tol.output_rel) &&
         !(std::abs(d.packing_abs) > tol.packing_abs) &&
         !(d.coordination_tv > tol.coordination_tv) && !(d.velocity.both > tol.velocity_rel_rms);
}

std::string violations(const Deviation& d, const StudyTolerances& tol) {
  std::vector<std::string> v;
  if (std::abs(d.output_rel) > tol.output_rel) v.push_back("output");
  if (std::abs(d.packing_abs) > tol.packing_abs) v.push_back("packing");
  if (d.coordination_tv > tol.coordination_tv) v.push_back("coordination");
  if (d.velocity.both > tol.velocity_rel_rms) v.push_back("velocity");
  return fmt::format("{}", fmt::join(v, ", "));
}

StudyTolerances widened_to_noise(const StudyTolerances& tol, const Deviation& noise) {
  StudyTolerances w = tol;
  const auto widen = [](double& t, double n) {
    if (std::isfinite(n)) t = std::max(t, std::abs(n));
  };
  widen(w.output_rel, noise.output_rel);
  widen(w.packing_abs, noise.packing_abs);
  widen(w.coordination_tv, noise.coordination_tv);
  widen(w.velocity_rel_rms, noise.velocity.both);
  return w;
}

std::vector<Recommendation> recommend(const StudySpec& spec, const std::vector<StudyRun>& runs,
                                      const std::vector<RunFigures>& figures,
                                      const std::vector<Deviation>& deviations,
                                      const StudyTolerances& tol) {
  std::vector<Recommendation> out;
  for (const auto& k : spec.knobs) {
    if (k.key == "run.seed") continue;  // the noise probe, not a setting
    Recommendation r{k.key, k.values[k.reference], true, 1.0, ""};
    std::size_t ref = runs.size();
    for (std::size_t i = 0; i < runs.size(); ++i)
      if (runs[i].knob == k.key && runs[i].reference) ref = i;
    if (ref == runs.size() || !figures[ref].finished) {
      r.why = "the reference run has not finished";
      out.push_back(r);
      continue;
    }
    double best = 1.0;
    std::vector<std::string> outside, unfinished;
    for (std::size_t i = 0; i < runs.size(); ++i) {
      if (runs[i].knob != k.key || i == ref) continue;
      if (!figures[i].finished) {
        unfinished.push_back(runs[i].value);
        continue;
      }
      if (!within_tolerances(figures[i], deviations[i], tol)) {
        outside.push_back(fmt::format("{} ({})", runs[i].value, violations(deviations[i], tol)));
        continue;
      }
      const double c = deviations[i].cost_rel;
      if (std::isfinite(c) && c < best && c <= 1.0 - tol.min_saving) {
        best = c;
        r.value = runs[i].value;
        r.reference = false;
      }
    }
    r.cost_rel = best;
    std::vector<std::string> parts;
    if (!r.reference)
      parts.push_back(
          fmt::format("within the tolerances at {:.0f} % of the reference's cost", 100 * best));
    else if (outside.empty() && unfinished.empty())
      parts.push_back(
          fmt::format("no other value saves {:.0f} % of the cost", 100 * tol.min_saving));
    if (!outside.empty())
      parts.push_back(fmt::format("outside the tolerances: {}", fmt::join(outside, "; ")));
    if (!unfinished.empty())
      parts.push_back(fmt::format("not finished: {}", fmt::join(unfinished, ", ")));
    r.why = fmt::format("{}", fmt::join(parts, "; "));
    out.push_back(r);
  }
  return out;
}

StudyPlan plan_study(const StudyOptions& opt) {
  if (opt.case_file.empty()) throw InputError({"study needs a CASE file"});
  if (opt.out_dir.empty())
    throw InputError({"study needs --out DIR: the folder that will hold one run folder per value"});
  StudyPlan plan;
  plan.spec = parse_study_args(opt.knobs, opt.references, opt.sets);
  const Case base = Case::load(opt.case_file, plan.spec.fixed);
  plan.runs = study_runs(plan.spec, base, opt.threads);

  std::vector<std::string> errors;
  std::map<std::string, std::size_t> job_of_key;  // "<hash>/<threads>" -> job
  for (const auto& r : plan.runs) {
    const std::string label = fmt::format("--knob {}={}", r.knob, r.value);
    try {
      const Case c = Case::load(opt.case_file, r.overrides);
      const CaseConfig k = read_config(c);
      if ((r.knob == "turns" || r.knob == "screw.length") && k.screw && k.screw->length) {
        const double length = *k.screw->length, d = k.barrel.value().diameter;
        const std::pair<const char*, double> sections[] = {
            {"output.flow_section_LD", k.output.flow_section_LD},
            {"output.across_LD", k.output.across_LD}};
        for (const auto& [key, value] : sections)
          if (value * d >= length)
            throw InputError({fmt::format(
                "{} = {} (x = {:.4g} m) lies past the screw end (screw.length = {:.4g} m): the "
                "measuring sections must stay inside the modelled turns",
                key, value, value * d, length)});
      }
      const std::string key = fmt::format("{}/{}", c.hash(), r.threads);
      auto [it, fresh] = job_of_key.emplace(key, plan.jobs.size());
      if (fresh) {
        if (opt.check_setup) check_config(c, opt.from);  // InputError: e.g. dt above the limit
        plan.jobs.push_back({r.folder, label, r.overrides, r.threads});
      }
      plan.job_of_run.push_back(it->second);
    } catch (const InputError& e) {
      for (const auto& line : e.errors()) errors.push_back(fmt::format("{}: {}", label, line));
      plan.job_of_run.push_back(0);
    }
  }
  if (!errors.empty()) throw InputError(errors);
  return plan;
}

namespace {

ojson num(double v) { return std::isfinite(v) ? ojson(v) : ojson(nullptr); }

std::string csv_num(double v) { return std::isfinite(v) ? fmt::format("{:.6g}", v) : ""; }

// A Markdown table cell: v formatted, or "–" when not comparable.
std::string md(double v, const char* format) {
  return std::isfinite(v) ? fmt::format(fmt::runtime(format), v) : std::string("–");
}

struct Tables {
  std::vector<RunFigures> figures;
  std::vector<Deviation> deviations;
  std::vector<bool> ok;
  std::vector<Recommendation> rec;
  // With a run.seed knob: its deviation (run-to-run noise), the tolerances widened to it, and
  // the recommendation under those.
  bool have_noise = false;
  Deviation noise;
  StudyTolerances noise_tol;
  std::vector<Recommendation> noise_rec;
};

// CPU seconds per job folder (DIR/cpu_seconds.json), kept across invocations of the study.
using CpuTimes = std::map<std::string, double>;

Tables collect(const StudyPlan& plan, const Batch& batch, const StudyTolerances& tol,
               const CpuTimes& cpu) {
  Tables t;
  for (std::size_t i = 0; i < plan.runs.size(); ++i) {
    t.figures.push_back(read_run_figures(batch.dir(plan.job_of_run[i])));
    const auto it = cpu.find(batch.job(plan.job_of_run[i]).folder);
    if (it != cpu.end()) t.figures.back().cpu_seconds = it->second;
  }
  for (std::size_t i = 0; i < plan.runs.size(); ++i) {
    std::size_t ref = i;
    for (std::size_t j = 0; j < plan.runs.size(); ++j)
      if (plan.runs[j].knob == plan.runs[i].knob && plan.runs[j].reference) ref = j;
    t.deviations.push_back(deviation(t.figures[i], t.figures[ref]));
    t.ok.push_back(within_tolerances(t.figures[i], t.deviations.back(), tol));
  }
  t.rec = recommend(plan.spec, plan.runs, t.figures, t.deviations, tol);
  for (std::size_t i = 0; i < plan.runs.size() && !t.have_noise; ++i)
    if (plan.runs[i].knob == "run.seed" && !plan.runs[i].reference && t.figures[i].finished) {
      t.have_noise = true;
      t.noise = t.deviations[i];
    }
  if (t.have_noise) {
    t.noise_tol = widened_to_noise(tol, t.noise);
    t.noise_rec = recommend(plan.spec, plan.runs, t.figures, t.deviations, t.noise_tol);
  }
  return t;
}

void write_study(const StudyOptions& opt, const StudyPlan& plan, const Batch& batch,
                 const CpuTimes& cpu) {
  const Tables t = collect(plan, batch, opt.tolerances, cpu);
  const StudyTolerances& tol = opt.tolerances;

  std::string csv =
      "knob,value,reference,folder,status,exit_code,threads,dt_s,steps,wall_seconds,cpu_seconds,"
      "particle_steps_per_second,cost_rel,mass_flow_kg_per_h,packing_fraction_mean,output_rel,"
      "packing_abs,coordination_tv,v_down_rel_rms,v_cross_rel_rms,velocity_rel_rms,profile_bins,"
      "within_tolerances\n";
  ojson runs = ojson::array();
  for (std::size_t i = 0; i < plan.runs.size(); ++i) {
    const StudyRun& r = plan.runs[i];
    const std::size_t job = plan.job_of_run[i];
    const BatchState& st = batch.state(job);
    const RunFigures& f = t.figures[i];
    const Deviation& d = t.deviations[i];
    const std::vector<std::string> fields = {
        csv_field(r.knob),
        csv_field(r.value),
        r.reference ? "yes" : "",
        csv_field(batch.job(job).folder),
        st.status,
        st.exit_code ? std::to_string(*st.exit_code) : "",
        std::to_string(r.threads),
        csv_num(f.finished ? f.dt_s : kNaN),
        csv_num(f.finished ? f.steps : kNaN),
        csv_num(f.finished ? f.wall_seconds : kNaN),
        csv_num(f.finished ? f.cpu_seconds : kNaN),
        csv_num(f.finished ? f.particle_steps_per_second : kNaN),
        csv_num(d.cost_rel),
        csv_num(f.finished ? f.mass_flow_kg_per_h : kNaN),
        csv_num(f.finished ? f.packing_fraction_mean : kNaN),
        csv_num(d.output_rel),
        csv_num(d.packing_abs),
        csv_num(d.coordination_tv),
        csv_num(d.velocity.down),
        csv_num(d.velocity.cross),
        csv_num(d.velocity.both),
        std::to_string(d.velocity.bins),
        f.finished ? (t.ok[i] ? "yes" : "no") : ""};
    csv += fmt::format("{}\n", fmt::join(fields, ","));

    ojson j = ojson::object();
    j["knob"] = r.knob;
    j["value"] = r.value;
    j["reference"] = r.reference;
    j["folder"] = batch.job(job).folder;
    j["overrides"] = r.overrides;
    j["threads"] = r.threads;
    j["status"] = st.status;
    j["exit_code"] = st.exit_code ? ojson(*st.exit_code) : ojson(nullptr);
    if (!st.error.empty()) j["error"] = st.error;
    j["finished"] = f.finished;
    j["dt_s"] = f.finished ? num(f.dt_s) : ojson(nullptr);
    j["steps"] = f.finished ? num(f.steps) : ojson(nullptr);
    j["wall_seconds"] = f.finished ? num(f.wall_seconds) : ojson(nullptr);
    j["cpu_seconds"] = f.finished ? num(f.cpu_seconds) : ojson(nullptr);
    j["particle_steps_per_second"] = f.finished ? num(f.particle_steps_per_second) : ojson(nullptr);
    j["mass_flow_kg_per_h"] = f.finished ? num(f.mass_flow_kg_per_h) : ojson(nullptr);
    j["packing_fraction_mean"] = f.finished ? num(f.packing_fraction_mean) : ojson(nullptr);
    ojson dev = ojson::object();
    dev["cost_rel"] = num(d.cost_rel);
    dev["output_rel"] = num(d.output_rel);
    dev["packing_abs"] = num(d.packing_abs);
    dev["coordination_tv"] = num(d.coordination_tv);
    dev["v_down_rel_rms"] = num(d.velocity.down);
    dev["v_cross_rel_rms"] = num(d.velocity.cross);
    dev["velocity_rel_rms"] = num(d.velocity.both);
    dev["profile_bins"] = d.velocity.bins;
    j["deviation"] = dev;
    j["within_tolerances"] = f.finished ? ojson(static_cast<bool>(t.ok[i])) : ojson(nullptr);
    runs.push_back(std::move(j));
  }

  ojson j = ojson::object();
  j["case"] = opt.case_file.string();
  j["fixed"] = plan.spec.fixed;
  j["from"] = opt.from.empty() ? ojson(nullptr) : ojson(opt.from.string());
  j["threads"] = opt.threads;
  ojson knobs = ojson::array();
  for (const auto& k : plan.spec.knobs)
    knobs.push_back({{"key", k.key}, {"values", k.values}, {"reference", k.values[k.reference]}});
  j["knobs"] = knobs;
  j["runs"] = runs;
  const auto rec_json = [](const std::vector<Recommendation>& list) {
    ojson rec = ojson::array();
    for (const auto& r : list)
      rec.push_back({{"knob", r.knob},
                     {"value", r.value},
                     {"reference", r.reference},
                     {"cost_rel", num(r.cost_rel)},
                     {"why", r.why}});
    return rec;
  };
  const auto tol_json = [](const StudyTolerances& x) {
    return ojson{{"output_rel", x.output_rel},
                 {"packing_abs", x.packing_abs},
                 {"coordination_tv", x.coordination_tv},
                 {"velocity_rel_rms", x.velocity_rel_rms},
                 {"min_saving", x.min_saving}};
  };
  j["tolerances"] = tol_json(tol);
  j["recommendation"] = rec_json(t.rec);
  j["noise_tolerances"] = t.have_noise ? tol_json(t.noise_tol) : ojson(nullptr);
  j["recommendation_within_noise"] = t.have_noise ? rec_json(t.noise_rec) : ojson(nullptr);

  std::string m = fmt::format("# Speed against accuracy: {}\n\n", opt.case_file.string());
  m += fmt::format(
      "Every knob varied alone around the case{}; deviations are from the knob's "
      "reference run (marked *). Threads per run: {}.\n\n",
      plan.spec.fixed.empty()
          ? std::string()
          : fmt::format(" with --set {}", fmt::join(plan.spec.fixed, " --set ")),
      opt.threads == 0 ? std::string("the runtime's default") : std::to_string(opt.threads));
  m += "| knob | value | wall s | CPU s | rel. cost | particle-steps/s | output kg/h | Δ output | "
       "packing | Δ packing | TV coord. | v RMS (down, cross, both) | ok |\n";
  m += "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|---|\n";
  for (std::size_t i = 0; i < plan.runs.size(); ++i) {
    const StudyRun& r = plan.runs[i];
    const RunFigures& f = t.figures[i];
    const Deviation& d = t.deviations[i];
    if (!f.finished) {
      m += fmt::format("| {} | {}{} | ({}) | | | | | | | | | | |\n", r.knob, r.value,
                       r.reference ? " *" : "", batch.state(plan.job_of_run[i]).status);
      continue;
    }
    m += fmt::format(
        "| {} | {}{} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {}, {}, {} | {} |\n", r.knob,
        r.value, r.reference ? " *" : "", md(f.wall_seconds, "{:.1f}"), md(f.cpu_seconds, "{:.1f}"),
        md(d.cost_rel, "{:.2f}"), md(f.particle_steps_per_second, "{:.3g}"),
        md(f.mass_flow_kg_per_h, "{:.3g}"), md(100 * d.output_rel, "{:+.1f} %"),
        md(f.packing_fraction_mean, "{:.4f}"), md(d.packing_abs, "{:+.4f}"),
        md(d.coordination_tv, "{:.3f}"), md(100 * d.velocity.down, "{:.1f} %"),
        md(100 * d.velocity.cross, "{:.1f} %"), md(100 * d.velocity.both, "{:.1f} %"),
        t.ok[i] ? "yes" : "no");
  }
  m += fmt::format(
      "\nTolerances: output within {:.0f} %, mean packing within {:.3g}, total variation of the "
      "coordination distribution within {:.3g}, velocity RMS (both components) within {:.0f} % "
      "of the reference's; a value counts as cheaper when it saves at least {:.0f} % of the cost "
      "(CPU time where the study measured it for both runs, else wall time). – = not comparable "
      "(the reference reports no output, or no common bins).\n\n",
      100 * tol.output_rel, tol.packing_abs, tol.coordination_tv, 100 * tol.velocity_rel_rms,
      100 * tol.min_saving);
  if (t.have_noise)
    m += fmt::format(
        "Run-to-run noise (knob run.seed): output {}, packing {}, TV {}, velocity {}: deviations "
        "of this size are noise, not the knob.\n\n",
        md(100 * t.noise.output_rel, "{:+.1f} %"), md(t.noise.packing_abs, "{:+.4f}"),
        md(t.noise.coordination_tv, "{:.3f}"), md(100 * t.noise.velocity.both, "{:.1f} %"));
  m += "## Recommendation\n\n";
  for (const auto& r : t.rec)
    m += fmt::format("- {} = {}{}: {}\n", r.knob, r.value, r.reference ? " (the reference)" : "",
                     r.why);
  if (t.have_noise) {
    m += fmt::format(
        "\n## Recommendation within the run-to-run noise\n\nEach tolerance widened to the "
        "run.seed deviation where that is larger: output {:.1f} %, packing {:.4f}, TV {:.3f}, "
        "velocity {:.1f} %.\n\n",
        100 * t.noise_tol.output_rel, t.noise_tol.packing_abs, t.noise_tol.coordination_tv,
        100 * t.noise_tol.velocity_rel_rms);
    for (const auto& r : t.noise_rec)
      m += fmt::format("- {} = {}{}: {}\n", r.knob, r.value, r.reference ? " (the reference)" : "",
                       r.why);
  }

  write_text_file(opt.out_dir / "cpu_seconds.json", ojson(cpu).dump(2) + "\n");
  write_text_file(opt.out_dir / "study.csv", csv);
  write_text_file(opt.out_dir / "study.json", j.dump(2) + "\n");
  write_text_file(opt.out_dir / "study.md", m);
}

// CPU seconds of this process (every thread).
double cpu_clock() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// scripts/study_report.py DIR: draws DIR/pareto.png from DIR/study.json.
void draw_pareto(const fs::path& dir) {
  const std::string python = plot_python();
  check_plot_python(python);
  const fs::path script = fs::path(FZ_SOURCE_DIR) / "scripts" / "study_report.py";
  std::error_code ec;
  if (!fs::is_regular_file(script, ec))
    throw std::runtime_error(fmt::format("cannot find {}", script.string()));
  const std::string cmd = python_command(script, {dir.string()});
  const int status = std::system(cmd.c_str());
  if (status != 0)
    throw std::runtime_error(fmt::format("{} failed (status {})", script.string(), status));
}

}  // namespace

int run_study(const StudyOptions& opt) {
  const StudyPlan plan = plan_study(opt);
  Batch batch(opt, plan.jobs);  // the batch's part of the options
  std::cout << fmt::format("study: {} runs of {} knobs, {} distinct\n", plan.runs.size(),
                           plan.spec.knobs.size(), plan.jobs.size());
  fs::create_directories(opt.out_dir);
  CpuTimes cpu;
  if (!opt.force) {
    std::ifstream in(opt.out_dir / "cpu_seconds.json", std::ios::binary);
    try {
      if (in) ojson::parse(in).get_to(cpu);
    } catch (const std::exception&) {
      cpu.clear();  // unreadable: the kept runs' CPU times are unknown
    }
  }
  write_study(opt, plan, batch, cpu);
  // after_each comes once per job, in order: the CPU clock between two calls is that job's.
  std::size_t next = 0;
  double since = cpu_clock();
  const bool ok = batch.run_all([&] {
    const std::string& folder = batch.job(next).folder;
    const std::string& status = batch.state(next).status;
    const double now = cpu_clock();
    if (status == "ran" && opt.measure_cpu)
      cpu[folder] = now - since;
    else if (status != "earlier")
      cpu.erase(folder);  // resumed (only its last part measured) or failed
    since = now;
    ++next;
    write_study(opt, plan, batch, cpu);
  });
  write_study(opt, plan, batch, cpu);
  std::cout << "study: " << (opt.out_dir / "study.md").string() << ", study.csv, study.json\n";
  if (opt.plot) {
    try {
      draw_pareto(opt.out_dir);
      std::cout << "wrote " << (opt.out_dir / "pareto.png").string() << "\n";
    } catch (const std::exception& e) {
      std::cerr << "feedzone: warning: no pareto.png: " << e.what() << "\n";
    }
  }
  return ok ? 0 : 1;
}

}  // namespace fz::coupling
