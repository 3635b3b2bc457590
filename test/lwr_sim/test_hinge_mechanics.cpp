// The hinge's mechanics (door_keys.hpp, hinge_mechanics.hpp) measured on the door scene: the door released
// from the arm's grip (the weld off, gravity off so the arm stays put), a force pulling at the handle along
// the handle's z (out of the door: opening), stepped as ArmPhysics steps. Each mechanic is measured from
// the door's motion, not read back from the model: a spring's torque from where the door settles, a
// damper's from the speed it settles to, a catch's and a sticky hinge's breakaway from the force at which
// the door starts to move, a stop's stiffness from how far the door goes into it.
#include "lwr_sim/door_scene.hpp"
#include "lwr_sim/hinge_mechanics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <string>

namespace ss = safedoor::sim;

namespace {

std::string models_dir() { return std::string(SAFEDOOR_SOURCE_DIR) + "/models"; }

double deg(double rad) { return rad * 180.0 / M_PI; }

// The door alone, a pull at its handle.
class FreeDoor {
 public:
  explicit FreeDoor(ss::DoorSceneParams p) : params(std::move(p)) {
    params.obstacle_mass = 0.0;
    model = ss::load_model_from_string(ss::build_door_scene_mjcf(params, models_dir()));
    data = mj_makeData(model);
    mj_resetDataKeyframe(model, data, mj_name2id(model, mjOBJ_KEY, ss::kStartKey));
    model->eq_active[mj_name2id(model, mjOBJ_EQUALITY, ss::kWeld)] = 0;
    model->opt.gravity[2] = 0.0;
    handle_ = mj_name2id(model, mjOBJ_BODY, ss::kHandleBody);
    hinge.attach(model, params);
    hinge.update_friction(model);
    mj_forward(model, data);
  }
  ~FreeDoor() {
    mj_deleteData(data);
    mj_deleteModel(model);
  }

  double angle() const { return ss::door_angle(model, data); }
  double rate() const { return data->qvel[model->jnt_dofadr[mj_name2id(model, mjOBJ_JOINT, ss::kHingeJoint)]]; }

  // Steps for `seconds` with the pull force(t) (N); `until` may end it early (true: stop).
  void run(double seconds, const std::function<double(double)>& force,
           const std::function<bool()>& until = [] { return false; }) {
    const double t0 = data->time;
    while (data->time - t0 < seconds) {
      pull_n = force(data->time - t0);
      const mjtNum* r = data->xmat + 9 * handle_;  // the handle's z axis: column 2
      for (int i = 0; i < 3; ++i) data->xfrc_applied[6 * handle_ + i] = pull_n * r[3 * i + 2];
      hinge.apply(data);
      mj_step2(model, data);
      hinge.update_friction(model);
      mj_step1(model, data);
      if (until()) return;
    }
  }
  // Steps for `seconds` with a constant pull of `force_n`.
  void pull_for(double seconds, double force_n) { run(seconds, [=](double) { return force_n; }); }

  ss::DoorSceneParams params;
  ss::HingeMechanics hinge;
  mjModel* model = nullptr;
  mjData* data = nullptr;
  double pull_n = 0.0;

 private:
  int handle_ = -1;
};

ss::DoorSceneParams door(double start_deg) {
  ss::DoorSceneParams p;
  p.start_angle = start_deg;
  p.hinge_friction = 0.0;
  p.hinge_damping = 1.0;
  return p;
}

}  // namespace

// A return spring: where the door settles under two pulls gives the rate and the preload.
TEST(HingeMechanics, TheSpringsTorqueAtAnAngle) {
  ss::DoorSceneParams p = door(20.0);
  p.spring = 2.0;
  p.spring_preload = 1.0;
  double settled[2] = {};
  const double pulls[2] = {6.0, 8.0};
  for (int i = 0; i < 2; ++i) {
    FreeDoor d(p);
    d.pull_for(6.0, pulls[i]);
    settled[i] = d.angle();
    EXPECT_LT(std::abs(d.rate()), 1e-3);
  }
  const double w = p.door_width;
  const double rate = w * (pulls[1] - pulls[0]) / (settled[1] - settled[0]);
  const double preload = pulls[0] * w - rate * settled[0];
  std::printf("[ spring   ] pulls 6 and 8 N settle at %.2f and %.2f deg: %.3f Nm/rad, preload %.3f Nm "
              "(keys: 2 Nm/rad, 1 Nm); torque at %.1f deg %.3f Nm\n",
              deg(settled[0]), deg(settled[1]), rate, preload, deg(settled[1]), pulls[1] * w);
  EXPECT_NEAR(rate, 2.0, 0.02);
  EXPECT_NEAR(preload, 1.0, 0.02);
  EXPECT_NEAR(pulls[1] * w, -ss::spring_torque(ss::HingeModel::from(p, 0.0), settled[1]), 0.02);
}

// The speed a constant pull of `pull_n` settles to: pulled for `settle_s`, then measured over 0.5 s.
double settled_speed(FreeDoor& d, double pull_n, double settle_s) {
  d.pull_for(settle_s, pull_n);
  const double a0 = d.angle(), t0 = d.data->time;
  d.pull_for(0.5, pull_n);
  return (d.angle() - a0) / (d.data->time - t0);
}

// A soft-close damper: the speed a constant pull settles to gives the damper's torque at that speed.
TEST(HingeMechanics, TheDampersTorqueAtASpeed) {
  ss::DoorSceneParams p = door(10.0);
  p.hinge_damping = 5.0;
  FreeDoor d(p);
  const double pull = 5.0, torque = pull * p.door_width;  // 2 Nm: 0.4 rad/s expected
  const double speed = settled_speed(d, pull, 0.3);       // ~10 time constants I/c
  std::printf("[ damper   ] %.1f Nm of pull settles at %.4f rad/s: %.3f Nms/rad (key: 5), %.3f Nm at that "
              "speed\n", torque, speed, torque / speed, 5.0 * speed);
  EXPECT_NEAR(torque / speed, 5.0, 0.05);
}

// The force a pull ramping at `rate_n_per_s` reaches when the door has moved `moved_deg` from its start.
double breakaway_n(FreeDoor& d, double rate_n_per_s, double moved_deg, double seconds) {
  const double start = d.angle();
  d.run(seconds, [&](double t) { return rate_n_per_s * t; },
        [&] { return deg(d.angle() - start) > moved_deg; });
  return d.pull_n;
}

// A catch: the closed door held until the pull at the handle reaches (catch + friction) / width.
TEST(HingeMechanics, TheCatchsBreakawayForceAtTheHandle) {
  ss::DoorSceneParams p = door(0.0);
  p.catch_torque = 3.0;
  p.catch_width = 5.0;
  p.hinge_friction = 0.5;
  FreeDoor d(p);
  d.pull_for(0.5, 0.0);  // settles on the seal, pulled shut by the catch
  const double seated = d.angle();
  const double expected = (3.0 + 0.5) / p.door_width;
  const double at = breakaway_n(d, 1.0, deg(-seated) + 0.1, 20.0);
  d.pull_for(1.0, at);  // once out, the same pull takes the door out of the catch
  std::printf("[ catch    ] 3 Nm within 5 deg, friction 0.5 Nm: breaks away at %.3f N at the handle (expected "
              "%.3f N); 1 s later the door is at %.1f deg\n", at, expected, deg(d.angle()));
  EXPECT_NEAR(at, expected, 0.03 * expected);
  EXPECT_GT(deg(d.angle()), p.catch_width);
  FreeDoor weak(p);
  weak.pull_for(2.0, 0.9 * expected);
  // Held: the seal unloaded, the door no further than MuJoCo's soft dry friction lets it creep (about 0.15 deg).
  std::printf("[ catch    ] 90 %% of that pull for 2 s: the door at %.3f deg\n", deg(weak.angle()));
  EXPECT_LT(deg(weak.angle()), 0.5) << "90 % of the breakaway force must not open the door";
}

// A sticky hinge: at rest it holds up to the static friction, moving it brakes with the dynamic.
TEST(HingeMechanics, TheStaticFrictionsBreakaway) {
  ss::DoorSceneParams p = door(20.0);
  p.hinge_friction = 0.5;
  p.hinge_static_friction = 1.5;
  p.hinge_damping = 0.5;
  FreeDoor d(p);
  const double at = breakaway_n(d, 1.0, 0.05, 20.0);
  const double expected = 1.5 / p.door_width;
  // Moving, a pull of 0.8 Nm (above the dynamic, below the static) keeps it going: (0.8 - 0.5) / 0.5 rad/s.
  const double keep = 0.8 / p.door_width;
  const double speed = settled_speed(d, keep, 2.0);  // 6 time constants I / c
  const double dynamic = 0.8 - p.hinge_damping * speed;
  std::printf("[ stiction ] static 1.5 Nm: breaks away at %.3f N (expected %.3f N); moving under 0.8 Nm at %.3f "
              "rad/s: dynamic friction %.3f Nm (key 0.5)\n", at, expected, speed, dynamic);
  EXPECT_NEAR(at, expected, 0.03 * expected);
  EXPECT_NEAR(dynamic, 0.5, 0.02);
  FreeDoor rest(p);
  const double start = rest.angle();
  rest.pull_for(2.0, keep);
  EXPECT_LT(std::abs(deg(rest.angle() - start)), 0.01) << "0.8 Nm must not start the door at rest";
}

// The stop: a compliant one gives by torque / stop_stiffness; today's (stop_stiffness 0, the joint's
// limit) is a hard stop, its stiffness measured here.
TEST(HingeMechanics, TheStopsStiffness) {
  const auto penetration = [](double stiffness) {
    ss::DoorSceneParams p = door(20.0);
    p.blocked_at = 30.0;
    p.stop_stiffness = stiffness;
    p.hinge_damping = 2.0;
    FreeDoor d(p);
    d.pull_for(3.0, 10.0);  // 4 Nm into the stop
    return d.angle() - 30.0 * M_PI / 180.0;
  };
  const double torque = 10.0 * 0.4;
  const double bumper = penetration(300.0), rigid = penetration(0.0), hard = penetration(20000.0);
  std::printf("[ stop     ] 4 Nm into the stop: bumper 300 Nm/rad gives %.3f deg (%.0f Nm/rad), hard 20000 gives "
              "%.4f deg (%.0f Nm/rad), today's joint limit %.4f deg (%.0f Nm/rad)\n",
              deg(bumper), torque / bumper, deg(hard), torque / hard, deg(rigid), torque / rigid);
  EXPECT_NEAR(torque / bumper, 300.0, 6.0);
  EXPECT_NEAR(torque / hard, 20000.0, 1000.0);
  EXPECT_GT(torque / rigid, 2000.0) << "today's stop is a hard stop";
}

// A compliant stop's force starts from zero at contact and its damping grows with the penetration
// (Hunt-Crossley): a door meeting it at speed feels no step, and the stop never pulls it back.
TEST(HingeMechanics, TheStopsForceStartsFromZero) {
  ss::DoorSceneParams p = door(20.0);
  p.blocked_at = 30.0;
  p.stop_stiffness = 10000.0;
  const ss::HingeModel h = ss::HingeModel::from(p, 0.3);
  const double stop = 30.0 * M_PI / 180.0, rate = 0.1;
  EXPECT_EQ(ss::stop_torque(h, stop - 1e-6, rate), 0.0);
  EXPECT_NEAR(ss::stop_torque(h, stop + 1e-9, rate), 0.0, 1e-4) << "no step at contact, whatever the speed";
  const double d = 1e-3;  // 1 mrad in, approaching: spring plus damping; receding: less, never a pull
  EXPECT_NEAR(-ss::stop_torque(h, stop + d, rate), 10000.0 * d * (1.0 + ss::kStopDampingSPerRad * rate), 1e-9);
  EXPECT_LT(-ss::stop_torque(h, stop + d, -rate), 10000.0 * d);
  EXPECT_GE(-ss::stop_torque(h, stop + d, -10.0), 0.0);
}
