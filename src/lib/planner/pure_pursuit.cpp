#include "osmag_llm/planner/pure_pursuit.h"

#include <algorithm>
#include <cmath>

namespace osmag
{
namespace nav
{

double normalizeAngle(double a)
{
  a = std::fmod(a + M_PI, 2.0 * M_PI);
  if (a <= 0.0)
    a += 2.0 * M_PI;
  return a - M_PI;
}

void PurePursuit::clear()
{
  dense_.clear();
  remaining_.clear();
  closest_ = 0;
  at_position_ = false;
}

void PurePursuit::setPath(const std::vector<Vec2>& path, bool has_goal_yaw, double goal_yaw)
{
  clear();
  has_goal_yaw_ = has_goal_yaw;
  goal_yaw_ = goal_yaw;
  if (path.empty())
    return;
  const double sp = std::max(1e-3, params_.spacing);
  dense_.push_back(path.front());
  for (size_t i = 1; i < path.size(); ++i)
  {
    const Vec2 a = path[i - 1], b = path[i];
    const double len = distance(a, b);
    const int n = std::max(1, static_cast<int>(std::ceil(len / sp)));
    for (int k = 1; k <= n; ++k)
    {
      const double t = static_cast<double>(k) / n;
      dense_.push_back(Vec2(a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)));
    }
  }
  remaining_.assign(dense_.size(), 0.0);
  for (size_t i = dense_.size() - 1; i-- > 0;)
    remaining_[i] = remaining_[i + 1] + distance(dense_[i], dense_[i + 1]);
}

PursuitCommand PurePursuit::compute(const Pose2& pose)
{
  PursuitCommand cmd;
  if (dense_.empty())
  {
    cmd.done = true;
    return cmd;
  }
  const Vec2 p = pose.position();
  // closest point, searched forward from the last one within a window
  const double window = 2.0 * params_.lookahead + 1.0;
  size_t best = closest_;
  double best_d = distance(p, dense_[closest_]);
  for (size_t i = closest_ + 1; i < dense_.size(); ++i)
  {
    if (remaining_[closest_] - remaining_[i] > window)
      break;
    const double d = distance(p, dense_[i]);
    if (d < best_d)
    {
      best_d = d;
      best = i;
    }
  }
  closest_ = best;
  cmd.closest = closest_;
  const Vec2 goal = dense_.back();
  const double d_goal = distance(p, goal);
  cmd.distance_to_goal = remaining_[closest_] + best_d;
  if (at_position_ || (d_goal <= params_.xy_goal_tolerance && remaining_[closest_] <= params_.lookahead))
  {
    at_position_ = true;
    cmd.at_position = true;
    cmd.target = goal;
    if (!has_goal_yaw_)
    {
      cmd.done = true;
      return cmd;
    }
    const double err = normalizeAngle(goal_yaw_ - pose.yaw);
    if (std::abs(err) <= params_.yaw_goal_tolerance)
    {
      cmd.done = true;
      return cmd;
    }
    double w = params_.rot_gain * err;
    w = std::max(-params_.max_rot_vel, std::min(params_.max_rot_vel, w));
    if (std::abs(w) < params_.min_rot_vel)
      w = w < 0 ? -params_.min_rot_vel : params_.min_rot_vel;
    cmd.w = w;
    return cmd;
  }
  // lookahead point
  size_t t = closest_;
  while (t + 1 < dense_.size() && distance(p, dense_[t]) < params_.lookahead)
    ++t;
  const Vec2 target = dense_[t];
  cmd.target = target;
  const double dx = target.x - p.x, dy = target.y - p.y;
  const double c = std::cos(pose.yaw), s = std::sin(pose.yaw);
  const double lx = c * dx + s * dy, ly = -s * dx + c * dy;
  const double L = std::max(1e-6, std::hypot(lx, ly));
  const double alpha = std::atan2(ly, lx);
  if (std::abs(alpha) > params_.rotate_in_place_angle)
  {
    double w = params_.rot_gain * alpha;
    w = std::max(-params_.max_rot_vel, std::min(params_.max_rot_vel, w));
    if (std::abs(w) < params_.min_rot_vel)
      w = w < 0 ? -params_.min_rot_vel : params_.min_rot_vel;
    cmd.w = w;
    return cmd;
  }
  const double kappa = 2.0 * std::sin(alpha) / L;
  double v = params_.max_vel;
  if (params_.slow_down_distance > 0.0)
    v = std::max(params_.min_vel, std::min(v, params_.max_vel * cmd.distance_to_goal / params_.slow_down_distance));
  double w = v * kappa;
  if (std::abs(w) > params_.max_rot_vel)
  {
    v *= params_.max_rot_vel / std::abs(w);
    w = w < 0 ? -params_.max_rot_vel : params_.max_rot_vel;
  }
  cmd.v = v;
  cmd.w = w;
  return cmd;
}

}  // namespace nav
}  // namespace osmag
