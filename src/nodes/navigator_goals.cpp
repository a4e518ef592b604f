// osmag_navigator: poses and frames, ~make_plan, move_base_simple/goal, osmag/path_lengths, osmag/approach_pose,
// the move_base action (the ROS-free goal loop of goal_loop.h) and multi-level goals through ChangeLevel.
// See navigator.h.
#include "navigator.h"

#include <cmath>

namespace osmag_navigator
{

// ------------------------------------------------------------------------------------------ poses
bool Navigator::robotPose(nav::Pose2* out, std::string* err, double wait_s)
{
  const std::string target = gridFrame();
  if (wait_s > 0.0)  // a goal that arrives with the first transforms: as move_base, wait for them a moment
    tf_.canTransform(target, base_frame_, ros::Time(0), ros::Duration(wait_s));
  try
  {
    const geometry_msgs::TransformStamped t = tf_.lookupTransform(target, base_frame_, ros::Time(0));
    out->x = t.transform.translation.x;
    out->y = t.transform.translation.y;
    out->yaw = yawOf(t.transform.rotation);
    return true;
  }
  catch (const tf2::TransformException& e)
  {
    *err = "no transform " + target + " <- " + base_frame_ + ": " + e.what();
    return false;
  }
}

bool Navigator::toGrid(const geometry_msgs::PoseStamped& in, nav::Pose2* out, std::string* err)
{
  const std::string target = gridFrame();
  const geometry_msgs::Point& at = in.pose.position;
  if (!std::isfinite(at.x) || !std::isfinite(at.y) || !std::isfinite(at.z))
  {
    *err = "the pose's position is not finite (" + std::to_string(at.x) + ", " + std::to_string(at.y) + ", " +
           std::to_string(at.z) + ")";
    return false;
  }
  geometry_msgs::PoseStamped p = in;
  if (p.header.frame_id.empty())
    p.header.frame_id = target;
  try
  {
    geometry_msgs::PoseStamped q;
    p.header.stamp = ros::Time(0);
    tf_.transform(p, q, target, ros::Duration(tf_timeout_));
    out->x = q.pose.position.x;
    out->y = q.pose.position.y;
    out->yaw = yawOf(q.pose.orientation);
    return true;
  }
  catch (const tf2::TransformException& e)
  {
    *err = "cannot transform the goal from '" + p.header.frame_id + "' to '" + target + "': " + e.what();
    return false;
  }
}

nav_msgs::Path Navigator::toPath(const std::vector<nav::Vec2>& pts, double goal_yaw) const
{
  nav_msgs::Path path;
  path.header.frame_id = grid_frame_.empty() ? global_frame_ : grid_frame_;
  path.header.stamp = ros::Time::now();
  for (size_t i = 0; i < pts.size(); ++i)
  {
    geometry_msgs::PoseStamped ps;
    ps.header = path.header;
    ps.pose.position.x = pts[i].x;
    ps.pose.position.y = pts[i].y;
    double yaw = goal_yaw;
    if (i + 1 < pts.size())
      yaw = std::atan2(pts[i + 1].y - pts[i].y, pts[i + 1].x - pts[i].x);
    ps.pose.orientation = quatOf(yaw);
    path.poses.push_back(ps);
  }
  return path;
}

// ------------------------------------------------------------------------------------------ services
bool Navigator::onMakePlan(nav_msgs::GetPlan::Request& req, nav_msgs::GetPlan::Response& res)
{
  std::string err;
  nav::Pose2 s, g;
  const bool start_given = !req.start.header.frame_id.empty();
  if ((start_given ? !toGrid(req.start, &s, &err) : !robotPose(&s, &err)) || !toGrid(req.goal, &g, &err))
  {
    ROS_WARN("osmag_navigator: make_plan: %s", err.c_str());
    return true;
  }
  std::lock_guard<std::mutex> lock(mu_);
  if (!grid_ok_)
  {
    ROS_WARN("osmag_navigator: make_plan: no grid yet");
    return true;
  }
  nav::PlanOptions opt = popt_;
  opt.snap_radius = std::max(opt.snap_radius, static_cast<double>(req.tolerance));
  const nav::HierarchicalResult r = planner_.plan(s.position(), g.position(), opt, hopt_);
  if (!r.plan.ok())
  {
    ROS_WARN("osmag_navigator: make_plan: %s", r.plan.message.c_str());
    return true;
  }
  res.plan = toPath(r.plan.points, g.yaw);
  return true;
}

void Navigator::onSimpleGoal(const geometry_msgs::PoseStamped::ConstPtr& msg)
{
  move_base_msgs::MoveBaseActionGoal g;
  g.header.stamp = ros::Time::now();
  g.goal.target_pose = *msg;
  ROS_INFO("osmag_navigator: goal from %s (%.2f, %.2f) in '%s'", simple_goal_topic_.c_str(),
           msg->pose.position.x, msg->pose.position.y, msg->header.frame_id.c_str());
  goal_pub_.publish(g);
}

bool Navigator::onPathLengths(osmag_llm::PathLengths::Request& req, osmag_llm::PathLengths::Response& res)
{
  const ros::WallTime t0 = ros::WallTime::now();
  auto fail = [&](const std::string& why) {
    res.success = false;
    res.message = why;
    res.lengths.clear();
    res.elapsed_s = static_cast<float>((ros::WallTime::now() - t0).toSec());
    ROS_WARN("osmag_navigator: path_lengths: %s", why.c_str());
    return true;
  };
  // planning runs under the control loop's lock (~1-10 ms per goal): an unbounded request stalled the robot
  if (req.goals.size() > static_cast<size_t>(path_lengths_max_goals_))
    return fail(std::to_string(req.goals.size()) + " goals, more than ~path_lengths_max_goals (" +
                std::to_string(path_lengths_max_goals_) + "): ask in batches");
  if (!req.goal_levels.empty() && req.goal_levels.size() != req.goals.size())
    return fail("goal_levels has " + std::to_string(req.goal_levels.size()) + " entries for " +
                std::to_string(req.goals.size()) + " goals: give none or one per goal");
  std::string err;
  nav::Pose2 s;
  if (req.start.header.frame_id.empty() ? !robotPose(&s, &err) : !toGrid(req.start, &s, &err))
    return fail("start: " + err);
  std::vector<nav::Vec2> goals(req.goals.size());
  std::vector<bool> skip(req.goals.size(), false);
  std::vector<std::string> notes(req.goals.size());
  for (size_t i = 0; i < req.goals.size(); ++i)
  {
    nav::Pose2 g;
    if (!toGrid(req.goals[i], &g, &err))
    {
      skip[i] = true;
      notes[i] = err;
      continue;
    }
    goals[i] = g.position();
  }
  std::lock_guard<std::mutex> lock(mu_);
  if (!grid_ok_)
    return fail("no grid yet (" + map_topic_ + ")");
  const std::string start_level = req.start_level.empty() ? level_ : req.start_level;
  if (!level_.empty() && !nav::sameLevel(start_level, level_))
    return fail("start_level '" + start_level + "' is not the current level '" + level_ +
                "': paths are planned on the current level's grid");
  for (size_t i = 0; i < req.goals.size(); ++i)
  {
    const std::string gl = req.goal_levels.empty() || req.goal_levels[i].empty() ? start_level : req.goal_levels[i];
    if (!skip[i] && !level_.empty() && !nav::sameLevel(gl, level_))
    {
      skip[i] = true;
      notes[i] = "on level '" + gl + "', not the current level '" + level_ + "'";
    }
  }
  const nav::PathLengths r = nav::pathLengths(planner_, s.position(), goals, popt_, hopt_, &skip);
  res.success = true;
  res.lengths = r.lengths;
  size_t ok = 0;
  std::string why;
  for (size_t i = 0; i < r.lengths.size(); ++i)
  {
    if (r.lengths[i] >= 0.0)
    {
      ++ok;
      continue;
    }
    const std::string& n = notes[i].empty() ? r.notes[i] : notes[i];
    if (why.size() < 400)
      why += "; goal " + std::to_string(i) + ": " + n;
  }
  res.message = std::to_string(ok) + " of " + std::to_string(r.lengths.size()) + " goals reachable" + why;
  res.elapsed_s = static_cast<float>((ros::WallTime::now() - t0).toSec());
  return true;
}

bool Navigator::onApproachPose(osmag_llm::ApproachPose::Request& req, osmag_llm::ApproachPose::Response& res)
{
  res.same_level = true;
  nav::Pose2 robot;
  std::string err;
  const bool have_robot = req.from_robot && robotPose(&robot, &err);
  if (req.from_robot && !have_robot)
  {
    res.message = err;
    return true;
  }
  nav::Vec2 target_point;
  if (req.node_id.empty())
  {
    geometry_msgs::PoseStamped p;
    p.header = req.target.header;
    p.pose.position = req.target.point;
    p.pose.orientation.w = 1.0;
    nav::Pose2 t;
    if (!toGrid(p, &t, &err))
    {
      res.message = err;
      return true;
    }
    target_point = t.position();
  }
  std::lock_guard<std::mutex> lock(mu_);
  if (!grid_ok_)
  {
    res.message = "no grid yet";
    return true;
  }
  if (approach_dirty_)
  {
    approach_planner_.refresh();
    approach_dirty_ = false;
  }
  const nav::Vec2 rp = robot.position();
  nav::ApproachResult r;
  if (!req.node_id.empty())
  {
    const nav::SemanticTarget* t = graph_ ? graph_->findTarget(req.node_id) : nullptr;
    if (!t)
    {
      res.message = graph_ ? "no semantic node '" + req.node_id + "' in " + osmag_file_
                           : "no ~osmag_file: semantic nodes are unknown (give `target` instead)";
      return true;
    }
    res.level = t->level;
    if (!level_.empty() && !nav::sameLevel(t->level, level_))
    {
      res.same_level = false;
      res.message = "other level: node " + t->sid + " is on level " + t->level + ", the current level is " + level_;
      return true;
    }
    r = approach_planner_.approach(*t, approach_, have_robot ? &rp : nullptr);
  }
  else
  {
    res.level = level_;
    r = approach_planner_.approachPoint(target_point, -1, approach_, have_robot ? &rp : nullptr);
  }
  res.success = r.ok;
  res.message = r.message;
  if (!r.ok)
    return true;
  res.pose.header.frame_id = grid_frame_.empty() ? global_frame_ : grid_frame_;
  res.pose.header.stamp = ros::Time::now();
  res.pose.pose.position.x = r.position.x;
  res.pose.pose.position.y = r.position.y;
  res.pose.pose.orientation = quatOf(r.yaw);
  res.distance = r.distance;
  res.from_viewpoint = r.from_viewpoint;
  if (graph_ && r.area >= 0 && static_cast<size_t>(r.area) < graph_->areas.size())
  {
    res.area_id = graph_->areas[static_cast<size_t>(r.area)].id;
    res.area_name = graph_->areas[static_cast<size_t>(r.area)].name;
  }
  return true;
}

// ------------------------------------------------------------------------------------------ the action
void Navigator::stop()
{
  cmd_pub_.publish(geometry_msgs::Twist());
}

void Navigator::endGoal()
{
  stop();
  nav_msgs::Path empty;  // latched: rviz (and a late subscriber) draws no plan once the goal is over
  empty.header.stamp = ros::Time::now();
  {
    std::lock_guard<std::mutex> lock(mu_);
    loop_.clear();
    empty.header.frame_id = grid_frame_.empty() ? global_frame_ : grid_frame_;
  }
  plan_pub_.publish(empty);
}

void Navigator::abort(const std::string& why)
{
  endGoal();
  ROS_WARN("osmag_navigator: goal aborted: %s", why.c_str());
  as_->setAborted(move_base_msgs::MoveBaseResult(), why);
}

/// The goal in the grid frame, and its level connectors when its frame names another level ("osmag@2").
bool Navigator::acceptGoal(const geometry_msgs::PoseStamped& in, nav::Pose2* goal, std::string* err)
{
  std::string frame, level;
  if (!nav::splitGoalFrame(in.header.frame_id, &frame, &level, err))
    return false;
  geometry_msgs::PoseStamped p = in;
  p.header.frame_id = frame;
  if (!toGrid(p, goal, err))
    return false;
  nav::Pose2 robot;
  std::unique_lock<std::mutex> lock(mu_);
  const std::string here = level_;
  if (level.empty() || here.empty() || nav::sameLevel(level, here))
  {
    loop_.start(goal->position(), goal->yaw, level.empty() ? here : level, {});
    return true;
  }
  if (change_level_action_.empty())
    return fail(err, "the goal is on level " + level + ", the robot on level " + here +
                         " and ~change_level_action is empty (no level changes)");
  if (!graph_)
    return fail(err, "the goal is on level " + level + ": a level change needs the passage graph (~osmag_file)");
  lock.unlock();
  const bool have_pose = robotPose(&robot, err, tf_timeout_);
  lock.lock();
  if (!have_pose)
    return false;
  const nav::LevelHopPlan hp = nav::planLevelHops(*graph_, robot.position(), here, goal->position(), level, mopt_);
  if (!hp.ok)
    return fail(err, hp.message);
  loop_.start(goal->position(), goal->yaw, level, hp.hops);
  std::string via;
  for (const nav::LevelHop& h : hp.hops)
    via += " " + h.area_label + " (" + h.from_level + " -> " + h.to_level + ")";
  ROS_INFO("osmag_navigator: goal on level %s, the robot on level %s: via%s", level.c_str(), here.c_str(),
           via.c_str());
  return true;
}

bool Navigator::fail(std::string* err, const std::string& why)
{
  *err = why;
  return false;
}

/// Rides `hop` through the ChangeLevel action and waits until the current level and its grid are in.
bool Navigator::rideHop(const nav::LevelHop& hop, std::string* err)
{
  using Client = actionlib::SimpleActionClient<osmag_llm::ChangeLevelAction>;
  if (!level_client_)
    level_client_.reset(new Client(nh_, change_level_action_, true));
  if (!level_client_->waitForServer(ros::Duration(5.0)))
    return fail(err, "no ChangeLevel action server '" + change_level_action_ + "' (to ride " + hop.area_label +
                         " from level " + hop.from_level + " to " + hop.to_level + ")");
  const int seq0 = grid_seq_;
  osmag_llm::ChangeLevelGoal g;
  g.connector_area_id = hop.area_id;
  g.from_level = hop.from_level;
  g.to_level = hop.to_level;
  ROS_INFO("osmag_navigator: at %s: change_level from level %s to %s", hop.area_label.c_str(),
           hop.from_level.c_str(), hop.to_level.c_str());
  level_client_->sendGoal(g);
  const ros::WallTime t0 = ros::WallTime::now();
  while (ros::ok() && !level_client_->getState().isDone())
  {
    if (as_->isPreemptRequested() || (ros::WallTime::now() - t0).toSec() > level_change_timeout_)
    {
      level_client_->cancelGoal();
      return fail(err, as_->isPreemptRequested() ? "preempted during the level change"
                                                 : "change_level did not end within ~level_change_timeout");
    }
    ros::WallDuration(0.05).sleep();
  }
  const osmag_llm::ChangeLevelResultConstPtr r = level_client_->getResult();
  if (!r || level_client_->getState() != actionlib::SimpleClientGoalState::SUCCEEDED ||
      r->outcome != osmag_llm::ChangeLevelResult::SUCCESS)
    return fail(err, "change_level through " + hop.area_label + " failed (" +
                         level_client_->getState().toString() + ", outcome " +
                         std::to_string(r ? r->outcome : 99) + "): " + (r ? r->message : std::string("no result")));
  if (!fixed_level_.empty())
  {
    std::lock_guard<std::mutex> lock(mu_);
    level_ = hop.to_level;
    overlay_->clear();
    if (render_self_)
      renderLevelLocked(level_);
  }
  const ros::WallTime t1 = ros::WallTime::now();
  while (ros::ok())
  {
    {
      std::lock_guard<std::mutex> lock(mu_);
      if (nav::sameLevel(level_, hop.to_level) && grid_ok_ && (grid_seq_ != seq0 || render_self_))
        break;
    }
    if (as_->isPreemptRequested())
      return fail(err, "preempted while waiting for level " + hop.to_level);
    if ((ros::WallTime::now() - t1).toSec() > level_switch_timeout_)
      return fail(err, "rode " + hop.area_label + " to level " + hop.to_level + " but no grid of that level came (" +
                           level_topic_ + ", " + map_topic_ + ") within ~level_switch_timeout");
    ros::WallDuration(0.05).sleep();
  }
  ROS_INFO("osmag_navigator: on level %s after %.1f s", hop.to_level.c_str(), (ros::WallTime::now() - t0).toSec());
  return true;
}

void Navigator::execute(const move_base_msgs::MoveBaseGoalConstPtr& goal_msg)
{
  nav::Pose2 goal;
  std::string err;
  // wait for a grid (the map server may still be starting)
  const ros::WallTime wait_start = ros::WallTime::now();
  while (ros::ok() && !grid_ok_ && (ros::WallTime::now() - wait_start).toSec() < map_timeout_)
    ros::WallDuration(0.05).sleep();
  if (!grid_ok_)
    return abort("no grid: nothing received on " + (render_self_ ? std::string("~render_self") : map_topic_) +
                 " within ~map_timeout");
  if (!acceptGoal(goal_msg->target_pose, &goal, &err))
    return abort(err);
  ROS_INFO("osmag_navigator: new goal %s in '%s'", fmt("(%.2f, %.2f)", goal.x, goal.y).c_str(),
           gridFrame().c_str());
  ros::Rate rate(std::max(1.0, controller_frequency_));
  ros::Time tf_ok = ros::Time::now();
  const nav::GoalLoop::PlanFn plan = [this](const nav::Vec2& from, const nav::Vec2& to) {
    return planner_.plan(from, to, popt_, hopt_);
  };
  while (ros::ok())
  {
    if (as_->isPreemptRequested())
    {
      if (as_->isNewGoalAvailable())
      {
        const move_base_msgs::MoveBaseGoalConstPtr next = as_->acceptNewGoal();
        if (!acceptGoal(next->target_pose, &goal, &err))
          return abort(err);
        ROS_INFO("osmag_navigator: goal replaced by %s", fmt("(%.2f, %.2f)", goal.x, goal.y).c_str());
        continue;
      }
      endGoal();
      ROS_INFO("osmag_navigator: goal preempted");
      as_->setPreempted(move_base_msgs::MoveBaseResult(), "preempted");
      return;
    }
    nav::Pose2 robot;
    if (!robotPose(&robot, &err))
    {
      stop();
      if ((ros::Time::now() - tf_ok).toSec() > tf_timeout_)
        return abort(err);
      rate.sleep();
      continue;
    }
    tf_ok = ros::Time::now();
    nav::GoalTick t;
    nav::LevelHop hop;
    {
      std::lock_guard<std::mutex> lock(mu_);
      t = loop_.tick(robot, ros::Time::now().toSec(), plan, costs_.overlayCount());
      if (t.step == nav::GoalStep::kChangeLevel)
        hop = *loop_.goal().pendingHop();
      if (t.planned)
        plan_pub_.publish(toPath(t.plan.plan.points, loop_.goal().targetYaw(robot.yaw)));
    }
    if (t.planned)
    {
      if (t.freed_after >= 0.0)
        ROS_INFO("osmag_navigator: a path is free again after %.1f s", t.freed_after);
      ROS_DEBUG("osmag_navigator: plan %d: %.2f m, %zu cells, %.1f ms (%s)", loop_.plans(), t.plan.plan.length,
                t.plan.expanded_total, t.plan.total_ms, t.plan.mode.c_str());
    }
    if (t.blocked_started)
      ROS_WARN("osmag_navigator: no path (%s); waiting up to %.1f s for the obstacles to clear", t.message.c_str(),
               loop_.params().blocked_timeout);
    switch (t.step)
    {
      case nav::GoalStep::kAbort:
        return abort(t.message);
      case nav::GoalStep::kWait:
        stop();
        break;
      case nav::GoalStep::kChangeLevel:
        stop();
        if (!rideHop(hop, &err))
        {
          if (as_->isPreemptRequested())
            continue;  // handled at the top of the loop (a new goal or a cancel)
          return abort(err);
        }
        {
          std::lock_guard<std::mutex> lock(mu_);
          loop_.hopDone();
        }
        continue;
      case nav::GoalStep::kDone:
        endGoal();
        ROS_INFO("osmag_navigator: goal reached");
        as_->setSucceeded(move_base_msgs::MoveBaseResult(), "goal reached");
        return;
      case nav::GoalStep::kDrive:
      {
        geometry_msgs::Twist tw;
        tw.linear.x = t.cmd.v;
        tw.angular.z = t.cmd.w;
        cmd_pub_.publish(tw);
        move_base_msgs::MoveBaseFeedback fb;
        fb.base_position.header.frame_id = gridFrame();
        fb.base_position.header.stamp = ros::Time::now();
        fb.base_position.pose.position.x = robot.x;
        fb.base_position.pose.position.y = robot.y;
        fb.base_position.pose.orientation = quatOf(robot.yaw);
        as_->publishFeedback(fb);
        break;
      }
    }
    rate.sleep();
  }
  stop();
}

}  // namespace osmag_navigator
