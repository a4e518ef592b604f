// osmag_plan: the C++ binary behind `osmag plan` -- plan a path between two areas (or semantic nodes) of an osmAG
// map on the rendered grid, full A* or hierarchical, and print its length, the cells expanded and the time taken.
//
//   osmag plan MAP --level L --from AREA --to AREA [--hierarchical] [--png OUT] [options]
//   osmag plan MAP --batch [options]      one JSON request per stdin line, one JSON answer per stdout line
//
// AREA: an area's name, way id or stable id (r...), a semantic node's stable id (o... / v...: the goal is then its
// approach pose), or "x,y" in metres (osmag frame). See --help and docs/navigation.md.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "osmag_llm/map/errors.h"
#include "osmag_llm/map/loader.h"
#include "osmag_llm/map/model.h"
#include "osmag_llm/planner/approach_pose.h"
#include "osmag_llm/planner/map_adapter.h"
#include "osmag_llm/planner/multi_level_planner.h"
#include "plan_batch_dijkstra.h"
#include "plan_batch_json.h"
#include "tool_flags.h"
#include "tool_outputs.h"

using namespace osmag::nav;
using Clock = std::chrono::steady_clock;

namespace
{
const char* kUsage =
    "usage: osmag plan MAP --level L --from AREA --to AREA [--hierarchical] [--png OUT] [options]\n"
    "       osmag plan MAP --batch [options]\n"
    "\n"
    "Plans a path on the occupancy grid rendered from an osmAG map and prints its length (m), the cells expanded and\n"
    "the milliseconds taken. AREA is an area name, way id or stable id (r...), a semantic node's stable id\n"
    "(o.../v...: the robot goes to its approach pose), or x,y in metres. --to on another level plans through\n"
    "stairs / elevators (legs per level) unless --no-level-change.\n"
    "\n"
    "options:\n"
    "  --level L             level of --from (default: the map's first level)\n"
    "  --hierarchical        coarse route over the passage graph, then A* restricted to its areas (else full A*)\n"
    "  --png OUT             write the grid with the path (and the route's areas) as a PNG, north up\n"
    "  --resolution R        grid resolution, m (default 0.05)\n"
    "  --robot-radius M      inscribed robot radius, m (default 0.30)\n"
    "  --margin M            inflation margin beyond the radius, m (default 0.25)\n"
    "  --cost-scale S        extra step factor next to obstacles (default 3)\n"
    "  --unknown P           unknown cells: lethal | free | penalty (default lethal)\n"
    "  --shortcut            line-of-sight shortcutting of the path\n"
    "  --weight W            heuristic weight of the restricted search (default 1.03)\n"
    "  --no-level-change     the robot cannot change level: a goal on another level fails\n"
    "  --approach NODE       only print the approach pose of semantic node NODE (stable id)\n"
    "  --batch               read one JSON request per stdin line: {\"level\": L, \"from\": [x, y],\n"
    "                        \"to\": [[x, y], ...], \"path\": false}; answer one line {\"lengths\": [m, ...],\n"
    "                        \"status\": [...], \"ms\": t} (-1 = no path; \"path\": the first goal's points when\n"
    "                        asked); a bad line answers {\"error\": ...}; grids are set up once per level, on\n"
    "                        this level only (no level change); set-up messages go to stderr\n"
    "  -q, --quiet           only the result line\n";

const size_t kDijkstraGoals = 4;  // --batch: requests with this many goals (and no path) use one Dijkstra

double msSince(Clock::time_point t0)
{
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

struct Options
{
  std::string map, level, from, to, png, approach;
  bool hierarchical = false, shortcut = false, can_change_level = true, quiet = false, batch = false;
  double resolution = 0.05, radius = 0.30, margin = 0.25, cost_scale = 3.0, weight = 1.03;
  std::string unknown = "lethal";
};

[[noreturn]] void usageError(const std::string& msg)
{
  std::fprintf(stderr, "osmag plan: %s (see osmag plan --help)\n", msg.c_str());
  std::exit(2);
}

double toDouble(const std::string& opt, const std::string& v)
{
  double d = 0.0;
  if (!osmag::tools::finiteNumber(v, &d))
    usageError(opt + " needs a number, not '" + v + "'");
  return d;
}

/// lo < v (lo <= v when lo_inclusive) and v <= hi, else a one-line usage error naming the flag.
void checkRange(const char* flag, double v, double lo, double hi, bool lo_inclusive)
{
  const std::string problem = osmag::tools::rangeProblem(flag, v, lo, hi, lo_inclusive);
  if (!problem.empty())
    usageError(problem);
}

Options parse(int argc, char** argv)
{
  Options o;
  std::vector<std::string> positional;
  for (int i = 1; i < argc; ++i)
  {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc)
        usageError(a + " needs a value");
      return argv[++i];
    };
    if (a == "-h" || a == "--help")
    {
      std::printf("%s", kUsage);
      std::exit(0);
    }
    else if (a == "--level")
      o.level = value();
    else if (a == "--from")
      o.from = value();
    else if (a == "--to")
      o.to = value();
    else if (a == "--png")
      o.png = value();
    else if (a == "--approach")
      o.approach = value();
    else if (a == "--hierarchical")
      o.hierarchical = true;
    else if (a == "--batch")
      o.batch = true;
    else if (a == "--shortcut")
      o.shortcut = true;
    else if (a == "--no-level-change")
      o.can_change_level = false;
    else if (a == "-q" || a == "--quiet")
      o.quiet = true;
    else if (a == "--resolution")
      o.resolution = toDouble(a, value());
    else if (a == "--robot-radius")
      o.radius = toDouble(a, value());
    else if (a == "--margin")
      o.margin = toDouble(a, value());
    else if (a == "--cost-scale")
      o.cost_scale = toDouble(a, value());
    else if (a == "--weight")
      o.weight = toDouble(a, value());
    else if (a == "--unknown")
      o.unknown = value();
    else if (!a.empty() && a[0] == '-')
      usageError("unknown option " + a);
    else
      positional.push_back(a);
  }
  if (positional.size() != 1)
    usageError(positional.empty() ? "no MAP given" : "one MAP only");
  o.map = positional[0];
  if (o.batch && (!o.from.empty() || !o.to.empty() || !o.png.empty() || !o.approach.empty()))
    usageError("--batch takes its requests from stdin: no --from, --to, --png or --approach");
  if (!o.batch && o.approach.empty() && (o.from.empty() || o.to.empty()))
    usageError("--from and --to are required (or --approach NODE, or --batch)");
  // numeric flags: finite (toDouble) and in a sane range, else one line (a radius of 1e9 would exhaust memory)
  checkRange("--resolution", o.resolution, 0.005, 1.0, false);
  checkRange("--robot-radius", o.radius, 0.0, 3.0, true);
  checkRange("--margin", o.margin, 0.0, 5.0, true);
  checkRange("--cost-scale", o.cost_scale, 0.0, 1000.0, true);
  checkRange("--weight", o.weight, 1.0, 10.0, true);
  if (o.radius + o.margin > 5.0)
    usageError("--robot-radius + --margin must be <= 5 m");
  const std::string png_problem =  // before the plan: never the map, and a name the PNG writer takes
      o.png.empty() ? "" : osmag::tools::outputProblem({ { "--png", o.png } }, { { "map", o.map } }, ".png");
  if (!png_problem.empty())
    usageError(png_problem);
  return o;
}

/// One level's grid and planners, rendered on demand.
struct LevelState
{
  NavGrid grid;
  CostGrid cost;
  HierarchicalPlanner planner;
  double render_ms = 0.0, cost_ms = 0.0;
};

class Session
{
public:
  Session(const osmag::Map& map, const RouteGraph& graph, const Options& o) : map_(map), graph_(graph), o_(o) {}

  LevelState* level(const std::string& lv)
  {
    for (auto& kv : levels_)
      if (sameLevel(kv.first, lv))
        return kv.second.get();
    std::unique_ptr<LevelState> L(new LevelState);
    auto t0 = Clock::now();
    L->grid = renderLevel(map_, lv, o_.resolution);
    L->render_ms = msSince(t0);
    CostParams cp;
    cp.robot_radius = o_.radius;
    cp.inflation_margin = o_.margin;
    cp.cost_scale = o_.cost_scale;
    if (!parseUnknownPolicy(o_.unknown, &cp.unknown))
      usageError("--unknown must be lethal, free or penalty");
    t0 = Clock::now();
    L->cost.reset(L->grid, cp);
    L->cost_ms = msSince(t0);
    L->planner.setLevel(&graph_, lv, &L->cost, o_.hierarchical ? DoorMetric::kGrid : DoorMetric::kStraight);
    if (!o_.quiet)
      std::fprintf(o_.batch ? stderr : stdout,
                   "level %s: grid %dx%d @ %.2f m, render %.1f ms, costs %.1f ms, planner set-up %.1f ms\n",
                   lv.c_str(), L->grid.geometry.width, L->grid.geometry.height, o_.resolution, L->render_ms,
                   L->cost_ms, L->planner.setupMs());
    LevelState* raw = L.get();
    levels_.push_back(std::make_pair(lv, std::move(L)));
    return raw;
  }

private:
  const osmag::Map& map_;
  const RouteGraph& graph_;
  const Options& o_;
  std::vector<std::pair<std::string, std::unique_ptr<LevelState>>> levels_;
};

struct Place
{
  Vec2 point;
  std::string level;
  std::string label;
  int area = -1;
};

std::string areaList(const RouteGraph& g, const std::string& level)
{
  std::string s;
  int n = 0;
  for (const RouteArea& a : g.areas)
    if (onLevel(a.levels, level) && !a.name.empty())
    {
      if (n++ == 12)
      {
        s += ", ...";
        break;
      }
      s += (s.empty() ? "" : ", ") + a.name;
    }
  return s;
}

/// Resolves --from / --to. `level` is the level to prefer ("" = any); sets *error on failure.
bool resolve(const std::string& key, const std::string& level, const RouteGraph& g, Session& session,
             const ApproachParams& ap, Place* out, std::string* error)
{
  // x,y
  const size_t comma = key.find(',');
  if (comma != std::string::npos)
  {
    char* e1 = nullptr;
    char* e2 = nullptr;
    const std::string xs = key.substr(0, comma), ys = key.substr(comma + 1);
    const double x = std::strtod(xs.c_str(), &e1), y = std::strtod(ys.c_str(), &e2);
    if (e1 != xs.c_str() && *e1 == '\0' && e2 != ys.c_str() && *e2 == '\0')
    {
      out->point = Vec2(x, y);
      out->level = level;
      out->area = g.areaAt(out->point, level);
      out->label = "(" + xs + ", " + ys + ")";
      return true;
    }
  }
  // a semantic node: its approach pose
  if (const SemanticTarget* t = g.findTarget(key))
  {
    LevelState* L = session.level(t->level);
    ApproachPlanner planner(&L->cost, &L->planner.labels(), &g);
    const ApproachResult r = planner.approach(*t, ap);
    if (!r.ok)
    {
      *error = "no approach pose for " + key + " ('" + t->label + "'): " + r.message;
      return false;
    }
    out->point = r.position;
    out->level = t->level;
    out->area = r.area;
    char buf[160];
    std::snprintf(buf, sizeof(buf), "approach pose of %s '%s' (%.2f m away)", key.c_str(), t->label.c_str(),
                  r.distance);
    out->label = buf;
    return true;
  }
  std::vector<int> hits = g.findAreas(key, level);
  if (hits.empty())
    hits = g.findAreas(key);
  if (hits.empty())
  {
    *error = "no area or semantic node '" + key + "'" +
             (level.empty() ? std::string() : " (areas on level " + level + ": " + areaList(g, level) + ")");
    return false;
  }
  const RouteArea& A = g.areas[static_cast<size_t>(hits[0])];
  out->level = (!level.empty() && onLevel(A.levels, level)) ? level : A.levels.front();
  out->area = hits[0];
  LevelState* L = session.level(out->level);
  if (!L->planner.pointInArea(hits[0], &out->point))
  {
    *error = "area " + A.label() + " has no free cell on level " + out->level + " (too narrow for the robot?)";
    return false;
  }
  out->label = A.label();
  if (hits.size() > 1)
    out->label += " (first of " + std::to_string(hits.size()) + " matches)";
  return true;
}

void writePng(const std::string& path, const LevelState& L, const std::vector<Vec2>& pts,
              const std::vector<int>& corridor, const RouteGraph& g)
{
  const GridGeometry& geo = L.grid.geometry;
  cv::Mat img(geo.height, geo.width, CV_8UC3);
  std::vector<uint8_t> in_corridor(g.areas.size(), 0);
  for (int a : corridor)
    in_corridor[static_cast<size_t>(a)] = 1;
  for (int y = 0; y < geo.height; ++y)
    for (int x = 0; x < geo.width; ++x)
    {
      const int i = geo.index(x, y);
      const int8_t v = L.grid.data[static_cast<size_t>(i)];
      cv::Vec3b c;
      if (v < 0)
        c = cv::Vec3b(205, 205, 205);
      else if (v >= 65)
        c = cv::Vec3b(0, 0, 0);
      else if (L.cost.blocked(i))
        c = cv::Vec3b(200, 200, 240);  // inflated
      else
        c = cv::Vec3b(255, 255, 255);
      const int32_t lab = L.planner.labels().labels().empty() ? -1 : L.planner.labels().at(i);
      if (lab >= 0 && in_corridor[static_cast<size_t>(lab)] && v >= 0 && v < 65)
        c = cv::Vec3b(static_cast<uint8_t>(c[0] * 0.85), c[1], static_cast<uint8_t>(c[2] * 0.85));
      img.at<cv::Vec3b>(geo.height - 1 - y, x) = c;
    }
  auto px = [&](const Vec2& p) {
    return cv::Point(static_cast<int>((p.x - geo.origin_x) / geo.resolution),
                     geo.height - 1 - static_cast<int>((p.y - geo.origin_y) / geo.resolution));
  };
  const int th = std::max(1, static_cast<int>(std::round(0.05 / geo.resolution)));
  for (size_t i = 1; i < pts.size(); ++i)
    cv::line(img, px(pts[i - 1]), px(pts[i]), cv::Scalar(200, 40, 0), th);
  if (!pts.empty())
  {
    cv::circle(img, px(pts.front()), 4 * th, cv::Scalar(0, 160, 0), -1);
    cv::circle(img, px(pts.back()), 4 * th, cv::Scalar(0, 0, 220), -1);
  }
  if (!cv::imwrite(path, img))
    throw std::runtime_error("cannot write " + path);
}

int approachOnly(const Options& o, const RouteGraph& g, Session& session, const ApproachParams& ap)
{
  const SemanticTarget* t = g.findTarget(o.approach);
  if (!t)
  {
    std::fprintf(stderr, "osmag plan: no semantic node '%s'\n", o.approach.c_str());
    return 1;
  }
  LevelState* L = session.level(t->level);
  ApproachPlanner planner(&L->cost, &L->planner.labels(), &g);
  const auto t0 = Clock::now();
  const ApproachResult r = planner.approach(*t, ap);
  const double ms = msSince(t0);
  if (!r.ok)
  {
    std::fprintf(stderr, "osmag plan: %s ('%s'): %s\n", t->sid.c_str(), t->label.c_str(), r.message.c_str());
    return 1;
  }
  const std::string area = r.area >= 0 ? g.areas[static_cast<size_t>(r.area)].label() : "-";
  std::printf("approach pose of %s (%s '%s', level %s): x %.2f y %.2f yaw %.3f rad, %.2f m from it, area %s%s, "
              "%.1f ms%s%s\n",
              t->sid.c_str(), t->kind.c_str(), t->label.c_str(), t->level.c_str(), r.position.x, r.position.y, r.yaw,
              r.distance, area.c_str(), r.from_viewpoint ? ", viewpoint pose" : "", ms,
              r.message.empty() ? "" : "; ", r.message.c_str());
  return 0;
}
/// One answer line for one request line (throws std::runtime_error for a bad request).
std::string answerRequest(const std::string& line, Session& session, const std::vector<std::string>& levels,
                          MultiLevelPlanner& ml, const PlanOptions& opt, const HierarchicalOptions& hopt,
                          const MultiLevelOptions& mopt)
{
  const plan_batch::Request req = plan_batch::parseRequest(line);
  std::string level;
  for (const std::string& l : levels)
    if (sameLevel(l, req.level))
      level = l;
  if (level.empty())
    throw std::runtime_error("field 'level': no level '" + req.level + "' in the map");
  const Vec2 from(req.from_x, req.from_y);
  std::vector<Vec2> goals;
  for (const auto& g : req.goals)
    goals.push_back(Vec2(g.first, g.second));
  const bool want_path = req.want_path;
  session.level(level);  // set-up (once per level) before the clock starts
  const auto t0 = Clock::now();
  std::string lengths, status, path;
  char buf[64];
  const bool one_search = !want_path && goals.size() >= kDijkstraGoals;  // one Dijkstra for many goals
  if (one_search)
  {
    std::vector<std::string> st;
    const std::vector<double> d = plan_batch::dijkstraLengths(session.level(level)->cost, from, goals, 0.5, &st);
    for (size_t i = 0; i < goals.size(); ++i)
    {
      std::snprintf(buf, sizeof(buf), "%.3f", d[i]);
      lengths += (i ? ", " : "") + std::string(buf);
      status += (i ? ", " : "") + plan_batch::quote(st[i]);
    }
  }
  for (size_t i = 0; !one_search && i < goals.size(); ++i)
  {
    const MultiLevelResult r = ml.plan(from, level, goals[i], level, opt, hopt, mopt);
    std::snprintf(buf, sizeof(buf), "%.3f", r.ok() ? r.length : -1.0);
    lengths += (i ? ", " : "") + std::string(buf);
    status += (i ? ", " : "") + plan_batch::quote(r.ok() ? "OK" : planStatusName(r.status));
    if (i == 0 && want_path && r.ok())
    {
      std::vector<Vec2> pts;  // the path thinned to points >= 0.25 m apart (and its end)
      for (const LevelLeg& leg : r.legs)
        for (const Vec2& p : leg.result.plan.points)
          if (pts.empty() || std::hypot(p.x - pts.back().x, p.y - pts.back().y) >= 0.25)
            pts.push_back(p);
      if (!r.legs.empty() && !r.legs.back().result.plan.points.empty())
        pts.push_back(r.legs.back().result.plan.points.back());
      for (const Vec2& p : pts)
      {
        std::snprintf(buf, sizeof(buf), "[%.3f, %.3f]", p.x, p.y);
        path += (path.empty() ? "" : ", ") + std::string(buf);
      }
    }
  }
  std::snprintf(buf, sizeof(buf), "%.2f", msSince(t0));
  std::string out = "{\"lengths\": [" + lengths + "], \"status\": [" + status + "], \"ms\": " + buf;
  if (want_path)
    out += ", \"path\": [" + path + "]";
  return out + "}";
}

int batchMode(const Options& o, const RouteGraph& graph, Session& session, const std::vector<std::string>& levels)
{
  PlanOptions opt;
  opt.shortcut = o.shortcut;
  HierarchicalOptions hopt;
  hopt.enabled = o.hierarchical;
  hopt.heuristic_weight = o.weight;
  MultiLevelOptions mopt;
  mopt.can_change_level = false;
  MultiLevelPlanner ml(&graph, [&](const std::string& l) { return &session.level(l)->planner; });
  std::string line;
  while (std::getline(std::cin, line))
  {
    if (line.find_first_not_of(" \t\r") == std::string::npos)
      continue;
    std::string out;
    try
    {
      out = answerRequest(line, session, levels, ml, opt, hopt, mopt);
    }
    catch (const std::exception& e)
    {
      out = "{\"error\": " + plan_batch::quote(e.what()) + "}";
    }
    std::fputs(out.c_str(), stdout);
    std::fputc('\n', stdout);
    std::fflush(stdout);
  }
  return 0;
}
}  // namespace

int main(int argc, char** argv)
{
  const Options o = parse(argc, argv);
  if (!haveRasterizer())
  {
    std::fprintf(stderr, "osmag plan: this build has no rasterizer (osmag_rasterizer): cannot render the map\n");
    return 2;
  }
  osmag::Map map;
  const auto t0 = Clock::now();
  try
  {
    map = osmag::loadMap(o.map);
  }
  catch (const osmag::MapError& e)
  {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
  catch (const std::exception& e)
  {
    std::fprintf(stderr, "osmag plan: %s: %s\n", o.map.c_str(), e.what());
    return 1;
  }
  const double parse_ms = msSince(t0);
  const RouteGraph graph = routeGraphFromMap(map);
  if (!o.quiet)
    std::fprintf(o.batch ? stderr : stdout, "map: %s (%zu areas, %zu doors, %zu semantic nodes), parse %.1f ms\n",
                 o.map.c_str(), graph.areas.size(), graph.doors.size(), graph.targets.size(), parse_ms);
  const std::vector<std::string> levels = map.levels();
  if (levels.empty())
  {
    std::fprintf(stderr, "osmag plan: %s has no levels (no areas)\n", o.map.c_str());
    return 1;
  }
  std::string level = o.level.empty() ? levels.front() : o.level;
  bool known = false;
  for (const std::string& l : levels)
    known |= sameLevel(l, level);
  if (!known)
  {
    std::string all;
    for (const std::string& l : levels)
      all += (all.empty() ? "" : ", ") + l;
    std::fprintf(stderr, "osmag plan: no level '%s' in %s (levels: %s)\n", level.c_str(), o.map.c_str(), all.c_str());
    return 1;
  }
  Session session(map, graph, o);
  ApproachParams ap;
  try
  {
    if (!o.approach.empty())
      return approachOnly(o, graph, session, ap);
    if (o.batch)
      return batchMode(o, graph, session, levels);
    Place from, to;
    std::string err;
    if (!resolve(o.from, level, graph, session, ap, &from, &err) ||
        !resolve(o.to, level, graph, session, ap, &to, &err))
    {
      std::fprintf(stderr, "osmag plan: %s\n", err.c_str());
      return 1;
    }
    if (!o.quiet)
      std::printf("from: %s (%.2f, %.2f) level %s\nto:   %s (%.2f, %.2f) level %s\n", from.label.c_str(),
                  from.point.x, from.point.y, from.level.c_str(), to.label.c_str(), to.point.x, to.point.y,
                  to.level.c_str());
    PlanOptions opt;
    opt.shortcut = o.shortcut;
    HierarchicalOptions hopt;
    hopt.enabled = o.hierarchical;
    hopt.heuristic_weight = o.weight;
    MultiLevelOptions mopt;
    mopt.can_change_level = o.can_change_level;
    MultiLevelPlanner ml(&graph, [&](const std::string& l) { return &session.level(l)->planner; });
    const MultiLevelResult r = ml.plan(from.point, from.level, to.point, to.level, opt, hopt, mopt);
    if (!r.ok())
    {
      std::fprintf(stderr, "osmag plan: %s (%s)\n", r.message.c_str(), planStatusName(r.status));
      return 1;
    }
    size_t expanded = 0;
    double ms = 0.0;
    for (size_t i = 0; i < r.legs.size(); ++i)
    {
      const LevelLeg& leg = r.legs[i];
      const HierarchicalResult& h = leg.result;
      expanded += h.expanded_total;
      ms += h.total_ms;
      if (o.quiet)
        continue;
      std::string route;
      for (size_t k = 0; k < h.route.areas.size(); ++k)
        route += (k ? " -> " : "") + graph.areas[static_cast<size_t>(h.route.areas[k])].name;
      std::printf("leg %zu, level %s: %.2f m, %zu cells expanded, %.2f ms (%s%s%s)%s%s\n", i + 1, leg.level.c_str(),
                  h.plan.length, h.expanded_total, h.total_ms, h.mode.c_str(), h.note.empty() ? "" : ": ",
                  h.note.c_str(), route.empty() ? "" : "\n  route: ", route.c_str());
      if (leg.via_area >= 0)
        std::printf("  change level in %s: %s -> %s\n", graph.areas[static_cast<size_t>(leg.via_area)].label().c_str(),
                    leg.level.c_str(), leg.next_level.c_str());
    }
    std::printf("path: %.2f m, %zu cells expanded, %.2f ms (%s%s)\n", r.length, expanded, ms,
                o.hierarchical ? "hierarchical" : "full A*", r.legs.size() > 1 ? ", multi-level" : "");
    if (!o.png.empty())
    {
      const LevelLeg& leg = r.legs.front();
      writePng(o.png, *session.level(leg.level), leg.result.plan.points, leg.result.route.corridor, graph);
      if (!o.quiet)
        std::printf("wrote %s (level %s)\n", o.png.c_str(), leg.level.c_str());
    }
  }
  catch (const std::exception& e)
  {
    std::fprintf(stderr, "osmag plan: %s\n", e.what());
    return 1;
  }
  return 0;
}
