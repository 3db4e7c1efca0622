// sinew_bench: the simulator's performance figures.
//   A) robots (robots/tripod.json, puppy.json, puppy_fine.json): factorization cost,
//      Newton iterations, step time and a 168-step rollout under a cyclic gait
//   B) the cantilever beams SOFA was timed on (PLATFORM.md, "Peer figure: SOFA")
//   C) CHOLMOD factorization and solve times per case, and where a rollout's time goes
//   D) motors: stop latency on a lost line, a silent controller and a user stop; the real-time loop
//   E) Gauss-Newton on the Puppy walk; F) random in-bounds controls (only with --only robustness); J) factorization reuse (--only reuse)
//   G) time to a gait from the default start (only with --only gaits);
//   H) sweeps: a 16-task Tripod sweep's speedup on local processes, Slurm's overhead per task (only with --only sweep)
//   I) calibration: the Puppy's walk from synthetic markers, 3 parameters (only with --only calibration)
//   K) the zoo: generated and public designs meshed, rigged and stand-checked (only with --only zoo [--design NAME])
//   L) co-design of the cable points against control-only optimization (only with --only codesign [--design NAME])
// Usage: sinew_bench [--quick] [--only robots|beams|optimization|motors|robustness|reuse|gaits|designs|zoo|codesign|sweep|calibration] [--designs-out DIR] [--design NAME] [--sinew PATH] [--trajectories N] [--robot NAME] [--draws uniform|extremes] [--robots DIR] [--json FILE] [--blas-threads N]
#include <dlfcn.h>
#include <unistd.h>

#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/atomic_file.hpp"
#include "measure.hpp"
#include "mesh/primitives.hpp"
#include "model/compile.hpp"
#include "sim/rollout.hpp"
#include "spec/robot_spec.hpp"

#ifndef SINEW_SOURCE_DIR
#define SINEW_SOURCE_DIR "."
#endif

namespace sinew::bench {
namespace {

using Json = nlohmann::ordered_json;

constexpr int kSteps = 168;
constexpr int kGaitPeriod = 72;

struct Options {
  bool quick = false;
  bool robots = true, beams = true, optimization = true, motors = true, robustness = false, reuse = false, gaits = false, sweep = false, designs = false, calibration = false, zoo = false, codesign = false;
  bool designs_files_only = false;
  std::string zoo_design;  // --only zoo or codesign: only this design (--design NAME)
  std::string designs_out = "/tmp/sinew_designs";  // --only designs writes its robot files here
#ifdef SINEW_BENCH_SINEW
  std::string sinew = SINEW_BENCH_SINEW;  // --only sweep runs it
#else
  std::string sinew;
#endif
  int trajectories = 1000;       // --only robustness: random trajectories per robot (a tenth on the fine Puppy)
  std::string robustness_robot;  // --only robustness: only this robot (tripod, puppy, puppy_fine); empty: all
  std::string robustness_draws;  // --only robustness: only these draws (uniform, extremes); empty: both
  std::string robots_dir = std::string(SINEW_SOURCE_DIR) + "/robots";
  std::string json_path;
  int blas_threads = 1;          // openblas_set_num_threads(n) before measuring (sinew itself uses 1)
};

void usage(const char* argv0) {
  std::printf(
      "usage: %s [--quick] [--only robots|beams|optimization|motors|robustness|reuse|gaits|designs|zoo|codesign|sweep|calibration] [--designs-out DIR] [--design NAME] [--sinew PATH] [--trajectories N] [--robot NAME] [--draws uniform|extremes] [--robots DIR] [--json FILE] [--blas-threads N]\n"
      "  --quick         fewer repetitions, skip the 3321-node beam (CI smoke runs)\n"
      "  --only WHAT     run only the robot table, the SOFA beams, the optimization or the motors section\n"
      "  --design NAME   with --only zoo: only this design (quadruped-long, hexapod, 'Spider (assimp)', ...);\n"
      "                  with --only codesign: only these cases, comma-separated (tripod, puppy, zoo designs)\n"
      "  --sinew PATH    with --only sweep: the sinew binary to run (default: the one built beside this)\n"
      "  --trajectories N  with --only robustness: random control trajectories per robot (default 1000; a tenth on the fine Puppy)\n"
      "  --robot NAME    with --only robustness: only tripod, puppy or puppy_fine\n"
      "  --draws WHICH   with --only robustness: only the uniform or only the extreme draws\n"
      "  --robots DIR    where tripod.json, puppy.json, puppy_fine.json live (default %s/robots)\n"
      "  --json FILE     also write the figures as JSON\n"
      "  --blas-threads N  set OpenBLAS's thread count (openblas_set_num_threads) before measuring\n",
      argv0, SINEW_SOURCE_DIR);
}

std::optional<Options> parse_args(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> const char* {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "%s needs a value\n", a.c_str());
        return nullptr;
      }
      return argv[++i];
    };
    if (a == "--quick") o.quick = true;
    else if (a == "--only") {
      const char* v = value();
      if (!v) return std::nullopt;
      if (std::strcmp(v, "robots") == 0) o.beams = o.optimization = o.motors = false;
      else if (std::strcmp(v, "beams") == 0) o.robots = o.optimization = o.motors = false;
      else if (std::strcmp(v, "optimization") == 0) o.robots = o.beams = o.motors = false;
      else if (std::strcmp(v, "motors") == 0) o.robots = o.beams = o.optimization = false;
      else if (std::strcmp(v, "sweep") == 0) {
        o.robots = o.beams = o.optimization = o.motors = false;
        o.sweep = true;
      } else if (std::strcmp(v, "robustness") == 0) {
        o.robots = o.beams = o.optimization = o.motors = false;
        o.robustness = true;
      } else if (std::strcmp(v, "reuse") == 0) {
        o.robots = o.beams = o.optimization = o.motors = false;
        o.reuse = true;
      } else if (std::strcmp(v, "calibration") == 0) {
        o.robots = o.beams = o.optimization = o.motors = false;
        o.calibration = true;
      } else if (std::strcmp(v, "gaits") == 0) {
        o.robots = o.beams = o.optimization = o.motors = false;
        o.gaits = true;
      } else if (std::strcmp(v, "zoo") == 0) {
        o.robots = o.beams = o.optimization = o.motors = false;
        o.zoo = true;
      } else if (std::strcmp(v, "codesign") == 0) {
        o.robots = o.beams = o.optimization = o.motors = false;
        o.codesign = true;
      } else if (std::strcmp(v, "designs") == 0 || std::strcmp(v, "designs-files") == 0) {
        o.robots = o.beams = o.optimization = o.motors = false;
        o.designs = true;
        o.designs_files_only = std::strcmp(v, "designs-files") == 0;  // write the robot files, optimize nothing
      }
      else {
        std::fprintf(stderr, "--only takes 'robots', 'beams', 'optimization', 'motors', 'robustness', 'reuse', 'gaits', 'designs', 'zoo', 'codesign', 'sweep' or 'calibration', not '%s'\n", v);
        return std::nullopt;
      }
    } else if (a == "--design") {
      const char* v = value();
      if (!v) return std::nullopt;
      o.zoo_design = v;
    } else if (a == "--designs-out") {
      const char* v = value();
      if (!v) return std::nullopt;
      o.designs_out = v;
    } else if (a == "--trajectories") {
      const char* v = value();
      if (!v) return std::nullopt;
      o.trajectories = std::atoi(v);
      if (o.trajectories < 1) {
        std::fprintf(stderr, "--trajectories needs a positive count, not '%s'\n", v);
        return std::nullopt;
      }
    } else if (a == "--sinew") {
      const char* v = value();
      if (!v) return std::nullopt;
      o.sinew = v;
    } else if (a == "--robot") {
      const char* v = value();
      if (!v) return std::nullopt;
      o.robustness_robot = v;
      if (o.robustness_robot != "tripod" && o.robustness_robot != "puppy" && o.robustness_robot != "puppy_fine") {
        std::fprintf(stderr, "--robot takes tripod, puppy or puppy_fine, not '%s'\n", v);
        return std::nullopt;
      }
    } else if (a == "--draws") {
      const char* v = value();
      if (!v) return std::nullopt;
      o.robustness_draws = v;
      if (o.robustness_draws != "uniform" && o.robustness_draws != "extremes") {
        std::fprintf(stderr, "--draws takes uniform or extremes, not '%s'\n", v);
        return std::nullopt;
      }
    } else if (a == "--robots") {
      const char* v = value();
      if (!v) return std::nullopt;
      o.robots_dir = v;
    } else if (a == "--json") {
      const char* v = value();
      if (!v) return std::nullopt;
      o.json_path = v;
    } else if (a == "--blas-threads") {
      const char* v = value();
      if (!v) return std::nullopt;
      o.blas_threads = std::atoi(v);
      if (o.blas_threads < 1) {
        std::fprintf(stderr, "--blas-threads needs a positive count, not '%s'\n", v);
        return std::nullopt;
      }
    } else if (a == "-h" || a == "--help") {
      usage(argv[0]);
      std::exit(0);
    } else {
      std::fprintf(stderr, "unknown option '%s'\n", a.c_str());
      usage(argv[0]);
      return std::nullopt;
    }
  }
  return o;
}

// ---- machine ---------------------------------------------------------------

struct Machine {
  unsigned hardware_threads = 0;
  long online_cpus = 0;
  std::string openblas_env;      // OPENBLAS_NUM_THREADS as set, or "unset"
  std::string omp_env;           // OMP_NUM_THREADS
  int openblas_threads = -1;     // openblas_get_num_threads() if the BLAS is OpenBLAS
  std::string openblas_config;   // openblas_get_config()
  std::string load_average;      // /proc/loadavg at start: other work on the machine skews timings
};

Machine discover_machine(int set_blas_threads) {
  Machine m;
  if (set_blas_threads > 0) {
    using SetFn = void (*)(int);
    if (void* f = dlsym(RTLD_DEFAULT, "openblas_set_num_threads")) reinterpret_cast<SetFn>(f)(set_blas_threads);
    else std::fprintf(stderr, "--blas-threads: the BLAS in use is not OpenBLAS; ignored\n");
  }
  m.hardware_threads = std::thread::hardware_concurrency();
  m.online_cpus = sysconf(_SC_NPROCESSORS_ONLN);
  const char* e = std::getenv("OPENBLAS_NUM_THREADS");
  m.openblas_env = e ? e : "unset";
  const char* o = std::getenv("OMP_NUM_THREADS");
  m.omp_env = o ? o : "unset";
  // CHOLMOD pulls in whatever libblas.so.3 the system's alternative points to;
  // OpenBLAS exports these, the reference BLAS does not
  using IntFn = int (*)();
  using StrFn = char* (*)();
  if (void* f = dlsym(RTLD_DEFAULT, "openblas_get_num_threads")) m.openblas_threads = reinterpret_cast<IntFn>(f)();
  if (void* f = dlsym(RTLD_DEFAULT, "openblas_get_config")) {
    const char* s = reinterpret_cast<StrFn>(f)();
    if (s) m.openblas_config = s;
  }
  if (auto la = read_file("/proc/loadavg"); la.ok()) {
    std::string s = *la;
    int fields = 0;
    size_t end = 0;
    while (end < s.size() && fields < 3) {
      end = s.find(' ', end);
      if (end == std::string::npos) end = s.size();
      else ++end;
      ++fields;
    }
    m.load_average = s.substr(0, end);
    while (!m.load_average.empty() && std::isspace(static_cast<unsigned char>(m.load_average.back())))
      m.load_average.pop_back();
  }
  return m;
}

// ---- cases -----------------------------------------------------------------

// what every case (robot or beam) reports
struct CaseFigures {
  std::string name;
  int nodes = 0, tets = 0, motors = 0;
  KernelTimes kernels;
  RolloutFigures rollout;
  double setup_seconds = 0;      // compile + (robots) settle, not part of any timing
  double ratio() const {
    return kernels.factor_ms > 0 ? rollout.seconds / (rollout.steps * 1e-3 * kernels.factor_ms) : 0;
  }
};

struct RobotResult {
  std::string file;
  std::string note;              // why it was skipped or failed; empty if measured
  bool error = false;            // the file exists but could not be used
  int settle_steps = 0;
  std::string settle_status;
  CaseFigures fig;
};

struct BeamResult {
  int nx = 0, ny = 0, nz = 0;
  std::string note;
  CaseFigures fig;
  double tip_dynamic_mm = 0;     // mean vertical displacement of the x = L face after the rollout
  double tip_static_mm = 0;      // ... at static equilibrium
  std::string static_status;
  int static_iterations = 0;
  double static_seconds = 0;
  double euler_bernoulli_mm = 0; // -q L^4 / (8 E I)
  double sofa_neo_s = 0, sofa_corot_s = 0;
};

RepeatPolicy policy_for(const Options& o) {
  RepeatPolicy p;
  p.min_reps = 10;
  p.max_reps = o.quick ? 10 : 100;
  p.budget_seconds = o.quick ? 0.0 : 2.0;
  return p;
}

RobotResult run_robot(const Options& opt, const std::string& file) {
  RobotResult r;
  r.file = file;
  r.fig.name = std::filesystem::path(file).stem().string();
  const std::string path = (std::filesystem::path(opt.robots_dir) / file).string();
  if (!std::filesystem::exists(path)) {
    r.note = "skipped: " + path + " does not exist (yet)";
    return r;
  }
  std::printf("  %s: loading and compiling ...\n", file.c_str());
  std::fflush(stdout);
  const auto t0 = Clock::now();
  auto spec = load_robot(path);
  if (!spec) {
    r.error = true;
    r.note = "could not load " + path + ": " + spec.error().message;
    return r;
  }
  auto model = compile_model(*spec);
  if (!model) {
    r.error = true;
    r.note = "could not compile " + path + ": " + model.error().message;
    return r;
  }
  const Model& m = **model;
  r.fig.nodes = m.num_nodes();
  r.fig.tets = static_cast<int>(m.mesh.tets.rows());
  r.fig.motors = m.num_motors();
  Simulator sim(*model);
  std::printf("  %s: %d nodes, %d tets, %d motors; settling ...\n", file.c_str(), r.fig.nodes, r.fig.tets, r.fig.motors);
  std::fflush(stdout);
  const SettleResult rest = settle(sim, m.rest_positions());
  r.settle_steps = rest.steps;
  r.settle_status = to_string(rest.status);
  r.fig.setup_seconds = seconds_since(t0);
  if (!succeeded(rest.status)) {
    r.error = true;
    r.note = "settling failed after " + std::to_string(rest.steps) + " steps: " + r.settle_status;
    return r;
  }
  std::printf("  %s: settled in %d steps; timing kernels and the rollout ...\n", file.c_str(), rest.steps);
  std::fflush(stdout);
  r.fig.kernels = measure_kernels(m, rest.x, policy_for(opt));
  const Eigen::MatrixXd u = cyclic_controls(m, kSteps, kGaitPeriod);
  r.fig.rollout = timed_rollout(sim, rest.x, rest.x, u);
  return r;
}

// mean vertical displacement [mm] of the nodes on the face x = L
double tip_displacement_mm(const Model& m, const Eigen::VectorXd& x, double L) {
  double sum = 0;
  int n = 0;
  for (int i = 0; i < m.num_nodes(); ++i)
    if (m.mesh.nodes(i, 0) > L - 1e-9) {
      sum += x[3 * i + 1] - m.mesh.nodes(i, 1);
      ++n;
    }
  return n ? 1e3 * sum / n : 0;
}

BeamResult run_beam(const Options& opt, int nx, int ny, int nz, double sofa_neo, double sofa_corot) {
  BeamResult b;
  b.nx = nx, b.ny = ny, b.nz = nz;
  b.sofa_neo_s = sofa_neo;
  b.sofa_corot_s = sofa_corot;
  const double L = 0.10, W = 0.02, Hh = 0.02;
  const double E = 3.0e4, nu = 0.35, rho = 48.0, g = 9.81;
  const auto t0 = Clock::now();
  const TetMesh mesh = make_box_tets(Eigen::Vector3d(L, Hh, W), nx, ny, nz);

  RobotSpec spec;
  spec.name = "cantilever " + std::to_string(nx) + "x" + std::to_string(ny) + "x" + std::to_string(nz);
  spec.body.tet_mesh_path = "inline";
  spec.material = {E, nu, rho};
  spec.motor_mass.mass = 0.0;
  spec.ground.enabled = false;
  spec.simulation.time_step = 0.033;
  spec.simulation.steps = kSteps;
  spec.simulation.gravity = g;
  auto compiled = compile_model(spec, mesh);
  b.fig.name = spec.name;
  if (!compiled) {
    b.note = "could not compile: " + compiled.error().message;
    return b;
  }
  auto model = std::make_shared<Model>(**compiled);
  model->pinned.assign(model->num_dofs(), 0);
  for (int i = 0; i < model->num_nodes(); ++i)
    if (model->mesh.nodes(i, 0) < 1e-9)
      for (int a = 0; a < 3; ++a) model->pinned[3 * i + a] = 1;
  const Model& m = *model;
  b.fig.nodes = m.num_nodes();
  b.fig.tets = static_cast<int>(m.mesh.tets.rows());
  Simulator sim(model);
  b.fig.setup_seconds = seconds_since(t0);
  std::printf("  beam %dx%dx%d: %d nodes, %d tets; timing kernels and the rollout ...\n", nx, ny, nz, b.fig.nodes,
              b.fig.tets);
  std::fflush(stdout);

  const Eigen::VectorXd rest = m.rest_positions();
  b.fig.kernels = measure_kernels(m, rest, policy_for(opt));
  const Eigen::MatrixXd u(kSteps, 0);
  b.fig.rollout = timed_rollout(sim, rest, rest, u);
  b.tip_dynamic_mm = tip_displacement_mm(m, b.fig.rollout.final_state, L);

  Eigen::VectorXd xs = rest;
  const StepReport st = sim.solve_static(Eigen::VectorXd(0), xs);
  b.static_status = to_string(st.status);
  b.static_iterations = st.iterations;
  b.static_seconds = st.seconds;
  b.tip_static_mm = tip_displacement_mm(m, xs, L);

  const double q = rho * g * W * Hh;        // load per length [N/m]
  const double I = W * Hh * Hh * Hh / 12;   // bending about z (sag along y)
  b.euler_bernoulli_mm = -1e3 * q * std::pow(L, 4) / (8 * E * I);
  return b;
}

// ---- printing --------------------------------------------------------------

void rule(int width) {
  std::printf("%s\n", std::string(width, '-').c_str());
}

const char* verdict(bool pass) { return pass ? "PASS" : "FAIL"; }

void print_robots(const std::vector<RobotResult>& robots, double dt) {
  std::printf("\nA) Robots: %d-step rollout from the settled rest state, cyclic gait u_m(t) = A_m (0.5 - 0.5 cos(2 pi t/%d + 2 pi m/M)), "
              "A_m = max_contraction_m / 2\n",
              kSteps, kGaitPeriod);
  const int w = 128;
  rule(w);
  std::printf("%-12s %7s %7s %6s | %10s %7s | %9s %9s %8s %9s %10s | %10s %7s\n", "robot", "nodes", "tets", "motors",
              "factor ms", "reps", "Newton/st", "factor/st", "ms/step", "halv/st", "converged", "rollout s", "ratio");
  rule(w);
  for (const RobotResult& r : robots) {
    if (!r.note.empty()) {
      std::printf("%-12s %s\n", r.fig.name.c_str(), r.note.c_str());
      continue;
    }
    const CaseFigures& f = r.fig;
    std::printf("%-12s %7d %7d %6d | %10.2f %7d | %9.2f %9.2f %8.1f %9.2f %6d/%-3d | %10.3f %7.2f\n", f.name.c_str(),
                f.nodes, f.tets, f.motors, f.kernels.factor_ms, f.kernels.factor_reps, f.rollout.newton_mean,
                f.rollout.factorizations_mean,
                f.rollout.ms_per_step, f.rollout.halvings_mean, f.rollout.converged, f.rollout.steps,
                f.rollout.seconds, f.ratio());
  }
  rule(w);
  std::printf("ratio = rollout seconds / (%d x one factorization). Simulated time of a rollout: %d x %.3f s = %.3f s.\n",
              kSteps, kSteps, dt, kSteps * dt);
  std::printf("Targets:\n");
  bool any = false;
  for (const RobotResult& r : robots) {
    if (!r.note.empty()) continue;
    any = true;
    const CaseFigures& f = r.fig;
    if (r.file == "puppy.json")
      std::printf("  %-12s rollout %.3f s < 5.6 s (faster than real time): %s\n", f.name.c_str(), f.rollout.seconds,
                  verdict(f.rollout.seconds < 5.6));
    std::printf("  %-12s ratio %.2f <= 2.5: %s;  all %d steps converged: %s%s%s\n", f.name.c_str(), f.ratio(),
                verdict(f.ratio() <= 2.5), f.rollout.steps, verdict(f.rollout.converged == f.rollout.steps),
                f.rollout.first_failure.empty() ? "" : "  first failure ", f.rollout.first_failure.c_str());
    std::printf("  %-12s (settled in %d steps; rollout: at most %d Newton iterations a step, %d steps with none, "
                "%d needed the PSD projection)\n",
                "", r.settle_steps, f.rollout.max_iterations, f.rollout.zero_iteration_steps, f.rollout.projected_steps);
  }
  if (!any) std::printf("  (no robot measured)\n");
}

void print_beams(const std::vector<BeamResult>& beams) {
  std::printf("\nB) SOFA's cantilever: 10 x 2 x 2 cm, x = 0 pinned, gravity -y 9.81, E = 30 kPa, nu = 0.35, "
              "rho = 48 kg/m^3, no ground, dt = 0.033 s, %d steps from rest\n",
              kSteps);
  const int w = 150;
  rule(w);
  std::printf("%-18s %6s %6s | %10s %8s %9s %10s | %10s %10s %8s | %9s %9s %9s | %s\n", "beam", "nodes", "tets",
              "rollout s", "ms/step", "Newton/st", "converged", "tip dyn mm", "static mm", "E-B mm", "SOFA neo",
              "SOFA coro", "ours/neo", "target");
  rule(w);
  for (const BeamResult& b : beams) {
    if (!b.note.empty()) {
      std::printf("%-18s %s\n", b.fig.name.c_str(), b.note.c_str());
      continue;
    }
    const CaseFigures& f = b.fig;
    const double rel = f.rollout.seconds / b.sofa_neo_s;
    const bool small = f.nodes < 1000;
    const double limit = small ? 1.0 : 0.3;
    std::printf("%-18s %6d %6d | %10.3f %8.2f %9.2f %6d/%-3d | %10.3f %10.3f %8.3f | %8.1fs %8.1fs %9.3f | <= %.1f x SOFA: %s\n",
                f.name.c_str(), f.nodes, f.tets, f.rollout.seconds, f.rollout.ms_per_step, f.rollout.newton_mean,
                f.rollout.converged, f.rollout.steps, b.tip_dynamic_mm, b.tip_static_mm, b.euler_bernoulli_mm,
                b.sofa_neo_s, b.sofa_corot_s, rel, limit, verdict(rel <= limit));
  }
  rule(w);
  for (const BeamResult& b : beams) {
    if (!b.note.empty()) continue;
    std::printf("  %s: rollout: at most %d Newton iterations a step, %d of %d steps with none (at rest); "
                "static solve %s in %d Newton iterations (%.3f s)%s%s\n",
                b.fig.name.c_str(), b.fig.rollout.max_iterations, b.fig.rollout.zero_iteration_steps,
                b.fig.rollout.steps, b.static_status.c_str(), b.static_iterations, b.static_seconds,
                b.fig.rollout.first_failure.empty() ? "" : "; rollout's first failure ",
                b.fig.rollout.first_failure.c_str());
  }
  std::printf("  tip = mean vertical displacement of the x = L face (negative: down); E-B = -q L^4/(8 E I), "
              "small-strain reference\n");
  std::printf("  SOFA: EulerImplicitSolver (one linearized solve a step) + SparseLDLSolver; Sinew: Newton to "
              "convergence every step\n");
}

void print_cholmod(const std::vector<const CaseFigures*>& cases) {
  std::printf("\nC) CHOLMOD (supernodal LL', pattern analysed once) and the Newton kernels, medians in ms "
              "(robots at the settled state, beams at rest)\n");
  const int w = 140;
  rule(w);
  std::printf("%-18s %7s %10s %9s | %10s %9s %10s %10s | %9s %9s %9s\n", "case", "DOFs", "nnz(L)", "analyze",
              "factorize", "solve x1", "solve x32", "x32/RHS", "Phi", "Phi+grad", "Phi+Hess");
  rule(w);
  for (const CaseFigures* c : cases) {
    const KernelTimes& k = c->kernels;
    std::printf("%-18s %7d %10ld %9.2f | %10.2f %9.3f %10.3f %10.4f | %9.3f %9.3f %9.3f%s\n", c->name.c_str(),
                3 * c->nodes, k.factor_nonzeros, k.analyze_ms, k.factor_ms, k.solve1_ms, k.solve32_ms,
                k.solve32_ms / 32, k.energy_ms, k.gradient_ms, k.hessian_ms,
                k.factor_ok ? "" : (k.projected ? "  (exact Hessian indefinite: projected)" : "  (not factorizable)"));
  }
  rule(w);

  std::printf("\nD) Where a rollout's time goes (estimated: kernel medians x the rollout's counts of iterations, "
              "halvings and evaluations)\n");
  rule(w);
  std::printf("%-18s %10s | %10s %10s %10s %10s %10s | %16s\n", "case", "rollout s", "assembly", "factorize",
              "solves", "Phi/grad", "other", "asm+fact (meas.)");
  rule(w);
  for (const CaseFigures* c : cases) {
    const TimeBreakdown b = estimate_breakdown(c->kernels, c->rollout);
    const double T = c->rollout.seconds > 0 ? c->rollout.seconds : 1;
    auto pct = [&](double s) { return 100 * s / T; };
    std::printf("%-18s %10.3f | %5.2f %3.0f%% %5.2f %3.0f%% %5.2f %3.0f%% %5.2f %3.0f%% %5.2f %3.0f%% | %9.3f %4.0f%%\n",
                c->name.c_str(), c->rollout.seconds, b.assembly, pct(b.assembly), b.factorization,
                pct(b.factorization), b.solves, pct(b.solves), b.evaluations, pct(b.evaluations), b.other,
                pct(b.other), c->rollout.assembly_factor_seconds, pct(c->rollout.assembly_factor_seconds));
  }
  rule(w);
  std::printf("  'asm+fact (meas.)' is the sum of StepReport::factorization_seconds (Hessian assembly + factorization, "
              "measured inside Newton)\n");
}

// ---- JSON ------------------------------------------------------------------

Json to_json(const KernelTimes& k) {
  return Json{{"factor_ok", k.factor_ok},     {"projected", k.projected},     {"factor_reps", k.factor_reps},
              {"analyze_ms", k.analyze_ms},   {"factor_ms", k.factor_ms},     {"solve1_ms", k.solve1_ms},
              {"solve32_ms", k.solve32_ms},   {"energy_ms", k.energy_ms},     {"gradient_ms", k.gradient_ms},
              {"hessian_ms", k.hessian_ms},   {"factor_nonzeros", k.factor_nonzeros}};
}

Json to_json(const CaseFigures& c) {
  const RolloutFigures& r = c.rollout;
  const TimeBreakdown b = estimate_breakdown(c.kernels, r);
  return Json{{"name", c.name},
              {"nodes", c.nodes},
              {"tets", c.tets},
              {"motors", c.motors},
              {"kernels", to_json(c.kernels)},
              {"rollout",
               {{"steps", r.steps},
                {"converged", r.converged},
                {"seconds", r.seconds},
                {"newton_iterations_per_step", r.newton_mean},
                {"factorizations_per_step", r.factorizations_mean},
                {"ms_per_step", r.ms_per_step},
                {"halvings_per_step", r.halvings_mean},
                {"projected_steps", r.projected_steps},
                {"zero_iteration_steps", r.zero_iteration_steps},
                {"max_iterations", r.max_iterations},
                {"assembly_factor_seconds", r.assembly_factor_seconds},
                {"first_failure", r.first_failure}}},
              {"ratio_rollout_over_factorizations", c.ratio()},
              {"breakdown_estimate_s",
               {{"assembly", b.assembly},
                {"factorization", b.factorization},
                {"solves", b.solves},
                {"evaluations", b.evaluations},
                {"other", b.other}}}};
}

}  // namespace
}  // namespace sinew::bench

namespace sinew::bench {
bool run_optimization_bench(const std::string& robots_dir, bool quick);
bool run_motors_bench(const std::string& robots_dir, bool quick);
bool run_robustness_bench(const std::string& robots_dir, int count, const std::string& only, const std::string& draws);
bool run_reuse_bench(const std::string& robots_dir);
bool run_gaits_bench(const std::string& robots_dir);
bool run_designs_bench(const std::string& out, bool files_only);
bool run_sweep_bench(const std::string& robots_dir, const std::string& sinew, bool quick);
bool run_calibration_bench(const std::string& robots_dir);
bool run_zoo_bench(bool quick, const std::string& only, Json* out);
bool run_codesign_bench(const std::string& robots_dir, bool quick, const std::string& only, Json* out);
}

int main(int argc, char** argv) {
  using namespace sinew;
  using namespace sinew::bench;
  const auto opt = parse_args(argc, argv);
  if (!opt) return 2;

  const Machine mach = discover_machine(opt->blas_threads);
  std::printf("sinew_bench%s: %u hardware threads (%ld CPUs online); OPENBLAS_NUM_THREADS=%s, OMP_NUM_THREADS=%s",
              opt->quick ? " --quick" : "", mach.hardware_threads, mach.online_cpus, mach.openblas_env.c_str(),
              mach.omp_env.c_str());
  if (mach.openblas_threads >= 0)
    std::printf("; OpenBLAS uses %d thread(s) [%s]\n", mach.openblas_threads, mach.openblas_config.c_str());
  else std::printf("; BLAS is not OpenBLAS (openblas_get_num_threads not found)\n");
  if (!mach.load_average.empty())
    std::printf("load average at start: %s (timings assume an otherwise idle machine)\n", mach.load_average.c_str());
  std::fflush(stdout);

  bool failed = false;
  std::vector<RobotResult> robots;
  std::vector<BeamResult> beams;
  double robot_dt = 0.033;
  if (opt->robots) {
    std::printf("\nrobots from %s\n", opt->robots_dir.c_str());
    for (const char* f : {"tripod.json", "puppy.json", "puppy_fine.json"}) {
      robots.push_back(run_robot(*opt, f));
      if (robots.back().error) {
        failed = true;
        std::printf("  %s: %s\n", f, robots.back().note.c_str());
      }
    }
  }
  if (opt->beams) {
    std::printf("\nbeams\n");
    beams.push_back(run_beam(*opt, 20, 4, 4, 1.7, 1.5));
    if (!opt->quick) beams.push_back(run_beam(*opt, 40, 8, 8, 71.0, 55.0));
    else {
      BeamResult skipped;
      skipped.fig.name = "cantilever 40x8x8";
      skipped.note = "skipped (--quick)";
      beams.push_back(skipped);
    }
    for (const BeamResult& b : beams)
      if (!b.note.empty() && b.note.rfind("skipped", 0) != 0) failed = true;
  }

  if (opt->optimization && !run_optimization_bench(opt->robots_dir, opt->quick)) failed = true;
  if (opt->motors && !run_motors_bench(opt->robots_dir, opt->quick)) failed = true;
  if (opt->robustness && !run_robustness_bench(opt->robots_dir, opt->trajectories, opt->robustness_robot, opt->robustness_draws)) failed = true;
  if (opt->reuse && !run_reuse_bench(opt->robots_dir)) failed = true;
  if (opt->gaits && !run_gaits_bench(opt->robots_dir)) failed = true;
  if (opt->designs && !run_designs_bench(opt->designs_out, opt->designs_files_only)) failed = true;
  if (opt->sweep && !run_sweep_bench(opt->robots_dir, opt->sinew, opt->quick)) failed = true;
  if (opt->calibration && !run_calibration_bench(opt->robots_dir)) failed = true;
  Json zoo_rows;
  if (opt->zoo && !run_zoo_bench(opt->quick, opt->zoo_design, &zoo_rows)) failed = true;
  Json codesign_rows;
  if (opt->codesign && !run_codesign_bench(opt->robots_dir, opt->quick, opt->zoo_design, &codesign_rows)) failed = true;
  if (opt->robots) print_robots(robots, robot_dt);
  if (opt->beams) print_beams(beams);
  std::vector<const CaseFigures*> cases;
  for (const RobotResult& r : robots)
    if (r.note.empty()) cases.push_back(&r.fig);
  for (const BeamResult& b : beams)
    if (b.note.empty()) cases.push_back(&b.fig);
  if (!cases.empty()) print_cholmod(cases);

  if (!opt->json_path.empty()) {
    Json j;
    j["machine"] = {{"hardware_threads", mach.hardware_threads},
                    {"online_cpus", mach.online_cpus},
                    {"OPENBLAS_NUM_THREADS", mach.openblas_env},
                    {"OMP_NUM_THREADS", mach.omp_env},
                    {"openblas_threads", mach.openblas_threads},
                    {"openblas_config", mach.openblas_config},
                    {"load_average", mach.load_average}};
    j["quick"] = opt->quick;
    j["steps"] = kSteps;
    j["robots"] = Json::array();
    for (const RobotResult& r : robots) {
      Json e = r.note.empty() ? to_json(r.fig) : Json{{"name", r.fig.name}};
      e["file"] = r.file;
      if (!r.note.empty()) e["note"] = r.note;
      else {
        e["settle_steps"] = r.settle_steps;
        e["targets"] = {{"ratio_le_2_5", r.fig.ratio() <= 2.5}};
        if (r.file == "puppy.json") e["targets"]["rollout_lt_5_6_s"] = r.fig.rollout.seconds < 5.6;
      }
      j["robots"].push_back(e);
    }
    j["beams"] = Json::array();
    for (const BeamResult& b : beams) {
      Json e = b.note.empty() ? to_json(b.fig) : Json{{"name", b.fig.name}};
      e["cells"] = {b.nx, b.ny, b.nz};
      if (!b.note.empty()) e["note"] = b.note;
      else {
        e["tip_dynamic_mm"] = b.tip_dynamic_mm;
        e["tip_static_mm"] = b.tip_static_mm;
        e["static_status"] = b.static_status;
        e["static_iterations"] = b.static_iterations;
        e["euler_bernoulli_mm"] = b.euler_bernoulli_mm;
        e["sofa_neo_hookean_s"] = b.sofa_neo_s;
        e["sofa_corotational_s"] = b.sofa_corot_s;
        const double rel = b.fig.rollout.seconds / b.sofa_neo_s;
        e["ours_over_sofa_neo_hookean"] = rel;
        e["target_met"] = rel <= (b.fig.nodes < 1000 ? 1.0 : 0.3);
      }
      j["beams"].push_back(e);
    }
    if (opt->zoo) j["zoo"] = zoo_rows;
    if (opt->codesign) j["codesign"] = codesign_rows;
    if (auto st = write_file_atomic(opt->json_path, j.dump(2) + "\n"); !st) {
      std::fprintf(stderr, "could not write %s: %s\n", opt->json_path.c_str(), st.error().message.c_str());
      failed = true;
    } else {
      std::printf("\nfigures written to %s\n", opt->json_path.c_str());
    }
  }
  return failed ? 1 : 0;
}
