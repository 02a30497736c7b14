#pragma once

// The benchmarks' shared scene: an 18 m x 6 m hallway with four obstacles, a person (a cylinder
// with front and back tags) and a cart (a box with front and left tags). render_bench draws it,
// vision_bench detects in it.

#include <utility>
#include <vector>

#include "vantage/core/geometry.h"
#include "vantage/model/scenario.h"

namespace vantage::bench {

/// The hallway's floor and obstacles (W, m).
inline Region HallwayRegion() {
  std::vector<Obstacle> obstacles;
  obstacles.push_back(MakeObstacle(Polygon{{{1.0, -1.2}, {2.2, -1.2}, {2.2, -0.4}, {1.0, -0.4}}},
                                   1.2, "obstacle 1"));
  obstacles.push_back(
      MakeObstacle(Polygon{{{4.5, 1.5}, {5.5, 1.0}, {6.0, 2.2}, {5.0, 2.6}}}, 2.0, "obstacle 2"));
  obstacles.push_back(MakeObstacle(Polygon{{{-4.0, 0.0}, {-3.4, 0.0}, {-3.4, 0.6}, {-4.0, 0.6}}},
                                   0.8, "obstacle 3"));
  obstacles.push_back(
      MakeObstacle(Polygon{{{2.5, 1.4}, {2.8, 1.4}, {2.8, 1.7}, {2.5, 1.7}}}, 1.0, "obstacle 4"));
  return MakeRegion(Polygon{{{-8.0, -2.0}, {10.0, -2.0}, {10.0, 4.0}, {-8.0, 4.0}}},
                    std::move(obstacles));
}

/// Target 1: a person, a 0.45 m cylinder with 0.2 m tags 3 (front) and 4 (back) at 1.2 m.
inline TargetSpec Person() {
  TargetSpec spec;
  spec.id = 1;
  spec.body.shape = BodyShape::kCylinder;
  spec.body.width = 0.45;
  spec.body.tags = {TagSpec{3, Face::kFront, 0.2, 1.2}, TagSpec{4, Face::kBack, 0.2, 1.2}};
  return spec;
}

/// Target 2: a cart, the default box with 0.2 m tags 5 (front) and 6 (left) at 1.2 m.
inline TargetSpec Cart() {
  TargetSpec spec;
  spec.id = 2;
  spec.body.tags = {TagSpec{5, Face::kFront, 0.2, 1.2}, TagSpec{6, Face::kLeft, 0.2, 1.2}};
  return spec;
}

}  // namespace vantage::bench
