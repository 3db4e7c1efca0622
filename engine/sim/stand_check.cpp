#include "sim/stand_check.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "common/field_leaves.hpp"
#include "model/compile.hpp"
#include "model/feet.hpp"
#include "sim/simulator.hpp"

namespace sinew {
namespace {

constexpr double kTipDeg = 10.0;    // settled tilt beyond which it tipped
constexpr double kFallDeg = 45.0;   // ... and beyond which it fell over
constexpr double kSquashStrain = 0.3;  // its centre of mass sank by this much of its height
constexpr double kTargetStrain = 0.1;  // what a stiffness advice aims for

std::string fmt(const char* f, auto... a) {
  char b[700];
  std::snprintf(b, sizeof b, f, a...);
  return b;
}

double round_up_2(double v) {  // two significant figures, rounded up
  if (!(v > 0)) return v;
  const double p = std::pow(10.0, std::floor(std::log10(v)) - 1);
  return std::ceil(v / p - 1e-9) * p;
}

// "forward (+x)", "to its left (+z)": the larger of a horizontal direction's components
std::string direction_words(const Eigen::Vector2d& d) {
  if (std::abs(d.x()) >= std::abs(d.y())) return d.x() >= 0 ? "forward (+x)" : "backward (-x)";
  return d.y() >= 0 ? "to its left (+z)" : "to its right (-z)";
}

Eigen::Vector2d xz(const Eigen::Vector3d& p) { return {p.x(), p.z()}; }

// the rest shape, moved down so its lowest node is on the ground
Eigen::VectorXd grounded_rest(const Model& m, double& lowest) {
  Eigen::VectorXd X = m.rest_positions();
  lowest = 1e300;
  for (int i = 0; i < m.num_nodes(); ++i) lowest = std::min(lowest, X[3 * i + 1]);
  for (int i = 0; i < m.num_nodes(); ++i) X[3 * i + 1] -= lowest;
  return X;
}

std::vector<Eigen::Vector2d> hull_of(const std::vector<Foot>& feet, const Eigen::VectorXd& x) {
  std::vector<Eigen::Vector2d> pts;
  for (const Foot& f : feet)
    for (int n : f.nodes) pts.emplace_back(x[3 * n], x[3 * n + 2]);
  return convex_hull_xz(std::move(pts));
}

double rest_length_of(const Model& m, int c, const Eigen::VectorXd& x) {
  const auto p = cable_point_positions(m, c, x);
  double L = 0;
  for (size_t i = 1; i < p.size(); ++i) L += (p[i] - p[i - 1]).norm();
  return L;
}

std::string describe(const StandReport& r) {
  const double strain_pct = 100 * r.strain;
  const std::string feet = fmt("%zu %s with %.0f mm^2 of contact (%.2g kPa)", r.feet.size(), r.feet.size() == 1 ? "foot" : "feet",
                               r.contact_area * 1e6, r.pressure * 1e-3);
  const double travel = r.com_travel.norm();
  switch (r.verdict) {
    case Stance::kStands:
      return fmt("stands: its centre of mass is %.1f mm above the ground (it came down %.1f mm, %.0f%% of its height), "
                 "%.1f mm inside the hull of its feet, on %s, tilted %.1f degrees",
                 r.com_height * 1e3, r.sag * 1e3, strain_pct, r.support_margin * 1e3, feet.c_str(), r.tilt_deg);
    case Stance::kSquashes:
      return fmt("squashes: its centre of mass sank %.1f mm of its %.1f mm height (%.0f%%) on %s, against a Young's "
                 "modulus of %.3g kPa (it carries %.0f g, %.0f g of it the motor assembly); it stayed level (tilt %.1f degrees)",
                 r.sag * 1e3, r.com_height_rest * 1e3, strain_pct, feet.c_str(), r.youngs_modulus * 1e-3,
                 r.total_mass * 1e3, r.motor_mass * 1e3, r.tilt_deg);
    case Stance::kTips:
    case Stance::kFalls: {
      const std::string support =
          r.rest_feet == 0 ? std::string("at rest it touched the ground nowhere")
          : r.rest_support_margin < 0
              ? fmt("at rest its centre of mass was %.1f mm outside the hull of its %d foot patch%s", -r.rest_support_margin * 1e3,
                    r.rest_feet, r.rest_feet == 1 ? "" : "es")
              : fmt("at rest its centre of mass was %.1f mm inside the hull of its %d foot patch%s", r.rest_support_margin * 1e3,
                    r.rest_feet, r.rest_feet == 1 ? "" : "es");
      return fmt("%s %s: it turned %.0f degrees from upright (at most %.0f while settling) and its centre of mass moved "
                 "%.1f mm; %s; it came down %.1f mm (%.0f%% of its height) and rests on %s",
                 r.verdict == Stance::kFalls ? "falls over" : "tips over", direction_words(r.com_travel).c_str(), r.tilt_deg,
                 r.max_tilt_deg, travel * 1e3, support.c_str(), r.sag * 1e3, strain_pct, feet.c_str());
    }
    case Stance::kSlides:
      return fmt("slides %s: its centre of mass moved %.1f mm over the ground while it settled (%s%.2f mm/s at the end), "
                 "upright (tilt %.1f degrees)",
                 direction_words(r.com_travel).c_str(), travel * 1e3, r.max_speed >= 1e-4 ? "still moving at " : "",
                 r.max_speed * 1e3, r.tilt_deg);
    case Stance::kUnsettled:
      return fmt("does not settle: the solver stopped at step %d (%s) with its centre of mass %.1f mm down and a tilt of "
                 "%.0f degrees; check the mesh for flat tets and the cables for points that pull across the body",
                 r.steps, to_string(r.status), r.sag * 1e3, r.tilt_deg);
  }
  return "";
}

}  // namespace

const char* stance_word(Stance s) {
  switch (s) {
    case Stance::kStands: return "stands";
    case Stance::kSquashes: return "squashes";
    case Stance::kTips: return "tips";
    case Stance::kFalls: return "falls";
    case Stance::kSlides: return "slides";
    case Stance::kUnsettled: return "does not settle";
  }
  return "?";
}

StandReport classify_settling(const Model& m, const SettleResult& settled, const std::vector<double>& tilt_history) {
  StandReport r;
  r.total_mass = m.total_mass();
  r.body_mass = m.body_mass;
  r.motor_mass = m.motor_mass;
  r.youngs_modulus = m.youngs_modulus;
  r.steps = settled.steps;
  r.max_speed = settled.max_speed;
  r.status = settled.status;
  const Eigen::VectorXd X0 = m.rest_positions();
  double lowest = 0;
  const Eigen::VectorXd X = grounded_rest(m, lowest);
  const Eigen::VectorXd& x = settled.x.size() == X.size() ? settled.x : X0;
  const Eigen::Vector3d c0 = center_of_mass(m, X0), c1 = center_of_mass(m, x);
  r.com_height_rest = c0.y() - lowest;
  r.com_height = c1.y();
  r.sag = c0.y() - c1.y();
  r.strain = r.com_height_rest > 0 ? r.sag / r.com_height_rest : 0;
  r.tilt_deg = tilt_deg(m, x);
  r.max_tilt_deg = r.tilt_deg;
  for (double t : tilt_history) r.max_tilt_deg = std::max(r.max_tilt_deg, t);
  r.com_travel = xz(c1) - xz(c0);
  // the feet at rest and the centre of mass over them
  const std::vector<Foot> at_rest = rest_feet(m.surface, X);
  r.rest_feet = static_cast<int>(at_rest.size());
  r.rest_support_margin = support_margin(hull_of(at_rest, X), xz(c0));
  // the feet settled: the nodes within the contact's smoothing distance of the ground
  const std::vector<Foot> feet = find_feet(m.surface, x, std::max(m.contact.delta, 2e-4));
  for (const Foot& f : feet) {
    r.feet.push_back({f.centroid, f.area, static_cast<int>(f.nodes.size())});
    r.contact_area += f.area;
  }
  r.pressure = r.contact_area > 0 ? r.total_mass * m.gravity.norm() / r.contact_area : 0;
  r.support_margin = support_margin(hull_of(feet, x), xz(c1));
  // cables against their motors
  for (int c = 0; c < static_cast<int>(m.cables.size()); ++c) {
    const CableModel& cm = m.cables[c];
    CableStandCheck k;
    k.name = cm.name;
    k.rest_length = rest_length_of(m, c, X0);
    k.settled_length = rest_length_of(m, c, x);
    k.assembly_length = cm.assembly_length;
    if (cm.motor >= 0) {
      k.motor = m.motors[cm.motor].name;
      k.max_contraction = m.motors[cm.motor].max_contraction;
      // the cable's rest length alpha0 - u keeps a quarter of it (the Puppy pulls in 58%)
      k.range_fits = k.max_contraction <= 0.75 * k.assembly_length + 1e-12;
    }
    k.slack = std::max(0.0, k.assembly_length - k.settled_length);
    r.cables.push_back(k);
  }
  // the verdict, from what the body did
  const double length = std::max(m.body_length, 1e-3);
  const double travel = r.com_travel.norm();
  if (!succeeded(settled.status)) r.verdict = r.max_tilt_deg > kFallDeg ? Stance::kFalls : Stance::kUnsettled;
  else if (r.tilt_deg > kFallDeg) r.verdict = Stance::kFalls;
  else if (r.tilt_deg > kTipDeg || (settled.max_speed >= 1e-4 && r.tilt_deg > 0.5 * kTipDeg)) r.verdict = Stance::kTips;
  else if (r.strain > kSquashStrain) r.verdict = Stance::kSquashes;
  else if (travel > std::max(5e-3, 0.05 * length)) r.verdict = Stance::kSlides;
  else r.verdict = Stance::kStands;
  r.description = describe(r);
  return r;
}

namespace {

// a settling's verdict and the model it settled (the next round of advice reads it)
struct Settled {
  StandReport report;
  std::shared_ptr<const Model> model;
};

Result<Settled> settle_and_classify(const RobotSpec& spec, const TetMesh& mesh, const StandCheckOptions& o) {
  auto model = compile_model(spec, mesh);
  if (!model) return model.error();
  Simulator sim(*model);
  sim.options().cancel = o.cancel;
  Trajectory record;
  const SettleResult s = settle(sim, (*model)->rest_positions(), o.max_steps, o.velocity_tolerance, o.cancel, &record);
  if (s.cancelled) return Error{ErrorCode::kCancelled, "cancelled while the robot settled"};
  std::vector<double> tilts;
  double seconds = 0;
  for (size_t k = 0; k < record.states.size(); ++k) tilts.push_back(tilt_deg(**model, record.states[k]));
  for (const StepReport& rep : record.reports) seconds += rep.seconds;
  StandReport r = classify_settling(**model, s, tilts);
  r.seconds_per_step = record.reports.empty() ? 0 : seconds / static_cast<double>(record.reports.size());
  r.rollout_steps = spec.simulation.steps;
  r.rollout_seconds = r.seconds_per_step * r.rollout_steps;
  if (o.keep_frames) {  // the settling as it went, for the editor's playback
    r.frames.push_back((*model)->rest_positions());
    for (auto& x : record.states) r.frames.push_back(std::move(x));
  }
  return Settled{std::move(r), *model};
}

// the motor assembly moved over the support (and made heavy enough to bring the centre of
// mass over it), or nothing when no mass would
std::vector<StandAdvice> stance_advice(const RobotSpec& spec, const Model& m, const StandReport& r) {
  double lowest = 0;
  const Eigen::VectorXd X = grounded_rest(m, lowest);
  const std::vector<Foot> feet = rest_feet(m.surface, X);
  const std::vector<Eigen::Vector2d> hull = hull_of(feet, X);
  if (hull.size() < 3) return {};
  const Eigen::Vector2d target = polygon_centroid(hull);
  const double depth = support_margin(hull, target);
  if (!(depth > 0)) return {};
  // carriers: the highest nodes over the support's centre
  double hi = 0;
  for (int i = 0; i < m.num_nodes(); ++i) hi = std::max(hi, X[3 * i + 1]);
  const std::vector<int> nodes = assembly_nodes_over_feet(m.mesh.nodes, m.surface, std::max(spec.motor_mass.top_band, 0.05 * hi));
  if (nodes.empty()) return {};
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  for (int n : nodes) p += X.segment<3>(3 * n);
  p /= static_cast<double>(nodes.size());
  // the body without its assembly, then with mass `mass` at p
  const Eigen::Vector3d c_all = center_of_mass(m, X);
  const double M = m.total_mass(), Mm = m.motor_mass;
  Eigen::Vector3d c_motor = Eigen::Vector3d::Zero();
  for (int n : m.motor_nodes) c_motor += X.segment<3>(3 * n);
  if (!m.motor_nodes.empty()) c_motor /= static_cast<double>(m.motor_nodes.size());
  const double Mb = M - Mm;
  const Eigen::Vector3d c_body = Mb > 0 ? Eigen::Vector3d((M * c_all - Mm * c_motor) / Mb) : c_all;
  auto com_with = [&](double mass) { return Eigen::Vector2d(xz((Mb * c_body + mass * p) / (Mb + mass))); };
  const double wanted = 0.4 * depth;  // the centre of mass this far inside the support
  const double cap = 3.0 * Mb;
  double mass = std::max(Mm, 0.0);
  if (support_margin(hull, com_with(mass)) < wanted) {
    if (support_margin(hull, com_with(cap)) < wanted) return {};
    double lo = mass, hi_m = cap;
    for (int it = 0; it < 50; ++it) {
      const double mid = 0.5 * (lo + hi_m);
      (support_margin(hull, com_with(mid)) >= wanted ? hi_m : lo) = mid;
    }
    mass = hi_m;
  }
  mass = std::ceil(mass * 1e3) / 1e3;  // whole grams
  // nothing to advise where the assembly already sits there and weighs that (the rig puts it over the feet)
  std::vector<int> now = spec.motor_mass.nodes;
  std::sort(now.begin(), now.end());
  if (now == nodes && std::abs(mass - Mm) <= 1e-9) return {};
  std::vector<StandAdvice> out;
  Json jn = Json::array();
  for (int n : nodes) jn.push_back(n);
  out.push_back({"motor_mass.nodes", jn,
                 fmt("carry the motor assembly on the %zu highest nodes over the middle of its feet (%.1f, %.1f mm in x, z)",
                     nodes.size(), target.x() * 1e3, target.y() * 1e3)});
  if (std::abs(mass - Mm) > 1e-9)
    out.push_back({"motor_mass.mass", mass,
                   fmt("%.0f g there brings its centre of mass %.1f mm inside the hull of its feet (it was %.1f mm %s)",
                       mass * 1e3, support_margin(hull, com_with(mass)) * 1e3, std::abs(r.rest_support_margin) * 1e3,
                       r.rest_support_margin < 0 ? "outside" : "inside")});
  return out;
}

std::vector<StandAdvice> propose(const RobotSpec& spec, const Model& m, const StandReport& r) {
  switch (r.verdict) {
    case Stance::kStands:
    case Stance::kUnsettled: return {};
    case Stance::kSquashes: {
      // sag goes as 1 / E for small strains; beyond that the foam stiffens, so aim low and try it
      const double E = spec.material.youngs_modulus;
      const double E_new = round_up_2(E * std::max(1.5, r.strain / kTargetStrain));
      return {{"material.youngs_modulus", E_new,
               fmt("a stiffer material: its centre of mass sank %.0f%% of its height at %.3g kPa; at %.3g kPa it would "
                   "sink about %.0f%% (or make it lighter: it carries %.0f g)",
                   100 * r.strain, E * 1e-3, E_new * 1e-3, 100 * r.strain * E / E_new, r.total_mass * 1e3)}};
    }
    case Stance::kTips:
    case Stance::kFalls: {
      // a centre of mass over the edge of its support (or beyond it) needs its load moved; one well
      // inside it tipped because its legs gave way
      double lowest = 0;
      const Eigen::VectorXd X = grounded_rest(m, lowest);
      const auto hull = hull_of(rest_feet(m.surface, X), X);
      const double depth = hull.size() >= 3 ? support_margin(hull, polygon_centroid(hull)) : 0;
      if (r.rest_support_margin < 0.25 * depth) {
        auto a = stance_advice(spec, m, r);
        // no mass the body could carry brings its centre of mass over its feet: a stiffer body would tip all the same
        if (!a.empty() || r.rest_support_margin < 0) return a;
      }
      // its legs gave way: as stiff as would bring the sag (which grows as 1 / E) down to the
      // target, at least twice as stiff (a tipped body's sag is partly its turn)
      const double E = spec.material.youngs_modulus, E_new = round_up_2(E * std::max(2.0, r.strain / kTargetStrain));
      return {{"material.youngs_modulus", E_new,
               fmt("stiffer legs: its centre of mass was %.1f mm inside its feet at rest, yet it tipped as its legs bent "
                   "(%.0f%% of its height down); at %.3g kPa they would bend about %.0f%% as much",
                   r.rest_support_margin * 1e3, 100 * r.strain, E_new * 1e-3, 100 * E / E_new)}};
    }
    case Stance::kSlides: {
      if (spec.ground.friction_model == FrictionModel::kCoulomb) {
        const double theta = std::abs(spec.ground.incline_deg) * M_PI / 180;
        const double mu = std::ceil((std::tan(theta) + 0.2) * 10) / 10;
        return {{"ground.coulomb_friction", std::max(mu, spec.ground.coulomb_friction * 1.5),
                 "more friction: below tan(incline) + 0.2 a Coulomb contact holds"}};
      }
      const double f = round_up_2(std::max(2.0 * spec.ground.friction, 1.0));
      return {{"ground.friction", f, "more ground friction (the paper's viscous law: a creep slows with it, never stops)"}};
    }
  }
  return {};
}

}  // namespace

bool stood_enough(const StandReport& r) {
  return r.verdict == Stance::kStands || r.verdict == Stance::kTips || r.verdict == Stance::kSlides;
}

std::string settle_failure_message(const Model& model, const SettleResult& result) {
  const StandReport r = classify_settling(model, result);
  std::string hint;
  switch (r.verdict) {
    case Stance::kSquashes: hint = "a stiffer material, a lighter motor assembly or wider feet"; break;
    case Stance::kTips:
    case Stance::kFalls: hint = "its motor assembly over its feet, or a wider stance"; break;
    case Stance::kSlides: hint = "more ground friction"; break;
    default: break;
  }
  return "the robot " + r.description + (hint.empty() ? std::string() : "; it may stand with " + hint) +
         ". 'sinew --headless check ROBOT.json' tries the changes and says which one makes it stand (--apply writes it)";
}

Result<RobotSpec> apply_stand_advice(const RobotSpec& spec, const std::vector<StandAdvice>& advice) {
  RobotSpec out = spec;
  for (const StandAdvice& a : advice) {
    bool found = false;
    std::string error;
    for_each_leaf(out, "", [&](const std::string& path, const Field& f, auto& member) {
      if (path != a.field || found) return;
      found = true;
      try {
        archive_detail::read_value(a.value, path, f, member);
      } catch (const ArchiveFailure& e) {
        error = e.message;
      }
    });
    if (!found) return Error::invalid("advice names \"" + a.field + "\", which is not a field of the robot file");
    if (!error.empty()) return Error::invalid(error);
  }
  if (Status st = validate_robot(out, BodySource::kGiven); !st) return st.error();
  return out;
}

Result<StandReport> check_stand(const RobotSpec& spec, const TetMesh& mesh, const StandCheckOptions& o) {
  auto first = settle_and_classify(spec, mesh, o);
  if (!first) return first.error();
  StandReport report = first->report;
  if (!o.advise || report.verdict == Stance::kStands) return report;
  RobotSpec current = spec;
  Settled last = std::move(*first);  // each round proposes on the model the last one settled
  std::vector<StandAdvice> advice;
  for (int round = 0; round < o.advice_rounds; ++round) {
    const std::vector<StandAdvice> change = propose(current, *last.model, last.report);
    if (change.empty()) break;
    for (const StandAdvice& c : change) {  // a later value of a field replaces an earlier one
      auto it = std::find_if(advice.begin(), advice.end(), [&](const StandAdvice& a) { return a.field == c.field; });
      if (it != advice.end()) *it = c;
      else advice.push_back(c);
    }
    auto next = apply_stand_advice(spec, advice);
    if (!next) return next.error();
    auto tried = settle_and_classify(*next, mesh, o);
    if (!tried) return tried.error();
    current = *next;
    last = std::move(*tried);
    report.advice_rounds = round + 1;
    if (last.report.verdict == Stance::kStands) break;
  }
  report.advice = advice;
  report.advice_verified = !advice.empty() && last.report.verdict == Stance::kStands;
  report.stance_after_advice = advice.empty() ? std::string() : last.report.description;
  return report;
}

std::string StandReport::summary() const {
  std::string s = "verdict: " + description + "\n";
  s += fmt("mass: %.1f g (body %.1f g, motor assembly %.1f g); Young's modulus %.3g kPa\n", total_mass * 1e3, body_mass * 1e3,
           motor_mass * 1e3, youngs_modulus * 1e-3);
  s += fmt("centre of mass: %.1f mm high at rest, %.1f mm settled (down %.1f mm, %.0f%%); support margin %.1f mm at rest, "
           "%.1f mm settled; tilt %.1f degrees (at most %.1f)\n",
           com_height_rest * 1e3, com_height * 1e3, sag * 1e3, 100 * strain, rest_support_margin * 1e3, support_margin * 1e3,
           tilt_deg, max_tilt_deg);
  s += fmt("feet: %d at rest; settled on %zu, %.0f mm^2 in all (%.2g kPa)\n", rest_feet, feet.size(), contact_area * 1e6,
           pressure * 1e-3);
  for (size_t i = 0; i < feet.size() && i < 12; ++i)
    s += fmt("  foot %zu at (%.1f, %.1f) mm: %.0f mm^2, %d nodes\n", i + 1, feet[i].centroid.x() * 1e3,
             feet[i].centroid.z() * 1e3, feet[i].area * 1e6, feet[i].nodes);
  for (const CableStandCheck& c : cables) {
    s += fmt("cable %s: %.1f mm at rest", c.name.c_str(), c.rest_length * 1e3);
    if (!c.motor.empty())
      s += fmt(", motor %s pulls in up to %.1f mm%s", c.motor.c_str(), c.max_contraction * 1e3,
               c.range_fits ? "" : " (more than three quarters of the cable: shorten the range)");
    else
      s += ", no motor drives it";
    if (c.slack > 1e-4) s += fmt(", slack %.1f mm settled", c.slack * 1e3);
    s += "\n";
  }
  s += fmt("settling: %d steps, %.1f ms a step; a %d-step rollout takes about %.1f s here\n", steps, seconds_per_step * 1e3,
           rollout_steps, rollout_seconds);
  if (!advice.empty()) {
    s += advice_verified ? "advice (tried: with it the robot stands):\n" : "advice (tried, but the robot still does not stand):\n";
    for (const StandAdvice& a : advice) s += "  " + a.field + " = " + a.value.dump() + ": " + a.why + "\n";
    if (!advice_verified) s += "  with it: " + stance_after_advice + "\n";
  } else if (verdict != Stance::kStands) {
    s += "no change of the robot file found that makes it stand: change the body in your mesh tool (wider feet, a lower body)\n";
  }
  return s;
}

Json StandReport::to_json() const {
  Json j;
  j["verdict"] = stance_word(verdict);
  j["description"] = description;
  j["mass_kg"] = total_mass;
  j["motor_mass_kg"] = motor_mass;
  j["youngs_modulus_pa"] = youngs_modulus;
  j["com_height_rest_m"] = com_height_rest;
  j["com_height_m"] = com_height;
  j["sag_m"] = sag;
  j["tilt_deg"] = tilt_deg;
  j["max_tilt_deg"] = max_tilt_deg;
  j["com_travel_m"] = {com_travel.x(), com_travel.y()};
  j["rest_feet"] = rest_feet;
  j["rest_support_margin_m"] = rest_support_margin;
  j["support_margin_m"] = std::isfinite(support_margin) ? Json(support_margin) : Json(nullptr);
  j["contact_area_m2"] = contact_area;
  j["pressure_pa"] = pressure;
  Json f = Json::array();
  for (const StandFoot& ft : feet)
    f.push_back({{"centroid_m", {ft.centroid.x(), ft.centroid.y(), ft.centroid.z()}}, {"area_m2", ft.area}, {"nodes", ft.nodes}});
  j["feet"] = f;
  Json c = Json::array();
  for (const CableStandCheck& k : cables)
    c.push_back({{"name", k.name}, {"motor", k.motor}, {"rest_length_m", k.rest_length}, {"settled_length_m", k.settled_length},
                 {"max_contraction_m", k.max_contraction}, {"slack_m", k.slack}, {"range_fits", k.range_fits}});
  j["cables"] = c;
  j["settling_steps"] = steps;
  j["seconds_per_step"] = seconds_per_step;
  j["rollout_steps"] = rollout_steps;
  j["rollout_seconds"] = rollout_seconds;
  Json a = Json::array();
  for (const StandAdvice& ad : advice) a.push_back({{"field", ad.field}, {"value", ad.value}, {"why", ad.why}});
  j["advice"] = a;
  j["advice_verified"] = advice_verified;
  j["advice_rounds"] = advice_rounds;
  if (!stance_after_advice.empty()) j["with_advice"] = stance_after_advice;
  return j;
}

}  // namespace sinew
