// The tables of --sweep and --sweep tolerance (sweep_tables.h).
#include "sweep_tables.h"

#include "table_format.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <ostream>
#include <sstream>
#include <vector>

namespace qmp_bench {

namespace {

// --sweep: the row of the setting labelled `label` in mesh `m`'s sweep, or null.
const Json* sweep_row(const Json& m, const std::string& label) {
  if (!m.contains("sweep")) return nullptr;
  for (const Json& r : m["sweep"])
    if (r["setting"] == label && !r.contains("error")) return &r;
  return nullptr;
}

// The ratio a / b of two JSON numbers, or null.
Json ratio(const Json& a, const Json& b) {
  if (!a.is_number() || !b.is_number() || b.get<double>() == 0) return nullptr;
  return a.get<double>() / b.get<double>();
}

double median_of(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : (v[n / 2 - 1] + v[n / 2]) / 2;
}

// The reference of the sweep's patch budget: the paper's reading with tau 15, the default of
// earlier versions.
const char* const sweep_reference = "tau 15";

// A fraction of the diagonal as a percentage: "0.434 %".
std::string percent(const Json& v) {
  if (!v.is_number()) return dash;
  return fmt(v.get<double>() * 100, 3) + " %";
}

// The CPU time of the tolerance layout against the default's: both from the paper's stages, then
// the tolerance stage or the default's watertight fit and measure.
Json time_vs_default(const Json& row, const Json& def) {
  const Json &partition = at(def, {"partition_cpu_ms"}), &fit = at(def, {"fit_cpu_ms"}), &stage = at(row, {"cpu_ms"});
  if (!partition.is_number() || !fit.is_number() || !stage.is_number()) return nullptr;
  return ratio(Json(partition.get<double>() + stage.get<double>()), Json(partition.get<double>() + fit.get<double>()));
}

}  // namespace

bool has_sweep(const std::vector<Json>& meshes) {
  return std::any_of(meshes.begin(), meshes.end(), [](const Json& m) { return m.contains("sweep"); });
}

void md_sweep(std::ostream& out, const std::vector<Json>& meshes) {
  std::vector<std::string> labels;
  for (const Json& m : meshes)
    if (m.contains("sweep"))
      for (const Json& r : m["sweep"])
        if (std::find(labels.begin(), labels.end(), r["setting"].get<std::string>()) == labels.end())
          labels.push_back(r["setting"]);
  out << "\n### Sweep of the feature-curve and removal parameters (method fc)\n\n"
         "Per setting over the meshes: cov >= chains = meshes whose feature coverage reaches the straight-chain "
         "bound; P / ref = patches against the setting `"
      << sweep_reference
      << "` (the paper's reading, tau = 15 edges), median and largest; within 15% = meshes with P <= 1.15 ref; "
         "both = the two at once; dev = median of the rms deviation of the paper's fitting against ref's.\n\n"
         "| setting | cov >= chains | P / ref (median) | P / ref (max) | within 15% | both | dev / ref (median) |\n"
         "|---|---|---|---|---|---|---|\n";
  for (const std::string& label : labels) {
    std::size_t n = 0, covered = 0, within = 0, both = 0;
    std::vector<double> p_ratio, dev_ratio;
    for (const Json& m : meshes) {
      const Json* r = sweep_row(m, label);
      const Json* ref = sweep_row(m, sweep_reference);
      if (!r || !ref) continue;
      ++n;
      const bool c = (*r)["feature_coverage"].get<double>() >= m["straight_chain_coverage"].get<double>();
      const double pr = (*r)["patches"].get<double>() / (*ref)["patches"].get<double>();
      covered += c;
      within += pr <= 1.15;
      both += c && pr <= 1.15;
      p_ratio.push_back(pr);
      const Json d = ratio(at(*r, {"deviation", "rms_relative"}), at(*ref, {"deviation", "rms_relative"}));
      if (!d.is_null()) dev_ratio.push_back(d.get<double>());
    }
    if (n == 0) continue;
    out << "| " << escape_md(label) << (label == "default" ? " (the library's)" : "") << " | " << covered << "/" << n
        << " | " << fmt(median_of(p_ratio), 3) << " | " << fmt(*std::max_element(p_ratio.begin(), p_ratio.end()), 3)
        << " | " << within << "/" << n << " | " << both << "/" << n << " | "
        << (dev_ratio.empty() ? dash : fmt(median_of(dev_ratio), 3)) << " |\n";
  }
  // the paper's Fig. 13: at a similar patch count, fc fits better than mcg
  bool fig13 = false;
  for (const Json& m : meshes) {
    const Json& mcg_dev = at(m, {"methods", "mcg", "deviation", "rms_relative"});
    if (!m.contains("sweep") || mcg_dev.is_null()) continue;
    const Json* nearest = nullptr;
    const double mcg_p = at(m, {"methods", "mcg", "patches"}).get<double>();
    for (const Json& r : m["sweep"]) {
      if (r.contains("error") || at(r, {"deviation", "rms_relative"}).is_null()) continue;
      if (!nearest ||
          std::abs(r["patches"].get<double>() - mcg_p) < std::abs((*nearest)["patches"].get<double>() - mcg_p))
        nearest = &r;
    }
    if (!nearest) continue;
    if (!fig13)
      out << "\nThe paper's Fig. 13 claim, at a similar patch count fc deviates less than mcg: per mesh, mcg and the "
             "setting of the sweep nearest to its patch count (rms deviation / diagonal).\n\n"
             "| mesh | mcg P | mcg dev rms | nearest fc setting | its P | its dev rms | fc / mcg |\n"
             "|---|---|---|---|---|---|---|\n";
    fig13 = true;
    const Json& fc_dev = at(*nearest, {"deviation", "rms_relative"});
    out << "| " << escape_md(m["mesh"]) << " | " << fmt(at(m, {"methods", "mcg", "patches"})) << " | "
        << fmt(mcg_dev, 2) << " | " << escape_md((*nearest)["setting"]) << " | " << fmt((*nearest)["patches"]) << " | "
        << fmt(fc_dev, 2) << " | " << fmt(ratio(fc_dev, mcg_dev), 3) << " |\n";
  }
  out << "\nPer mesh and setting: P = patches, T = T-junctions, cov = feature coverage, chains = the straight-chain "
         "bound, curves = feature curves kept, dev = max and rms deviation of the paper's fitting / bounding-box "
         "diagonal; the methods run besides the sweep (mcg, ...) for comparison.\n\n"
         "| mesh | chains | setting | P | T | cov | curves | dev max | dev rms | valid | ms |\n"
         "|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const Json& m : meshes) {
    if (!m.contains("sweep")) continue;
    bool first = true;
    auto row = [&](const std::string& label, const Json& r, const Json& curves) {
      out << "| " << (first ? escape_md(m["mesh"]) : "") << " | "
          << (first ? fmt(m["straight_chain_coverage"], 3, true) : "") << " | " << escape_md(label) << " | ";
      first = false;
      if (r.contains("error")) {
        out << "error: " << escape_md(r["error"]) << " ||||||||\n";
        return;
      }
      out << fmt(r["patches"]) << " | " << fmt(r["t_junctions"]) << " | " << fmt(r["feature_coverage"], 3, true)
          << " | " << fmt(curves) << " | " << fmt(at(r, {"deviation", "max_relative"}), 2) << " | "
          << fmt(at(r, {"deviation", "rms_relative"}), 2) << " | " << fmt(r["valid"]) << " | " << ms(r["ms"]) << " |\n";
    };
    if (m.contains("methods"))
      for (auto& [name, r] : m["methods"].items()) row("method " + name, r, nullptr);
    for (const Json& r : m["sweep"]) row(r["setting"], r, r.contains("feature_curves") ? r["feature_curves"] : Json());
  }
}

// --sweep with --format csv: one row per mesh and setting (and per method run besides), with the
// ratios against the sweep's reference setting on the same mesh.
void write_sweep_csv(std::ostream& out, const std::vector<Json>& meshes) {
  out << "mesh,chains,setting,lengths,feature_length,tau,tagging,smoothness,smooth_angle_degrees,patches,t_junctions,"
         "feature_coverage,coverage_minus_chains,feature_curves,valid,ms,dev_max_rel,dev_rms_rel,patches_vs_ref,"
         "dev_rms_vs_ref,error\n";
  for (const Json& m : meshes) {
    if (!m.contains("sweep")) continue;
    const Json* ref = sweep_row(m, sweep_reference);
    const Json chains = m.contains("straight_chain_coverage") ? m["straight_chain_coverage"] : Json();
    auto line = [&](const std::string& label, const Json& r) {
      const Json cov = r.contains("feature_coverage") ? r["feature_coverage"] : Json();
      const Json patches = r.contains("patches") ? r["patches"] : Json();
      const Json dev_rms = at(r, {"deviation", "rms_relative"});
      Json minus = nullptr;
      if (cov.is_number() && chains.is_number()) minus = cov.get<double>() - chains.get<double>();
      auto get = [&](const char* k) { return r.contains(k) ? r[k] : Json(); };
      const std::vector<Json> fields = {m["mesh"],
                                        chains,
                                        label,
                                        get("lengths"),
                                        get("feature_length"),
                                        get("tau"),
                                        get("tagging"),
                                        get("smoothness"),
                                        get("smooth_angle_degrees"),
                                        patches,
                                        get("t_junctions"),
                                        cov,
                                        minus,
                                        get("feature_curves"),
                                        get("valid"),
                                        get("ms"),
                                        at(r, {"deviation", "max_relative"}),
                                        dev_rms,
                                        ref ? ratio(patches, (*ref)["patches"]) : Json(),
                                        ref ? ratio(dev_rms, at(*ref, {"deviation", "rms_relative"})) : Json(),
                                        get("error")};
      for (std::size_t i = 0; i < fields.size(); ++i) out << (i ? "," : "") << csv_field(fields[i]);
      out << "\n";
    };
    if (m.contains("methods"))
      for (auto& [name, r] : m["methods"].items()) line("method " + name, r);
    for (const Json& r : m["sweep"]) line(r["setting"], r);
  }
}

bool has_tolerance_sweep(const std::vector<Json>& meshes) {
  return std::any_of(meshes.begin(), meshes.end(), [](const Json& m) { return m.contains("tolerance_sweep"); });
}

void md_tolerance_sweep(std::ostream& out, const std::vector<Json>& meshes) {
  std::vector<std::string> labels;  // the tolerances, in the order of the runs
  for (const Json& m : meshes)
    if (m.contains("tolerance_sweep"))
      for (const Json& r : at(m["tolerance_sweep"], {"rows"}))
        if (std::find(labels.begin(), labels.end(), r["tolerance"].get<std::string>()) == labels.end())
          labels.push_back(r["tolerance"]);
  out << "\n### Layouts by tolerance (--sweep tolerance)\n\n"
         "Per mesh: the default layout (the paper's method, as `qmp fit`), its patches and the max deviation of its "
         "watertight fit / bounding-box diagonal; per tolerance T, the patches of the layout by tolerance (`qmp fit "
         "--tolerance T`); \"below\": T is below the max deviation of the paper's layout, which the result then is, "
         "beyond T (the tool refuses).\n\n"
         "| mesh | default: patches (max deviation) |";
  for (const std::string& l : labels) out << " T = " << escape_md(l) << " |";
  out << "\n|---|---:|";
  for (std::size_t i = 0; i < labels.size(); ++i) out << "---:|";
  out << "\n";
  for (const Json& m : meshes) {
    if (!m.contains("tolerance_sweep")) continue;
    const Json& sweep = m["tolerance_sweep"];
    const Json& def = at(sweep, {"default"});
    out << "| " << escape_md(m["mesh"]) << " | ";
    if (def.contains("error")) {
      out << "error: " << escape_md(def["error"]) << " |\n";
      continue;
    }
    out << fmt(def["patches"]) << " (" << percent(def["max_deviation_relative"]) << ") |";
    for (const std::string& l : labels) {
      const Json* row = nullptr;
      for (const Json& r : at(sweep, {"rows"}))
        if (r["tolerance"] == l) row = &r;
      if (!row || row->contains("error"))
        out << " " << (row ? "error" : dash) << " |";
      else
        out << " " << ((*row)["within_tolerance"].get<bool>() ? fmt((*row)["patches"]) : "below") << " |";
    }
    out << "\n";
  }
  out << "\nPer mesh and tolerance: patches of the paper's layout -> the result, the paths removed (last round), "
         "the max deviation of the result's watertight fit / diagonal, rounds = searches run (each checked by a "
         "watertight fit), ms = the tolerance stage (wall clock), time / default = CPU time of (paper's stages + "
         "tolerance stage) / (paper's stages + the default's watertight fit and measure).\n\n"
         "| mesh | T | T / diagonal | patches | removed | max deviation | within T | rounds | valid | ms | time / "
         "default |\n"
         "|---|---|---:|---:|---:|---:|---|---:|---|---:|---:|\n";
  for (const Json& m : meshes) {
    if (!m.contains("tolerance_sweep")) continue;
    const Json& def = at(m["tolerance_sweep"], {"default"});
    bool first = true;
    for (const Json& r : at(m["tolerance_sweep"], {"rows"})) {
      out << "| " << (first ? escape_md(m["mesh"]) : "") << " | " << escape_md(r["tolerance"]) << " | ";
      first = false;
      if (r.contains("error")) {
        out << "error: " << escape_md(r["error"]) << " |||||||||\n";
        continue;
      }
      out << percent(r["tolerance_relative"]) << " | " << fmt(r["patches_before"]) << " -> " << fmt(r["patches"])
          << " | " << fmt(r["removed"]) << " | " << percent(r["max_deviation_relative"]) << " | "
          << fmt(r["within_tolerance"]) << " | " << fmt(r["rounds"]) << " | " << fmt(r["valid"]) << " | " << ms(r["ms"])
          << " | " << fmt(time_vs_default(r, def), 3) << " |\n";
    }
  }
}

void write_tolerance_sweep_csv(std::ostream& out, const std::vector<Json>& meshes) {
  out << "mesh,row,tolerance,tolerance_relative,tolerance_absolute,patches,patches_default,removed,"
         "max_deviation_relative,default_max_deviation_relative,within_tolerance,rounds,valid,ms,cpu_ms,time_vs_"
         "default,"
         "error\n";
  for (const Json& m : meshes) {
    if (!m.contains("tolerance_sweep")) continue;
    const Json& def = at(m["tolerance_sweep"], {"default"});
    auto line = [&](const char* kind, const Json& r) {
      auto get = [&](const char* k) { return r.contains(k) ? r[k] : Json(); };
      const std::vector<Json> fields = {m["mesh"],
                                        kind,
                                        get("tolerance"),
                                        get("tolerance_relative"),
                                        get("tolerance_absolute"),
                                        get("patches"),
                                        at(def, {"patches"}),
                                        get("removed"),
                                        get("max_deviation_relative"),
                                        at(def, {"max_deviation_relative"}),
                                        get("within_tolerance"),
                                        get("rounds"),
                                        get("valid"),
                                        &r == &def ? at(def, {"fit_ms"}) : get("ms"),
                                        &r == &def ? at(def, {"fit_cpu_ms"}) : get("cpu_ms"),
                                        &r == &def ? Json() : time_vs_default(r, def),
                                        get("error")};
      for (std::size_t i = 0; i < fields.size(); ++i) out << (i ? "," : "") << csv_field(fields[i]);
      out << "\n";
    };
    line("default", def);
    for (const Json& r : at(m["tolerance_sweep"], {"rows"})) line("tolerance", r);
  }
}

}  // namespace qmp_bench
