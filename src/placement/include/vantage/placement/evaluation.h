#pragma once

/// @file
/// The sensor evaluation functions of Navarro-Serment, Dolan and Khosla, "Optimal Sensor Placement
/// for Cooperative Distributed Vision" (section IV.A): eq. (1) E_dist, eq. (2) E_facing,
/// eq. (3) E_total and eq. (5) E_combined, as pure functions of 2-D positions and poses in W.
///
/// Generalisations, each reducing to the paper with its default:
/// - a desired viewing angle alpha (EvaluationParams::view_angle; 0 = frontal, the paper's case);
/// - a field-of-view term (EvaluationParams::fov; 0 = off, the paper's case): a camera observing
///   several targets aims at the direction that centres the group (GroupAim) and must keep all of
///   them inside its horizontal field of view; E_combined is multiplied by 1 when the group's
///   angular span seen from the camera is at most the field of view, and by 0 otherwise;
/// - a region with obstacles (EvaluateInRegion): 0 where a camera cannot stand or a target is
///   hidden.

#include <vector>

#include "vantage/core/geometry.h"

namespace vantage {

/// Parameters of the evaluation function. Plain value; check with Validate().
struct EvaluationParams {
  /// Optimal camera-target distance d_opt of eq. (1) (m), chosen from the optics and the target
  /// size so the target fills the desired part of the image. > 0.
  double d_opt = 2.0;
  /// Distance tolerance sigma of eq. (1) (m): smaller penalises distance errors harder and makes
  /// the optimum sharper (and slower to search). > 0.
  double sigma = 0.4;
  /// Desired viewing angle alpha (rad): where the camera should stand around the target,
  /// measured counter-clockwise from the target's facing direction. 0 is the frontal view of the
  /// paper; pi/2 the target's left profile. Any finite value.
  double view_angle = 0.0;
  /// Horizontal field of view (rad) for the multi-target FOV term; 0 disables it (the paper).
  /// In [0, 2 pi). Larger tolerates more spread-out groups.
  double fov = 0.0;
  /// A camera closer than this (m) to a wall or an obstacle cannot stand there (EvaluateInRegion
  /// gives 0): the radius of the robot that carries it, so that optimal positions are reachable.
  /// 0 is the paper's point camera, which may stand against a wall. >= 0.
  double clearance = 0.0;
};

/// @throws InputError naming the field (d_opt, sigma, view_angle, fov, clearance) and its value
/// when d_opt or sigma is not finite and > 0, view_angle is not finite, fov is outside [0, 2 pi),
/// or clearance is not finite and >= 0.
void Validate(const EvaluationParams& params);

/// theta_aim of the paper (Fig. 1): the bearing (rad, in (-pi, pi]) of the vector from the camera
/// position p_WC toward the target position p_WG, i.e. the view direction that centres the target.
double AimAngle(const Vector2& p_WC, const Vector2& p_WG);

/// Eq. (1): exp(-1/2 ((|p_WC - p_WG| - d_opt) / sigma)^2), in (0, 1].
/// @param p_WC camera position in W (m). @param X_WG target pose in W (m, rad).
double EDist(const Vector2& p_WC, const Pose2& X_WG, double d_opt, double sigma);

/// Eq. (2), generalised to a viewing angle alpha: 1/2 (1 - cos(theta_aim - phi - alpha)), in
/// [0, 1]. With alpha = 0 this is the paper's eq. (2): 1 when the target faces the camera.
/// 0 when p_WC coincides with the target (no view direction exists).
/// @param p_WC camera position in W (m). @param X_WG target pose in W; theta = phi (rad).
double EFacing(const Vector2& p_WC, const Pose2& X_WG, double view_angle = 0.0);

/// Eq. (3): E_total = E_dist * E_facing, with the camera aimed at theta_aim (eq. 4's constraint).
double ETotal(const Vector2& p_WC, const Pose2& X_WG, const EvaluationParams& params);

/// The view direction that centres a group of targets seen from p_WC: the middle of the smallest
/// arc of bearings that contains every target, and that arc's width.
struct GroupAim {
  double aim = 0.0;   ///< view direction theta (rad, in (-pi, pi])
  double span = 0.0;  ///< width of the smallest arc holding all bearings (rad, in [0, 2 pi))
};

/// GroupAim of `targets` (non-empty) from p_WC. A single target gives its theta_aim, span 0.
GroupAim AimAtGroup(const Vector2& p_WC, const std::vector<Pose2>& targets);

/// Eq. (5) times the FOV term: prod_k E_total_k, multiplied by 0 when params.fov > 0 and the
/// group's span from p_WC exceeds params.fov. Ignores obstacles (see EvaluateInRegion).
double ECombined(const Vector2& p_WC, const std::vector<Pose2>& targets,
                 const EvaluationParams& params);

/// ECombined inside a region: 0 when a camera cannot stand at p_WC (outside the boundary, in an
/// obstacle or closer than params.clearance to one) or when an obstacle or wall blocks the line of
/// sight to any target.
double EvaluateInRegion(const Vector2& p_WC, const std::vector<Pose2>& targets,
                        const EvaluationParams& params, const Region& region);

}  // namespace vantage
