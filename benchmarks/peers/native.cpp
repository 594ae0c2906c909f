// The native side of the peers: Pinocchio and coal timed from C++, built by
// scripts/bench-peers against the headers and shared libraries of the
// installed pin and coal wheels (cmeel.prefix). It reads the inputs that
// bench_peers.py generated (the same ones every Python peer gets) and prints
// one JSON object with its figures, to set beside `prospect bench --json`.
//
// Measured, each the median over chunks of 50 calls in `passes` passes of all inputs:
//   FK of the tool frame (reduced right-arm model), FK of every frame of the
//   whole robot, the arm's 6x7 Jacobian, the collision check robot vs kitchen
//   (FK, geometry placements, coal's dynamic AABB-tree broad phase and GJK,
//   stopping at the first contact), the copy of Pinocchio's mutable state
//   (Data + GeometryData); IK per target (median of 3 solves), the same CLIK
//   loop as peers.py with the same restart configurations.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <coal/broadphase/broadphase_dynamic_AABB_tree.h>
#include <coal/shape/geometric_shapes.h>
#include <coal/BVH/BVH_model.h>

#include <pinocchio/parsers/urdf.hpp>
#include <pinocchio/algorithm/frames.hpp>
#include <pinocchio/algorithm/geometry.hpp>
#include <pinocchio/algorithm/jacobian.hpp>
#include <pinocchio/algorithm/joint-configuration.hpp>
#include <pinocchio/algorithm/kinematics.hpp>
#include <pinocchio/algorithm/model.hpp>
#include <pinocchio/collision/broadphase.hpp>
#include <pinocchio/collision/collision.hpp>
#include <pinocchio/spatial.hpp>

namespace pin = pinocchio;
using Eigen::VectorXd;
using Clock = std::chrono::steady_clock;

namespace {

struct Inputs {
  std::string urdf, share, root, tool;
  std::vector<std::string> arm_joints;
  double tol_p = 0, tol_o = 0, damping = 0;
  int iterations = 0, attempts = 0, passes = 0;
  VectorXd park, lower, upper;
  std::vector<VectorXd> restarts, arm_q, whole_q, planar_q;
  std::vector<pin::SE3> targets;  // tool in the chain root's frame
  struct Box {
    std::string name;
    double size[3];
    pin::SE3 pose;
  };
  std::vector<Box> boxes;
};

std::string expect(std::istream& in, const char* key) {
  std::string k;
  in >> k;
  if (k != key) throw std::runtime_error(std::string("inputs: expected ") + key + ", found " + k);
  return k;
}

VectorXd row(std::istream& in, long n) {
  VectorXd v(n);
  for (long i = 0; i < n; ++i) in >> v[i];
  if (!in) throw std::runtime_error("inputs: truncated");
  return v;
}

pin::SE3 pose16(std::istream& in) {
  Eigen::Matrix4d m;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) in >> m(r, c);
  return pin::SE3(m.topLeftCorner<3, 3>(), m.topRightCorner<3, 1>());
}

Inputs read(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  Inputs x;
  expect(in, "urdf"); in >> x.urdf;
  expect(in, "share"); in >> x.share;
  expect(in, "root"); in >> x.root;
  expect(in, "tool"); in >> x.tool;
  expect(in, "arm_joints");
  std::string line;
  std::getline(in, line);
  std::istringstream names(line);
  for (std::string n; names >> n;) x.arm_joints.push_back(n);
  expect(in, "ik"); in >> x.tol_p >> x.tol_o >> x.iterations >> x.attempts >> x.damping;
  expect(in, "passes"); in >> x.passes;
  std::streampos p = in.tellg();
  // park, lower, upper: one line each, of the reduced model's nq.
  auto line_vec = [&](const char* key) {
    expect(in, key);
    std::getline(in, line);
    std::istringstream s(line);
    std::vector<double> v;
    for (double d; s >> d;) v.push_back(d);
    return VectorXd(Eigen::Map<VectorXd>(v.data(), long(v.size())));
  };
  (void)p;
  x.park = line_vec("park");
  x.lower = line_vec("lower");
  x.upper = line_vec("upper");
  long n, m;
  expect(in, "restarts"); in >> n;
  for (long i = 0; i < n; ++i) x.restarts.push_back(row(in, x.park.size()));
  expect(in, "arm_q"); in >> n;
  for (long i = 0; i < n; ++i) x.arm_q.push_back(row(in, x.park.size()));
  expect(in, "whole_q"); in >> n >> m;
  for (long i = 0; i < n; ++i) x.whole_q.push_back(row(in, m));
  expect(in, "planar_q"); in >> n >> m;
  for (long i = 0; i < n; ++i) x.planar_q.push_back(row(in, m));
  expect(in, "targets"); in >> n;
  for (long i = 0; i < n; ++i) x.targets.push_back(pose16(in));
  expect(in, "boxes"); in >> n;
  for (long i = 0; i < n; ++i) {
    Inputs::Box b;
    in >> b.name >> b.size[0] >> b.size[1] >> b.size[2];
    b.pose = pose16(in);
    x.boxes.push_back(b);
  }
  if (!in) throw std::runtime_error("inputs: truncated");
  return x;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// The µs per call of f(i), i over n inputs: `passes` passes, each timed in
// chunks of CHUNK calls; the median over all chunks (a chunk is short enough
// that most run without being preempted on a loaded machine).
constexpr size_t CHUNK = 50;

template <class F>
double timed(int passes, size_t n, F&& f) {
  std::vector<double> t;
  for (int r = 0; r < passes; ++r) {
    for (size_t s = 0; s < n; s += CHUNK) {
      const size_t e = std::min(n, s + CHUNK);
      auto a = Clock::now();
      for (size_t i = s; i < e; ++i) f(i);
      t.push_back(std::chrono::duration<double, std::micro>(Clock::now() - a).count() / double(e - s));
    }
  }
  return median(t);
}

volatile double sink = 0;

// The CLIK of peers.py::pin_clik: body-frame log6 error, damped least squares
// with Jlog6, integrate, clamp; restarts from the shared configurations.
bool clik(const pin::Model& m, pin::Data& d, pin::FrameIndex tool, const pin::SE3& target, const Inputs& x, VectorXd& q) {
  pin::Data::Matrix6x J(6, m.nv);
  Eigen::Matrix<double, 6, 6> jlog;
  for (int attempt = 0; attempt < x.attempts; ++attempt) {
    q = (attempt == 0 ? x.park : x.restarts[size_t(attempt - 1)]).cwiseMax(x.lower).cwiseMin(x.upper);
    for (int it = 0; it < x.iterations; ++it) {
      pin::forwardKinematics(m, d, q);
      pin::updateFramePlacement(m, d, tool);
      const pin::SE3& now = d.oMf[tool];
      if ((now.translation() - target.translation()).norm() <= x.tol_p &&
          pin::log3(Eigen::Matrix3d(now.rotation().transpose() * target.rotation())).norm() <= x.tol_o)
        return true;
      const pin::SE3 imd = now.actInv(target);
      const Eigen::Matrix<double, 6, 1> err = pin::log6(imd).toVector();
      J.setZero();
      pin::computeFrameJacobian(m, d, q, tool, pin::LOCAL, J);
      pin::Jlog6(imd.inverse(), jlog);
      const pin::Data::Matrix6x Jc = -jlog * J;
      Eigen::Matrix<double, 6, 6> jjt = Jc * Jc.transpose();
      jjt.diagonal().array() += x.damping;
      const VectorXd v = -Jc.transpose() * jjt.ldlt().solve(err);
      q = pin::integrate(m, q, v).cwiseMax(x.lower).cwiseMin(x.upper);
    }
  }
  return false;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s INPUTS\n", argv[0]);
    return 2;
  }
  try {
    const Inputs x = read(argv[1]);
    const int P = x.passes;

    // ---- the models
    pin::Model model;
    pin::urdf::buildModel(x.urdf, model);
    std::vector<pin::JointIndex> lock;
    for (pin::JointIndex j = 1; j < pin::JointIndex(model.njoints); ++j)
      if (std::find(x.arm_joints.begin(), x.arm_joints.end(), model.names[j]) == x.arm_joints.end()) lock.push_back(j);
    const pin::Model arm = pin::buildReducedModel(model, lock, pin::neutral(model));
    pin::Data data(model), arm_data(arm);
    const pin::FrameIndex tool = arm.getFrameId(x.tool), root = arm.getFrameId(x.root);
    pin::framesForwardKinematics(arm, arm_data, pin::neutral(arm));
    const pin::SE3 root_in_world = arm_data.oMf[root];

    pin::Model planar;
    pin::urdf::buildModel(x.urdf, pin::JointModelPlanar(), planar);
    pin::GeometryModel geom;
    pin::urdf::buildGeom(planar, x.urdf, pin::COLLISION, geom, std::vector<std::string>{x.share});
    const size_t n_robot = geom.geometryObjects.size();
    for (auto& g : geom.geometryObjects) {
      auto bvh = std::dynamic_pointer_cast<coal::BVHModelBase>(g.geometry);
      if (!bvh) continue;
      bvh->buildConvexHull(false, "Qt");
      g.geometry = bvh->convex;
    }
    for (const auto& b : x.boxes)
      geom.addGeometryObject(pin::GeometryObject(b.name, 0, 0, b.pose, std::make_shared<coal::Box>(b.size[0], b.size[1], b.size[2])));
    for (size_t i = 0; i < n_robot; ++i)
      for (size_t k = 0; k < x.boxes.size(); ++k) geom.addCollisionPair(pin::CollisionPair(i, n_robot + k));
    pin::Data planar_data(planar);
    pin::GeometryData geom_data(geom);
    pin::BroadPhaseManagerTpl<coal::DynamicAABBTreeCollisionManager> manager(&planar, &geom, &geom_data);

    // ---- FK, Jacobian
    const size_t na = x.arm_q.size();
    const double fk_tool = timed(P, na, [&](size_t i) {
      pin::forwardKinematics(arm, arm_data, x.arm_q[i]);
      pin::updateFramePlacement(arm, arm_data, tool);
      sink = sink + arm_data.oMf[tool].translation()[0];
    });
    const double fk_all = timed(P, x.whole_q.size(), [&](size_t i) {
      pin::framesForwardKinematics(model, data, x.whole_q[i]);
      sink = sink + data.oMf.back().translation()[0];
    });
    pin::Data::Matrix6x J = pin::Data::Matrix6x::Zero(6, arm.nv);
    const double jacobian = timed(P, na, [&](size_t i) {
      pin::computeFrameJacobian(arm, arm_data, x.arm_q[i], tool, pin::LOCAL_WORLD_ALIGNED, J);
      sink = sink + J(0, 0);
    });

    // ---- IK
    std::vector<double> ik_t;
    std::vector<bool> ik_ok;
    std::vector<VectorXd> ik_q;
    for (const auto& t : x.targets) {
      const pin::SE3 target = root_in_world * t;
      std::vector<double> three;
      bool ok = false;
      VectorXd q;
      for (int r = 0; r < 3; ++r) {
        auto a = Clock::now();
        ok = clik(arm, arm_data, tool, target, x, q);
        three.push_back(std::chrono::duration<double, std::micro>(Clock::now() - a).count());
      }
      ik_t.push_back(median(three));
      ik_ok.push_back(ok);
      ik_q.push_back(q);
    }

    // ---- collision
    std::vector<bool> answers;
    for (const auto& q : x.planar_q) answers.push_back(pin::computeCollisions(planar, planar_data, manager, q, true));
    const double collision = timed(std::max(3, P / 3), x.planar_q.size(), [&](size_t i) {
      sink = sink + double(pin::computeCollisions(planar, planar_data, manager, x.planar_q[i], true));
    });

    // ---- fork: a copy of the mutable state (kinematics and collision), and of
    // the kinematic state alone; over at most 100 copies per pass.
    const size_t nf = std::min<size_t>(na, 100);
    const double fork = timed(P, nf, [&](size_t) {
      pin::Data d2(planar_data);
      pin::GeometryData g2(geom_data);
      sink = sink + d2.oMi[1].translation()[0] + double(g2.oMg.size());
    });
    const double fork_data = timed(P, nf, [&](size_t) {
      pin::Data d2(planar_data);
      sink = sink + d2.oMi[1].translation()[0];
    });

    // ---- JSON
    std::ostringstream o;
    o.precision(17);
    double mean = 0;
    size_t oks = 0;
    for (size_t i = 0; i < ik_t.size(); ++i) {
      mean += ik_t[i];
      oks += ik_ok[i];
    }
    mean /= double(std::max<size_t>(1, ik_t.size()));
    size_t hits = 0;
    for (bool b : answers) hits += b;
    o << "{\"fk_tool_us\": " << fk_tool << ", \"fk_all_us\": " << fk_all << ", \"jacobian_us\": " << jacobian
      << ", \"ik_median_us\": " << median(ik_t) << ", \"ik_mean_us\": " << mean
      << ", \"ik_success_rate\": " << double(oks) / double(std::max<size_t>(1, ik_t.size()))
      << ", \"collision_us\": " << collision << ", \"collision_colliding_fraction\": " << double(hits) / double(std::max<size_t>(1, answers.size()))
      << ", \"fork_us\": " << fork << ", \"fork_data_us\": " << fork_data << ", \"robot_geometries\": " << n_robot << ", \"frames\": " << model.nframes;
    o << ", \"collision_answers\": [";
    for (size_t i = 0; i < answers.size(); ++i) o << (i ? "," : "") << (answers[i] ? "true" : "false");
    o << "], \"ik_success\": [";
    for (size_t i = 0; i < ik_ok.size(); ++i) o << (i ? "," : "") << (ik_ok[i] ? "true" : "false");
    o << "], \"ik_solutions\": [";
    for (size_t i = 0; i < ik_q.size(); ++i) {
      o << (i ? "," : "");
      if (!ik_ok[i]) {
        o << "null";
        continue;
      }
      o << "[";
      for (long k = 0; k < ik_q[i].size(); ++k) o << (k ? "," : "") << ik_q[i][k];
      o << "]";
    }
    o << "]}";
    std::cout << o.str() << std::endl;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  }
  return 0;
}
