// K) The zoo (sinew_bench --only zoo [--quick] [--design NAME]): designs nobody tuned,
// each made as a designer makes a new one (sim/design_trial.hpp): fitted to 13 cm on the
// ground, repaired where it needs it, meshed at the editor's node budget (700), the paper's
// defaults (30 kPa foam), suggested cables (with the paper's motor assembly), then the stand
// check with advice, and the advice applied once and checked again. The generated designs
// are mesh/zoo.hpp's (quadrupeds long and short, wide and narrow, thin- and thick-legged,
// one with a big head; a hexapod, a starfish, an inchworm, a biped on wide feet); the public
// meshes are Debian's assimp-testmodels (skipped with a message when not installed).
// The goal: every design that can stand stands; one that cannot gets advice that makes it
// stand at the first try; none is called "squashes" (too soft) when it tips.
// --quick: four of the generated designs, no public meshes.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "mesh/mesh_io.hpp"
#include "mesh/zoo.hpp"
#include "sim/design_trial.hpp"

namespace sinew::bench {
namespace {

struct PublicMesh {
  const char* name;
  const char* path;
  UpAxis up;
  std::optional<UpAxis> forward;
};

std::string advice_words(const StandReport& r) {
  std::string s;
  for (const StandAdvice& a : r.advice) {
    if (!s.empty()) s += ", ";
    std::string v = a.value.is_array() ? std::to_string(a.value.size()) + " nodes" : a.value.dump();
    if (a.field == "material.youngs_modulus" && a.value.is_number()) {
      char b[32];
      std::snprintf(b, sizeof b, "%.3g kPa", a.value.get<double>() * 1e-3);
      v = b;
    } else if (a.field == "motor_mass.mass" && a.value.is_number()) {
      char b[32];
      std::snprintf(b, sizeof b, "%.0f g", a.value.get<double>() * 1e3);
      v = b;
    }
    s += a.field + " " + v;
  }
  return s.empty() ? "-" : s;
}

}  // namespace

bool run_zoo_bench(bool quick, const std::string& only, nlohmann::ordered_json* out) {
  std::printf("\nK) the zoo: designs nobody tuned, fitted to 13 cm, meshed at the editor's 700-node budget, the paper's "
              "30 kPa foam, rigged, checked%s\n",
              quick ? " (--quick: four generated designs)" : "");
  std::fflush(stdout);
  struct Entry {
    std::string name, what;
    SurfaceMesh surface;
    bool may_not_stand = false;
  };
  std::vector<Entry> entries;
  const std::vector<ZooDesign> zoo = zoo_designs();
  const std::vector<std::string> quick_set = {"quadruped-short", "quadruped-narrow", "quadruped-big-head", "biped"};
  for (const ZooDesign& z : zoo) {
    if (quick && std::find(quick_set.begin(), quick_set.end(), z.name) == quick_set.end()) continue;
    if (!only.empty() && z.name != only) continue;
    entries.push_back({z.name, z.description, zoo_surface(z), z.may_not_stand});
  }
  const std::vector<PublicMesh> public_meshes = {
      {"Spider (assimp)", "/usr/share/assimp/models/STL/Spider_ascii.stl", UpAxis::kZ, std::nullopt},
      {"Wuson (assimp)", "/usr/share/assimp/models/OFF/Wuson.off", UpAxis::kY, UpAxis::kZ},
  };
  if (!quick)
    for (const PublicMesh& p : public_meshes) {
      if (!only.empty() && p.name != only) continue;
      if (!std::filesystem::exists(p.path)) {
        std::printf("  %s: %s is not installed (Debian package assimp-testmodels): skipped\n", p.name, p.path);
        continue;
      }
      ImportOptions io;
      io.up_axis = p.up;
      io.forward_axis = p.forward;
      auto s = import_surface(p.path, io);
      if (!s) {
        std::printf("  %s: %s\n", p.name, s.error().message.c_str());
        continue;
      }
      entries.push_back({p.name, p.path, *s, false});
    }

  bool ok = true;
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  struct Row {
    std::string name, repaired, verdict, advice, after, first, cables, note;
    int nodes = 0;
    double seconds = 0;
  };
  std::vector<Row> table;
  int goal_missed = 0;
  for (const Entry& e : entries) {
    std::printf("  %s: %s (%d vertices) ...\n", e.name.c_str(), e.what.c_str(), static_cast<int>(e.surface.vertices.rows()));
    std::fflush(stdout);
    DesignTrialOptions o;
    Result<DesignTrial> t = try_design(e.name, e.surface, o);
    if (!t) {
      std::printf("    failed: %s\n", t.error().message.c_str());
      table.push_back({e.name, "-", "error", "-", "-", "-", "-", t.error().message, 0, 0});
      rows.push_back({{"design", e.name}, {"error", t.error().message}});
      ok = false;
      continue;
    }
    const StandReport& c = t->check;
    std::printf("    %s%s\n", t->repaired ? "repaired: " : "no repair needed", t->repaired ? t->repair_note.c_str() : "");
    std::printf("    %d nodes, %d tets; rig: %s", t->nodes, t->tets,
                t->rig_error.empty() ? t->rig.summary().c_str() : (t->rig_error + "\n").c_str());
    std::printf("    check: %s\n", c.description.c_str());
    if (!c.advice.empty()) {
      for (const StandAdvice& a : c.advice) std::printf("    advice %s = %s: %s\n", a.field.c_str(), a.value.dump().c_str(), a.why.c_str());
      std::printf("    with the advice applied once: %s\n", t->after_description.c_str());
    }
    // the goal, as the issue states it
    const bool stands = c.verdict == Stance::kStands;
    // the designer's first try: the advice, applied once as `check --apply` does, and checked again
    const bool fixed_first_try = t->advice_applied && t->verdict_after == Stance::kStands;
    const bool tip_called_soft = c.verdict == Stance::kSquashes && c.max_tilt_deg > 10.0;
    const bool met = (stands || fixed_first_try) && !tip_called_soft;
    if (!met) ++goal_missed;
    Row r;
    r.name = e.name;
    r.repaired = t->wrapped ? "wrapped" : t->repaired ? "safe repairs" : "no";
    r.nodes = t->nodes;
    r.verdict = stance_word(c.verdict);
    r.advice = advice_words(c);
    r.after = t->advice_applied ? stance_word(t->verdict_after) : "-";
    r.first = t->advice_applied ? std::string(fixed_first_try ? "yes" : "no") + " (" + std::to_string(c.advice_rounds) +
                                      (c.advice_rounds == 1 ? " round)" : " rounds)")
                                : "-";
    r.cables = std::to_string(t->cables) + (t->along_length ? " (along)" : " (" + std::to_string(t->legs) + " legs)");
    r.seconds = t->seconds;
    r.note = met ? "" : "goal missed";
    table.push_back(r);
    nlohmann::ordered_json j;
    j["design"] = e.name;
    j["repaired"] = t->repaired;
    j["wrapped"] = t->wrapped;
    j["surface_vertices"] = t->surface_vertices;
    j["nodes"] = t->nodes;
    j["tets"] = t->tets;
    j["legs"] = t->legs;
    j["cables"] = t->cables;
    j["along_length"] = t->along_length;
    if (!t->rig_error.empty()) j["rig_error"] = t->rig_error;
    j["check"] = c.to_json();
    j["advice_applied"] = t->advice_applied;
    j["verdict_after_advice"] = t->advice_applied ? Json(stance_word(t->verdict_after)) : Json(nullptr);
    j["goal_met"] = met;
    j["seconds"] = t->seconds;
    j["seconds_mesh"] = t->seconds_mesh;
    j["seconds_rig"] = t->seconds_rig;
    j["seconds_check"] = t->seconds_check;
    j["seconds_after"] = t->seconds_after;
    rows.push_back(j);
  }
  std::printf("\n  %-22s %-13s %6s %-9s %-42s %-9s %-16s %-16s %7s\n", "design", "repaired?", "nodes", "verdict", "advice",
              "after", "first try? (check)", "cables", "seconds");
  for (const Row& r : table)
    std::printf("  %-22s %-13s %6d %-9s %-42s %-9s %-16s %-16s %7.1f %s\n", r.name.c_str(), r.repaired.c_str(), r.nodes,
                r.verdict.c_str(), r.advice.c_str(), r.after.c_str(), r.first.c_str(), r.cables.c_str(), r.seconds,
                r.note.c_str());
  std::printf("  goal (stands, or advice that makes it stand at the first try; a tip never called 'squashes'): %s\n",
              goal_missed == 0 ? "met by every design" : (std::to_string(goal_missed) + " design(s) missed it").c_str());
  if (out) *out = rows;
  return ok;
}

}  // namespace sinew::bench
