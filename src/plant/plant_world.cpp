#include "omni/plant/plant_world.hpp"

#include <box2d/b2_timer.h>
#include <box2d/box2d.h>

// Box2D's profile timer, made free. Box2D 2.4 times every step and every island's solve with a
// b2Timer (gettimeofday) to fill b2World::GetProfile(), which omnibench never reads: four calls an
// island a step, one island a robot. These definitions stand in for the library's (an executable's
// definition of a symbol comes before a shared library's, and libbox2d calls these through its
// PLT), so the timer reads 0 and costs nothing. Measured: 16 robots in a team's world stepped
// 1.9x faster (docs/performance.md); no number of the simulation changes (the timer feeds nothing
// else). PlantWorldTest checks they are the ones that run.
void b2Timer::Reset() {}
float b2Timer::GetMilliseconds() const { return 0.0f; }

namespace omni::plant {
namespace {

constexpr int kBox2dVelocityIterations = 8;
constexpr int kBox2dPositionIterations = 3;

}  // namespace

// A fixture whose user data is set points at a count of its touching contacts (a chassis's:
// OmniPlant). Box2D calls BeginContact when a contact starts touching and EndContact when it stops
// or is destroyed touching, so the count is the number of its contacts whose IsTouching() holds.
class PlantWorld::TouchCounter final : public b2ContactListener {
 public:
  void BeginContact(b2Contact* contact) override { count(contact, 1); }
  void EndContact(b2Contact* contact) override { count(contact, -1); }

 private:
  static void count(b2Contact* contact, int change) {
    for (b2Fixture* fixture : {contact->GetFixtureA(), contact->GetFixtureB()}) {
      if (auto* touching = reinterpret_cast<int*>(fixture->GetUserData().pointer)) {
        *touching += change;
      }
    }
  }
};

PlantWorld::PlantWorld(bool robots_collide)
    : touches_(std::make_unique<TouchCounter>()),
      world_(std::make_unique<b2World>(b2Vec2(0.0f, 0.0f))),
      robots_collide_(robots_collide) {
  world_->SetContactListener(touches_.get());
  world_->SetContinuousPhysics(false);  // until a body needs it (count_toi_body)
}

void PlantWorld::count_toi_body(int change) noexcept {
  toi_bodies_ += change;
  world_->SetContinuousPhysics(toi_bodies_ > 0);
}

PlantWorld::PlantWorld(const ArenaConfig& arena, bool robots_collide) : PlantWorld(robots_collide) {
  add_arena(arena);
}

PlantWorld::~PlantWorld() = default;

void PlantWorld::add_arena(const ArenaConfig& arena) {
  arena_ = arena;
  for (const StaticBox& box : arena.boxes) {
    b2BodyDef wall;
    wall.position.Set(static_cast<float>(box.x_m), static_cast<float>(box.y_m));
    wall.angle = static_cast<float>(box.angle_rad);
    b2Body* body = world_->CreateBody(&wall);
    b2PolygonShape shape;
    shape.SetAsBox(static_cast<float>(box.half_width_m), static_cast<float>(box.half_height_m));
    body->CreateFixture(&shape, 0.0f);
    count_toi_body(1);
  }
  for (const StaticCircle& circle : arena.circles) {
    b2BodyDef post;
    post.position.Set(static_cast<float>(circle.x_m), static_cast<float>(circle.y_m));
    b2Body* body = world_->CreateBody(&post);
    b2CircleShape shape;
    shape.m_radius = static_cast<float>(circle.radius_m);
    body->CreateFixture(&shape, 0.0f);
    count_toi_body(1);
  }
}

void PlantWorld::step(double h) noexcept {
  // A world of one body (a robot alone on an open floor) has no contact and no joint: a contact
  // needs two bodies, and so does a joint. Box2D's velocity iterations solve only those, so one
  // iteration gives the bits that eight do (Box2dIterationsTest), for about 3 % of a run's
  // instructions (docs/performance.md). With more bodies the count stays, since a contact a step
  // begins it solves in that step.
  const int velocity_iterations = world_->GetBodyCount() == 1 ? 1 : kBox2dVelocityIterations;
  world_->Step(static_cast<float>(h), velocity_iterations, kBox2dPositionIterations);
}

bool same_arena(const ArenaConfig& a, const ArenaConfig& b) noexcept {
  if (a.boxes.size() != b.boxes.size() || a.circles.size() != b.circles.size()) {
    return false;
  }
  for (std::size_t i = 0; i < a.boxes.size(); ++i) {
    const StaticBox& p = a.boxes[i];
    const StaticBox& q = b.boxes[i];
    if (p.x_m != q.x_m || p.y_m != q.y_m || p.half_width_m != q.half_width_m ||
        p.half_height_m != q.half_height_m || p.angle_rad != q.angle_rad) {
      return false;
    }
  }
  for (std::size_t i = 0; i < a.circles.size(); ++i) {
    const StaticCircle& p = a.circles[i];
    const StaticCircle& q = b.circles[i];
    if (p.x_m != q.x_m || p.y_m != q.y_m || p.radius_m != q.radius_m) {
      return false;
    }
  }
  return true;
}

}  // namespace omni::plant
