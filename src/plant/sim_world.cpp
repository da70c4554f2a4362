#include "omni/plant/sim_world.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>

#include <box2d/box2d.h>

namespace omni::plant {

void check_team(const std::vector<RobotConfig>& robots, const std::vector<std::string>& names) {
  for (std::size_t i = 1; i < robots.size(); ++i) {
    const std::string who = "team member " + std::to_string(i + 1) + " (" +
                            (i < names.size() ? names[i] : robots[i].name) + ")";
    if (!same_arena(robots[i].arena, robots.front().arena)) {
      throw std::invalid_argument(who + ": arena: not the first member's; a team shares one arena");
    }
    if (robots[i].sim.physics_dt_s != robots.front().sim.physics_dt_s) {
      throw std::invalid_argument(who + ": sim.physics_dt_s: not the first member's; a team steps together");
    }
  }
}

SimWorld::SimWorld(const ArenaConfig& arena, double physics_dt_s)
    : world_(arena), dt_s_(physics_dt_s) {}

SimWorld::SimWorld(double physics_dt_s, const ArenaConfig& arena_after_first, bool robots_collide)
    : world_(robots_collide), dt_s_(physics_dt_s), arena_after_first_(arena_after_first) {
  world_.arena_ = arena_after_first;  // what add() checks against; the bodies come after the robot
}

std::unique_ptr<SimWorld> SimWorld::for_one(const ArenaConfig& arena, double physics_dt_s) {
  return std::unique_ptr<SimWorld>(new SimWorld(physics_dt_s, arena, false));
}

std::unique_ptr<SimWorld> SimWorld::team(const ArenaConfig& arena, double physics_dt_s) {
  return std::unique_ptr<SimWorld>(new SimWorld(physics_dt_s, arena, true));
}

SimWorld::~SimWorld() {
  robots_.clear();  // before the world they are in
}

SimRobot& SimWorld::add(const RobotConfig& config, OnTick on_tick) {
  if (config.sim.physics_dt_s != dt_s_) {
    throw std::invalid_argument("sim.physics_dt_s = " + std::to_string(config.sim.physics_dt_s) +
                                " s: this world steps " + std::to_string(dt_s_) + " s");
  }
  if (!same_arena(config.arena, world_.arena())) {
    throw std::invalid_argument("arena: not the arena of the world the robot is to join");
  }
  if (arena_after_first_ && !world_.robots_collide() && world_.robots() > 0) {
    throw std::invalid_argument("this world is one robot's own: it takes no other");
  }
  Member m;
  m.robot.reset(new SimRobot(config, world_));
  if (arena_after_first_ && !arena_added_) {
    world_.add_arena(*arena_after_first_);  // after the chassis, as in a world of the robot's own
    arena_added_ = true;
  }
  m.on_tick = std::make_shared<OnTick>(std::move(on_tick));
  robots_.push_back(std::move(m));
  return *robots_.back().robot;
}

void SimWorld::remove(const SimRobot& robot) {
  const auto it = std::find_if(robots_.begin(), robots_.end(),
                               [&robot](const Member& m) { return m.robot.get() == &robot; });
  if (it != robots_.end()) {
    *it->on_tick = nullptr;  // a step in progress calls it no more
    robots_.erase(it);
  }
}

Ball& SimWorld::add_ball(const BallConfig& config, double x_m, double y_m) {
  validate(config);
  if (!world_.robots_collide()) {
    throw std::invalid_argument("a ball: only in a team's world, where robots collide (SimWorld::team)");
  }
  b2BodyDef def;
  def.type = b2_dynamicBody;
  def.bullet = true;          // a kicked ball must not pass through a thin wall
  def.fixedRotation = true;   // its spin is not modelled (ball.hpp)
  def.allowSleep = false;
  def.position.Set(static_cast<float>(x_m), static_cast<float>(y_m));
  def.userData.pointer = 1;   // a ball, not a robot (Ball::after_step counts robots)
  b2Body* body = world_.world_->CreateBody(&def);
  world_.count_toi_body(1);  // a bullet
  b2CircleShape shape;
  shape.m_radius = static_cast<float>(config.radius_m);
  b2FixtureDef fixture;
  fixture.shape = &shape;
  fixture.density = 0.0f;
  fixture.friction = static_cast<float>(config.friction);
  fixture.restitution = static_cast<float>(config.restitution);
  fixture.restitutionThreshold = 0.1f;
  body->CreateFixture(&fixture);
  b2MassData mass;
  mass.mass = static_cast<float>(config.mass_kg);
  mass.center.SetZero();
  mass.I = static_cast<float>(0.4 * config.mass_kg * config.radius_m * config.radius_m);
  body->SetMassData(&mass);
  if (arena_after_first_ && !arena_added_) {
    world_.add_arena(*arena_after_first_);  // the first body in the world, then the arena
    arena_added_ = true;
  }
  balls_.push_back(std::unique_ptr<Ball>(new Ball(body, config)));
  balls_.back()->place(x_m, y_m);
  return *balls_.back();
}

std::vector<const SimRobot*> SimWorld::robots() const {
  std::vector<const SimRobot*> out;
  for (const Member& m : robots_) {
    out.push_back(m.robot.get());
  }
  return out;
}

std::ptrdiff_t SimWorld::robot_index(const b2Body* body) const {
  for (std::size_t i = 0; i < robots_.size(); ++i) {
    if (robots_[i].robot->plant_->chassis_ == body) {
      return static_cast<std::ptrdiff_t>(i);
    }
  }
  return -1;
}

std::vector<SimWorld::BallContact> SimWorld::ball_contacts() const {
  std::vector<BallContact> out;
  for (const std::unique_ptr<Ball>& ball : balls_) {
    std::vector<std::ptrdiff_t> touching;
    for (const b2ContactEdge* e = ball->body_->GetContactList(); e != nullptr; e = e->next) {
      const std::ptrdiff_t i = e->contact->IsTouching() ? robot_index(e->other) : -1;
      if (i >= 0 && std::find(touching.begin(), touching.end(), i) == touching.end()) {
        touching.push_back(i);
      }
    }
    std::sort(touching.begin(), touching.end());
    for (const std::ptrdiff_t i : touching) {
      out.push_back({ball.get(), robots_[static_cast<std::size_t>(i)].robot.get()});
    }
  }
  return out;
}

std::vector<SimWorld::RobotContact> SimWorld::robot_contacts() const {
  std::vector<RobotContact> out;
  if (!world_.robots_collide()) {
    return out;
  }
  const auto index_of = [this](const b2Body* body) { return robot_index(body); };
  struct Found {
    std::ptrdiff_t a, b;
    double impulse_n_s;
  };
  std::vector<Found> found;
  for (const b2Contact* c = world_.world_->GetContactList(); c != nullptr; c = c->GetNext()) {
    if (!c->IsTouching()) {
      continue;
    }
    const std::ptrdiff_t a = index_of(c->GetFixtureA()->GetBody());
    const std::ptrdiff_t b = index_of(c->GetFixtureB()->GetBody());
    if (a < 0 || b < 0) {
      continue;
    }
    double impulse = 0.0;
    const b2Manifold* manifold = c->GetManifold();
    for (int k = 0; k < manifold->pointCount; ++k) {
      impulse += manifold->points[k].normalImpulse;
    }
    found.push_back({std::min(a, b), std::max(a, b), impulse});
  }
  std::sort(found.begin(), found.end(),
            [](const Found& x, const Found& y) { return std::pair(x.a, x.b) < std::pair(y.a, y.b); });
  for (const Found& f : found) {
    out.push_back({robots_[static_cast<std::size_t>(f.a)].robot.get(), robots_[static_cast<std::size_t>(f.b)].robot.get(),
                   f.impulse_n_s});
  }
  return out;
}

void SimWorld::step() {
  for (const Member& m : robots_) {
    m.robot->plant_->begin_step();
  }
  for (const std::unique_ptr<Ball>& b : balls_) {
    b->before_step(dt_s_);
  }
  world_.step(dt_s_);
  for (const std::unique_ptr<Ball>& b : balls_) {
    b->after_step();
  }
  due_.clear();
  for (const Member& m : robots_) {
    m.robot->plant_->end_step();
    if (m.robot->finish_step()) {
      strike(*m.robot);
      if (*m.on_tick) {
        due_.push_back(m.on_tick);
      }
    }
  }
  // The callbacks may add and remove robots: they run after the step, from a list of their own.
  std::vector<std::shared_ptr<OnTick>> due;
  due.swap(due_);
  for (const std::shared_ptr<OnTick>& p : due) {
    // A copy: the callback may remove its own robot, which clears the stored one under it.
    const OnTick f = *p;
    if (f) {
      f();
    }
  }
  due.clear();
  due_.swap(due);  // keeps the capacity
}

void SimWorld::strike(SimRobot& robot) {
  const std::uint16_t kicks = robot.telemetry().kicks;
  if (kicks == robot.kicks_struck_) {
    return;
  }
  robot.kicks_struck_ = kicks;
  const std::optional<KickerConfig>& kicker = robot.config().kicker;
  if (!kicker) {
    return;
  }
  b2Body* chassis = robot.plant_->chassis_;
  const Pose2 X_WB = robot.plant_->pose();
  const double front_x = -std::cos(X_WB.theta);  // -x_B in the world frame: the robot's front
  const double front_y = -std::sin(X_WB.theta);
  for (const std::unique_ptr<Ball>& ball : balls_) {
    const double dx = ball->x_m() - X_WB.x;
    const double dy = ball->y_m() - X_WB.y;
    const double ahead = dx * front_x + dy * front_y;    // along -x_B
    const double across = -dx * front_y + dy * front_x;  // along y_B, up to its sign
    const double reach = robot.config().chassis.collision_radius_m + ball->config().radius_m +
                         kicker->reach_m;
    if (!(ahead > 0.0 && ahead <= reach && std::abs(across) <= 0.5 * kicker->width_m)) {
      continue;
    }
    const auto j_x = static_cast<float>(kicker->impulse_n_s * front_x);
    const auto j_y = static_cast<float>(kicker->impulse_n_s * front_y);
    ball->body_->ApplyLinearImpulseToCenter(b2Vec2(j_x, j_y), true);
    chassis->ApplyLinearImpulse(b2Vec2(-j_x, -j_y), ball->body_->GetPosition(), true);
    ++ball->kicks_;
    return;  // one plunger strikes one ball
  }
}

SimWorld& SimWorldPool::world_for(const RobotConfig& config) {
  const bool open_floor = config.arena.boxes.empty() && config.arena.circles.empty();
  if (open_floor) {
    for (const auto& w : worlds_) {
      if (w->shared() && w->physics_dt_s() == config.sim.physics_dt_s) {
        return *w;
      }
    }
    worlds_.push_back(std::make_unique<SimWorld>(config.arena, config.sim.physics_dt_s));
  } else {
    worlds_.push_back(SimWorld::for_one(config.arena, config.sim.physics_dt_s));
  }
  return *worlds_.back();
}

void SimWorldPool::step() {
  for (std::size_t i = 0; i < worlds_.size(); ++i) {  // a callback may add a world
    if (worlds_[i]->size() > 0) {
      worlds_[i]->step();
    }
  }
  // A robot's own world whose robot has left is done with.
  worlds_.erase(std::remove_if(worlds_.begin(), worlds_.end(),
                               [](const std::unique_ptr<SimWorld>& w) {
                                 return !w->shared() && w->size() == 0 && w->used();
                               }),
                worlds_.end());
}

std::size_t SimWorldPool::robots() const noexcept {
  std::size_t n = 0;
  for (const auto& w : worlds_) {
    n += w->size();
  }
  return n;
}

}  // namespace omni::plant
