// A pure-pursuit path follower for a differential-drive base (ROS-free).
//
// The path is resampled every `spacing` metres. Each step: the closest path point is searched forward from the last
// one (progress never goes back), the lookahead point is the first point at least `lookahead` ahead of the robot;
// when the heading error to it exceeds rotate_in_place_angle the robot turns on the spot, else it drives the arc
// through it (curvature 2 sin(alpha) / L) at max_vel, slowed linearly within slow_down_distance of the goal and so
// that |w| <= max_rot_vel. Within xy_goal_tolerance of the last point it stops and turns to the goal heading
// (when given) until within yaw_goal_tolerance: done.
#ifndef OSMAG_LLM_PLANNER_PURE_PURSUIT_H
#define OSMAG_LLM_PLANNER_PURE_PURSUIT_H

#include <vector>

#include "osmag_llm/planner/nav_grid.h"

namespace osmag
{
namespace nav
{

struct Pose2
{
  double x = 0.0, y = 0.0, yaw = 0.0;
  Pose2() = default;
  Pose2(double x_, double y_, double yaw_) : x(x_), y(y_), yaw(yaw_) {}
  Vec2 position() const { return Vec2(x, y); }
};

/// Wraps to (-pi, pi].
double normalizeAngle(double a);

struct PursuitParams
{
  double lookahead = 0.6;              ///< m
  double max_vel = 0.5;                ///< m/s
  double min_vel = 0.05;               ///< m/s, floor of the slow-down near the goal
  double max_rot_vel = 1.0;            ///< rad/s
  double min_rot_vel = 0.15;           ///< rad/s, floor of in-place turns
  double rot_gain = 1.5;               ///< in-place turn: w = rot_gain * error (clamped)
  double rotate_in_place_angle = 0.8;  ///< rad
  double slow_down_distance = 0.8;     ///< m
  double xy_goal_tolerance = 0.15;     ///< m
  double yaw_goal_tolerance = 0.2;     ///< rad
  double spacing = 0.05;               ///< m, path resampling
};

struct PursuitCommand
{
  double v = 0.0;          ///< m/s forward
  double w = 0.0;          ///< rad/s CCW
  bool at_position = false;
  bool done = false;
  size_t closest = 0;      ///< index into densePath()
  Vec2 target;             ///< the lookahead point
  double distance_to_goal = 0.0;  ///< m along the path from the closest point
};

class PurePursuit
{
public:
  explicit PurePursuit(const PursuitParams& params = PursuitParams()) : params_(params) {}
  void setParams(const PursuitParams& params) { params_ = params; }
  const PursuitParams& params() const { return params_; }

  /// A new path (progress restarts at its beginning). `goal_yaw` is used when has_goal_yaw.
  void setPath(const std::vector<Vec2>& path, bool has_goal_yaw = false, double goal_yaw = 0.0);
  bool hasPath() const { return !dense_.empty(); }
  void clear();
  const std::vector<Vec2>& densePath() const { return dense_; }
  size_t progress() const { return closest_; }

  PursuitCommand compute(const Pose2& pose);

private:
  PursuitParams params_;
  std::vector<Vec2> dense_;
  std::vector<double> remaining_;  ///< path length from each dense point to the end
  size_t closest_ = 0;
  bool has_goal_yaw_ = false;
  double goal_yaw_ = 0.0;
  bool at_position_ = false;       ///< latched: once within tolerance, only the final turn remains
};

}  // namespace nav
}  // namespace osmag

#endif  // OSMAG_LLM_PLANNER_PURE_PURSUIT_H
