// The floor under the lockstep door opening: the same MuJoCo model (the emulator's ArmPhysics builds it
// from SceneConfig's defaults: door_scene.hpp's default scene, 0.5 ms step, the emulator's integrator and
// joint friction) stepped with no components and no FRI: bare mj_step1/mj_step2 on a copy of it. The arm is gravity-compensated through qfrc_applied (qfrc_bias after mj_step1, the
// emulator's step1/law/step2 pattern) and dragged by the weld, while a hinge torque (a PD law on a
// 4.5 deg/s ramp: 90 deg in 20 s, as the task) opens the door, so the box is met and pushed as in the run.
// Then the model's profile: MuJoCo's stage timers, contacts by geom pair, constraint rows, solver
// iterations, and the same run with a few model settings changed in memory (the files stay as they are).
//
//   bench_bare_mujoco [--seconds S] [--root DIR] [--no-variants] [--json FILE]
#include "lwr_sim/arm_physics.hpp"
#include "lwr_sim/door_scene.hpp"
#include "runtime/activity.hpp"
#include "runtime/source_tree.hpp"
#include "bench_options.hpp"

#include <mujoco/mujoco.h>
#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <map>
#include <string>
#include <vector>

using namespace safedoor;

namespace {

constexpr double kDoorSpeed = 4.5 * M_PI / 180.0;  // rad/s
constexpr double kDoorStiffness = 500.0;           // Nm/rad, tracking the planned angle
constexpr double kDoorDamping = 100.0;             // Nm s/rad
constexpr double kDoorTarget = 90.0 * M_PI / 180.0;

struct Run {
  double wall_s = 0, cpu_s = 0, steps = 0, ncon = 0, nefc = 0, iterations = 0, door_deg = 0;
  int warnings = 0;
  std::map<std::pair<int, int>, long> pairs;         // profiled: contact steps per geom pair
  std::vector<std::pair<std::string, double>> stages;  // profiled: MuJoCo stage timers, us per step
};

mjtNum timer_us() { return static_cast<mjtNum>(monotonic_ns()) * 1e-3; }

// This thread's CPU time: on a shared machine it leaves out the time other processes held the CPU.
double thread_cpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

Run run(const mjModel* m, double seconds, bool profile) {
  mjcb_time = profile ? timer_us : nullptr;
  mjData* d = mj_makeData(m);
  mj_resetDataKeyframe(m, d, mj_name2id(m, mjOBJ_KEY, sim::kStartKey));
  mj_forward(m, d);
  int arm[7];
  for (int i = 0; i < 7; ++i) arm[i] = m->jnt_dofadr[mj_name2id(m, mjOBJ_JOINT, sim::kArmJoints[i])];
  const int hinge = mj_name2id(m, mjOBJ_JOINT, sim::kHingeJoint);
  const int hinge_dof = m->jnt_dofadr[hinge], hinge_q = m->jnt_qposadr[hinge];
  const long steps = std::lround(seconds / m->opt.timestep);
  Run r;
  const int64_t t0 = monotonic_ns();
  const double cpu0 = thread_cpu_s();
  for (long k = 0; k < steps; ++k) {
    mj_step1(m, d);
    for (int dof : arm) d->qfrc_applied[dof] = d->qfrc_bias[dof];
    const double plan = std::min(kDoorTarget, kDoorSpeed * d->time);
    const double w = plan < kDoorTarget ? kDoorSpeed : 0.0;
    d->qfrc_applied[hinge_dof] = kDoorStiffness * (plan - d->qpos[hinge_q]) + kDoorDamping * (w - d->qvel[hinge_dof]);
    mj_step2(m, d);
    r.ncon += d->ncon;
    r.nefc += d->nefc;
    r.iterations += d->solver_iter;
    if (profile)
      for (int c = 0; c < d->ncon; ++c)
        ++r.pairs[{std::min(d->contact[c].geom1, d->contact[c].geom2), std::max(d->contact[c].geom1, d->contact[c].geom2)}];
  }
  r.wall_s = static_cast<double>(monotonic_ns() - t0) * 1e-9;
  r.cpu_s = thread_cpu_s() - cpu0;
  r.steps = static_cast<double>(steps);
  r.ncon /= r.steps;
  r.nefc /= r.steps;
  r.iterations /= r.steps;
  r.door_deg = d->qpos[hinge_q] * 180.0 / M_PI;
  for (int i = 0; i < mjNWARNING; ++i) r.warnings += d->warning[i].number;
  if (profile) {
    const std::pair<const char*, int> stages[] = {
        {"kinematics", mjTIMER_POS_KINEMATICS}, {"inertia", mjTIMER_POS_INERTIA},
        {"collision", mjTIMER_POS_COLLISION},   {"make constraints", mjTIMER_POS_MAKE},
        {"project constraints", mjTIMER_POS_PROJECT}, {"velocity", mjTIMER_VELOCITY},
        {"actuation", mjTIMER_ACTUATION},       {"acceleration", mjTIMER_ACCELERATION},
        {"constraint solver", mjTIMER_CONSTRAINT}};
    for (const auto& [name, id] : stages)
      r.stages.push_back({name, d->timer[id].duration / std::max(1, d->timer[id].number)});
    mjcb_time = nullptr;
  }
  mj_deleteData(d);
  return r;
}

std::string geom_name(const mjModel* m, int g) {
  const char* n = mj_id2name(m, mjOBJ_GEOM, g);
  if (n) return n;
  const char* b = mj_id2name(m, mjOBJ_BODY, m->geom_bodyid[g]);
  return std::string("geom ") + std::to_string(g) + " of " + (b ? b : "?");
}

struct Options {
  double seconds = 20.0;
  std::string root;
  std::string json;
  bool variants = true;
};

Options parse_options(int argc, char** argv) {
  Options o;
  o.root = source_path("");
  const bool ok = bench::parse_options(argc, argv,
                                       {{"--seconds", [&](const char* v) { o.seconds = std::atof(v); }},
                                        {"--root", [&](const char* v) { o.root = v; }},
                                        {"--json", [&](const char* v) { o.json = v; }}},
                                       {{"--no-variants", [&] { o.variants = false; }}});
  if (!ok) {
    std::fprintf(stderr, "usage: bench_bare_mujoco [--seconds S] [--root DIR] [--no-variants] [--json FILE]\n");
    std::exit(2);
  }
  return o;
}

// The model as the emulator builds it (ArmPhysics, with LWRSim's defaults: SceneConfig's, the door scene's
// defaults being the task's default scene), copied out to be stepped bare; with every_pair, the scene before
// it listed the pairs that can touch (the old floor).
mjModel* as_emulated(const std::string& root, bool every_pair) {
  sim::SceneConfig config;
  config.scene = "door";
  config.models_dir = root + "/models";
  config.door.every_pair = every_pair;
  const sim::ArmPhysics physics(config);
  return mj_copyModel(nullptr, physics.model());
}

// The model as the emulator builds it, then with one setting changed at a time (in memory), and the old scene.
struct Variant {
  const char* name;
  std::function<void(mjModel*)> apply;
  const mjModel* from = nullptr;
};

std::vector<Variant> variants_of(const mjModel* old) {
  std::vector<Variant> list = {{"as the emulator builds it", [](mjModel*) {}}};
  if (!old) return list;
  list.insert(list.end(), {
      {"every pair tested (the scene before 15)", [](mjModel*) {}, old},
      {"solver PGS", [](mjModel* v) { v->opt.solver = mjSOL_PGS; }},
      {"solver CG", [](mjModel* v) { v->opt.solver = mjSOL_CG; }},
      {"elliptic friction cones", [](mjModel* v) { v->opt.cone = mjCONE_ELLIPTIC; }},
      {"no joint frictionloss rows", [&](mjModel* v) {
         for (int i = 0; i < 7; ++i) v->dof_frictionloss[v->jnt_dofadr[mj_name2id(v, mjOBJ_JOINT, sim::kArmJoints[i])]] = 0;
       }},
  });
  return list;
}

// The runs are interleaved, three rounds, and each keeps its fastest: the machine's other load drifts, so
// comparing runs made minutes apart would measure the drift.
std::vector<Run> best_of_three(const mjModel* m, const std::vector<Variant>& list, double seconds) {
  std::vector<mjModel*> models;
  std::vector<Run> best(list.size());
  for (const Variant& var : list) {
    models.push_back(mj_copyModel(nullptr, var.from ? var.from : m));
    var.apply(models.back());
  }
  for (int round = 0; round < 3; ++round)
    for (std::size_t i = 0; i < list.size(); ++i) {
      const Run r = run(models[i], seconds, false);
      if (round == 0 || r.wall_s < best[i].wall_s) best[i] = r;
    }
  for (mjModel* v : models) mj_deleteModel(v);
  return best;
}

void print_base(const mjModel* m, const Run& base, double seconds) {
  const double us_per_step = base.wall_s / base.steps * 1e6;
  std::printf("bare MuJoCo %d.%d.%d, door scene (nq %d, nv %d, ngeom %d), %.1f s simulated in %.0f steps of %.1f ms\n",
              mj_version() / 100, mj_version() / 10 % 10, mj_version() % 10, m->nq, m->nv, m->ngeom, seconds,
              base.steps, m->opt.timestep * 1e3);
  std::printf("  wall %.3f s (best of 3), %.2f us per step, real-time factor %.1f; door at %.1f deg, %d warnings\n",
              base.wall_s, us_per_step, seconds / base.wall_s, base.door_deg, base.warnings);
  std::printf("  per step: %.2f contacts, %.1f constraint rows, %.2f solver iterations (solver %s, cone %s, "
              "iterations %d, tolerance %g)\n",
              base.ncon, base.nefc, base.iterations,
              m->opt.solver == mjSOL_NEWTON ? "Newton" : m->opt.solver == mjSOL_CG ? "CG" : "PGS",
              m->opt.cone == mjCONE_PYRAMIDAL ? "pyramidal" : "elliptic", m->opt.iterations, m->opt.tolerance);
}

// Where the time goes: a profiled run with MuJoCo's stage timers (the timer calls add a little). Returns the
// stages as JSON members.
std::string print_profile(const mjModel* m, double seconds) {
  const Run profiled = run(m, seconds, true);
  std::printf("  stage timers (us per step):");
  std::string stage_json;
  double staged = 0.0;
  for (const auto& [name, us] : profiled.stages) {
    staged += us;
    std::printf(" %s %.2f,", name.c_str(), us);
    stage_json += std::string(stage_json.empty() ? "" : ", ") + "\"" + name + "\": " + std::to_string(us);
  }
  std::printf(" sum %.2f\n", staged);
  std::printf("  contacts per step by geom pair:");
  for (auto& [pair, n] : profiled.pairs)
    std::printf(" %s/%s %.2f;", geom_name(m, pair.first).c_str(), geom_name(m, pair.second).c_str(), n / profiled.steps);
  std::printf("\n");
  return stage_json;
}

// The variants against the first run; returns them as JSON array elements.
std::string print_variants(const std::vector<Variant>& list, const std::vector<Run>& best) {
  const double us_per_step = best[0].wall_s / best[0].steps * 1e6;
  std::string variant_json;
  if (list.size() > 1) std::printf("  model variants (in memory), us per step:\n");
  for (std::size_t i = 1; i < list.size(); ++i) {
    const Run& r = best[i];
    const double us = r.wall_s / r.steps * 1e6;
    std::printf("    %-38s %6.2f us (%+4.0f %%), %.2f contacts, %.1f rows, %.2f iterations, door %.1f deg\n",
                list[i].name, us, 100.0 * (us / us_per_step - 1.0), r.ncon, r.nefc, r.iterations, r.door_deg);
    variant_json += std::string(variant_json.empty() ? "" : ",\n  ") + "{\"name\": \"" + list[i].name +
                    "\", \"us_per_step\": " + std::to_string(us) + ", \"door_deg\": " + std::to_string(r.door_deg) +
                    ", \"iterations\": " + std::to_string(r.iterations) + "}";
  }
  return variant_json;
}

void write_json(const std::string& path, double seconds, const Run& base, const std::string& stage_json,
                const std::string& variant_json) {
  std::ofstream f(path);
  f << "{\"seconds\": " << seconds << ", \"steps\": " << base.steps << ", \"wall_s\": " << base.wall_s
    << ", \"us_per_step\": " << base.wall_s / base.steps * 1e6 << ", \"rtf\": " << seconds / base.wall_s
    << ", \"cpu_s\": " << base.cpu_s
    << ", \"ncon\": " << base.ncon << ", \"nefc\": " << base.nefc << ", \"iterations\": " << base.iterations
    << ", \"door_deg\": " << base.door_deg << ", \"warnings\": " << base.warnings
    << ",\n \"stages_us\": {" << stage_json << "},\n \"variants\": [" << variant_json << "]}\n";
}

}  // namespace

int main(int argc, char** argv) {
  const Options o = parse_options(argc, argv);
  mjModel* m = as_emulated(o.root, false);
  mjModel* old = o.variants ? as_emulated(o.root, true) : nullptr;
  const std::vector<Variant> list = variants_of(old);
  const std::vector<Run> best = best_of_three(m, list, o.seconds);
  if (old) mj_deleteModel(old);
  print_base(m, best[0], o.seconds);
  const std::string stage_json = print_profile(m, o.seconds);
  const std::string variant_json = print_variants(list, best);
  if (!o.json.empty()) write_json(o.json, o.seconds, best[0], stage_json, variant_json);
  mj_deleteModel(m);
  return 0;
}
