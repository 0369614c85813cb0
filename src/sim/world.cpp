/// @file world.cpp  Primitives in a Bullet collision world; exact collision, clearance and
/// ray queries.
#include "drqn/sim/world.hpp"

#include "drqn/sim/scenario.hpp"
#include "geometry_detail.hpp"

#include <BulletCollision/NarrowPhaseCollision/btRaycastCallback.h>
#include <btBulletCollisionCommon.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace drqn::sim {

namespace {
constexpr int kObstacleGroup = 1;
constexpr int kGroundGroup = 64;
constexpr double kShapeMargin = 0.001;
constexpr double kContactDepth = 1e-4;
}  // namespace

double Primitive::footprintDistance(double x, double y) const {
  const double rx = x - x_m, ry = y - y_m;
  if (shape == Shape::Cylinder) return std::max(0.0, std::hypot(rx, ry) - half_x_m);
  const double c = std::cos(yaw_rad), s = std::sin(yaw_rad);
  const double lx = c * rx + s * ry, ly = -s * rx + c * ry;
  const double dx = std::max(0.0, std::abs(lx) - half_x_m);
  const double dy = std::max(0.0, std::abs(ly) - half_y_m);
  return std::hypot(dx, dy);
}

std::array<double, 4> Primitive::footprintBounds() const {
  if (shape == Shape::Cylinder) {
    return {x_m - half_x_m, y_m - half_x_m, x_m + half_x_m, y_m + half_x_m};
  }
  const double c = std::abs(std::cos(yaw_rad)), s = std::abs(std::sin(yaw_rad));
  const double ex = c * half_x_m + s * half_y_m, ey = s * half_x_m + c * half_y_m;
  return {x_m - ex, y_m - ey, x_m + ex, y_m + ey};
}

struct World::Bullet {
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher{&config};
  btDbvtBroadphase broadphase;
  btCollisionWorld world{&dispatcher, &broadphase, &config};
  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  std::vector<std::unique_ptr<btCollisionObject>> objects;  // one per primitive
  std::unique_ptr<btCollisionShape> ground_shape;
  std::unique_ptr<btCollisionObject> ground;
  std::unique_ptr<btCylinderShapeZ> robot_shape;
  btCollisionObject robot;
  double robot_radius = -1.0, robot_height = -1.0;

  ~Bullet() {
    for (auto& o : objects) world.removeCollisionObject(o.get());
    if (ground) world.removeCollisionObject(ground.get());
  }

  static btTransform transformOf(const Primitive& p) {
    btTransform tr;
    tr.setIdentity();
    tr.setOrigin(btVector3(static_cast<btScalar>(p.x_m), static_cast<btScalar>(p.y_m),
                           static_cast<btScalar>(0.5 * (p.z_min_m + p.z_max_m))));
    btQuaternion q(btVector3(0, 0, 1), static_cast<btScalar>(p.yaw_rad));
    tr.setRotation(q);
    return tr;
  }

  void add(const Primitive& p) {
    const auto hz = static_cast<btScalar>(0.5 * (p.z_max_m - p.z_min_m));
    std::unique_ptr<btCollisionShape> shape;
    if (p.shape == Primitive::Shape::Box) {
      shape = std::make_unique<btBoxShape>(btVector3(static_cast<btScalar>(p.half_x_m),
                                                     static_cast<btScalar>(p.half_y_m), hz));
    } else {
      const auto r = static_cast<btScalar>(p.half_x_m);
      shape = std::make_unique<btCylinderShapeZ>(btVector3(r, r, hz));
    }
    shape->setMargin(static_cast<btScalar>(kShapeMargin));
    auto obj = std::make_unique<btCollisionObject>();
    obj->setCollisionShape(shape.get());
    obj->setWorldTransform(transformOf(p));
    world.addCollisionObject(obj.get(), kObstacleGroup, -1);
    shapes.push_back(std::move(shape));
    objects.push_back(std::move(obj));
  }

  void setRobot(const Pose2D& pose, const RobotBody& body) {
    if (body.radius_m != robot_radius || body.height_m != robot_height) {
      robot_shape = std::make_unique<btCylinderShapeZ>(
          btVector3(static_cast<btScalar>(body.radius_m), static_cast<btScalar>(body.radius_m),
                    static_cast<btScalar>(0.5 * body.height_m)));
      robot_shape->setMargin(static_cast<btScalar>(kShapeMargin));
      robot.setCollisionShape(robot_shape.get());
      robot_radius = body.radius_m;
      robot_height = body.height_m;
    }
    btTransform tr;
    tr.setIdentity();
    tr.setOrigin(btVector3(static_cast<btScalar>(pose.x_m), static_cast<btScalar>(pose.y_m),
                           static_cast<btScalar>(0.5 * body.height_m)));
    tr.setRotation(btQuaternion(btVector3(0, 0, 1), static_cast<btScalar>(pose.yaw_rad)));
    robot.setWorldTransform(tr);
  }
};

World::World(const Scenario& scenario) {
  validateGeometry(scenario);
  base_ = wallsOf(scenario.arena);
  for (std::size_t i = 0; i < scenario.obstacles.size(); ++i) {
    const ObstacleSpec& o = scenario.obstacles[i];
    const std::size_t first = base_.size();
    for (const Primitive& p : primitivesOf(o, static_cast<int>(i))) base_.push_back(p);
    if (o.motion.active()) {
      Motion m;
      m.speed_mps = o.motion.speed_mps;
      m.loop.push_back({0.0, 0.0});
      for (const auto& w : o.motion.waypoints) m.loop.push_back({w[0] - o.x_m, w[1] - o.y_m});
      m.cumulative.push_back(0.0);
      for (std::size_t k = 0; k < m.loop.size(); ++k) {
        const auto& a = m.loop[k];
        const auto& b = m.loop[(k + 1) % m.loop.size()];
        m.cumulative.push_back(m.cumulative.back() + std::hypot(b[0] - a[0], b[1] - a[1]));
      }
      for (std::size_t k = first; k < base_.size(); ++k) m.primitives.push_back(static_cast<int>(k));
      if (m.cumulative.back() > 0.0) {
        motions_.push_back(std::move(m));
        moving_ = true;
      }
    }
  }
  current_ = base_;
  bullet_ = std::make_unique<Bullet>();
  for (const Primitive& p : current_) bullet_->add(p);
  // Ground: a slab whose top is z = 0, larger than the arena.
  const double gx = 0.5 * scenario.arena.size_x_m + 5.0, gy = 0.5 * scenario.arena.size_y_m + 5.0;
  bullet_->ground_shape = std::make_unique<btBoxShape>(
      btVector3(static_cast<btScalar>(gx), static_cast<btScalar>(gy), 0.5f));
  bullet_->ground_shape->setMargin(static_cast<btScalar>(kShapeMargin));
  bullet_->ground = std::make_unique<btCollisionObject>();
  bullet_->ground->setCollisionShape(bullet_->ground_shape.get());
  btTransform tr;
  tr.setIdentity();
  tr.setOrigin(btVector3(0, 0, -0.5f));
  bullet_->ground->setWorldTransform(tr);
  bullet_->world.addCollisionObject(bullet_->ground.get(), kGroundGroup, -1);
  bullet_->world.updateAabbs();
}

World::~World() = default;
World::World(World&&) noexcept = default;
World& World::operator=(World&&) noexcept = default;

void World::setTime(double t_s) {
  time_s_ = t_s;
  for (const Motion& m : motions_) {
    const double perimeter = m.cumulative.back();
    double s = std::fmod(m.speed_mps * t_s, perimeter);
    if (s < 0.0) s += perimeter;
    std::size_t k = 0;
    while (k + 1 < m.cumulative.size() - 1 && m.cumulative[k + 1] <= s) ++k;
    const auto& a = m.loop[k];
    const auto& b = m.loop[(k + 1) % m.loop.size()];
    const double seg = m.cumulative[k + 1] - m.cumulative[k];
    const double f = seg > 0.0 ? (s - m.cumulative[k]) / seg : 0.0;
    const double dx = a[0] + f * (b[0] - a[0]), dy = a[1] + f * (b[1] - a[1]);
    for (int idx : m.primitives) {
      const auto i = static_cast<std::size_t>(idx);
      current_[i].x_m = base_[i].x_m + dx;
      current_[i].y_m = base_[i].y_m + dy;
      btCollisionObject* obj = bullet_->objects[i].get();
      obj->setWorldTransform(Bullet::transformOf(current_[i]));
      bullet_->world.updateSingleAabb(obj);
    }
  }
}

bool World::collides(const Pose2D& pose, const RobotBody& body) const {
  struct Callback : btCollisionWorld::ContactResultCallback {
    bool hit = false;
    btScalar addSingleResult(btManifoldPoint& cp, const btCollisionObjectWrapper*, int, int,
                             const btCollisionObjectWrapper*, int, int) override {
      if (cp.getDistance() < -static_cast<btScalar>(kContactDepth)) hit = true;
      return 0;
    }
  } cb;
  cb.m_collisionFilterGroup = kObstacleGroup;
  cb.m_collisionFilterMask = kObstacleGroup;
  bullet_->setRobot(pose, body);
  bullet_->world.contactTest(&bullet_->robot, cb);
  return cb.hit;
}

bool World::collidesAnalytic(const Pose2D& pose, const RobotBody& body) const {
  for (const Primitive& p : current_) {
    if (p.z_min_m >= body.height_m || p.z_max_m <= 0.0) continue;
    if (p.footprintDistance(pose.x_m, pose.y_m) < body.radius_m) return true;
  }
  return false;
}

double World::clearance(const Pose2D& pose, const RobotBody& body) const {
  double best = std::numeric_limits<double>::infinity();
  for (const Primitive& p : current_) {
    const double dz = std::max({0.0, p.z_min_m - body.height_m, -p.z_max_m});
    const double dxy = std::max(0.0, p.footprintDistance(pose.x_m, pose.y_m) - body.radius_m);
    best = std::min(best, std::hypot(dxy, dz));
  }
  return best;
}

bool World::intersect(const Primitive& p, const Eigen::Vector3d& origin,
                      const Eigen::Vector3d& dir, double t_max, RayHit& hit) {
  const double o[3] = {origin.x(), origin.y(), origin.z()};
  const double d[3] = {dir.x(), dir.y(), dir.z()};
  double t = 0.0, n[3] = {0.0, 0.0, 0.0};
  bool ok;
  if (p.shape == Primitive::Shape::Box) {
    ok = detail::intersectBox(p, std::cos(p.yaw_rad), std::sin(p.yaw_rad), o, d, t_max, t, n);
  } else {
    ok = detail::intersectCylinder(p, o, d, t_max, t, n);
  }
  if (ok) {
    hit.t = t;
    hit.normal = Eigen::Vector3d(n[0], n[1], n[2]);
  }
  return ok;
}

bool World::raycast(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, double t_max,
                    RayHit& hit) const {
  bool found = false;
  double best = t_max;
  if (dir.z() < 0.0 && origin.z() > 0.0) {
    const double t = -origin.z() / dir.z();
    if (t < best) {
      best = t;
      found = true;
      hit.t = t;
      hit.normal = Eigen::Vector3d::UnitZ();
      hit.primitive = -1;
    }
  }
  RayHit h;
  for (std::size_t i = 0; i < current_.size(); ++i) {
    if (intersect(current_[i], origin, dir, best, h)) {
      best = h.t;
      found = true;
      hit = h;
      hit.primitive = static_cast<int>(i);
    }
  }
  return found;
}

double World::rayTestBullet(const Eigen::Vector3d& from, const Eigen::Vector3d& to) const {
  const btVector3 a(static_cast<btScalar>(from.x()), static_cast<btScalar>(from.y()),
                    static_cast<btScalar>(from.z()));
  const btVector3 b(static_cast<btScalar>(to.x()), static_cast<btScalar>(to.y()),
                    static_cast<btScalar>(to.z()));
  btCollisionWorld::ClosestRayResultCallback cb(a, b);
  // GJK convex cast: exact up to the shape margin (the default sub-simplex cast is off by
  // up to centimetres).
  cb.m_flags |= btTriangleRaycastCallback::kF_UseGjkConvexCastRaytest;
  bullet_->world.rayTest(a, b, cb);
  if (!cb.hasHit()) return -1.0;
  return static_cast<double>(cb.m_closestHitFraction);
}

}  // namespace drqn::sim
