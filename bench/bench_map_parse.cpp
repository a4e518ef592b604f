// Micro-benchmark of the C++ map model: parse + build (osmag::loadMap) per file, median of N runs, and the peak
// resident memory of a fresh process that loads the file (getrusage ru_maxrss).
//   osmag_bench_map_parse [--repeat N] FILE...        one fresh child process per file, a table on stdout
//   osmag_bench_map_parse --child N FILE              (internal) measure one file, one line of numbers
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "osmag_llm/osmag_map.h"

namespace
{

long maxRssKb()
{
  struct rusage ru;
  getrusage(RUSAGE_SELF, &ru);
  return ru.ru_maxrss;  // kB on Linux
}

int child(int repeat, const char* file)
{
  const long rss0 = maxRssKb();
  std::vector<double> ms;
  size_t areas = 0, passages = 0, nodes = 0;
  try
  {
    for (int i = 0; i < repeat; ++i)
    {
      const auto t0 = std::chrono::steady_clock::now();
      const osmag::Map m = osmag::loadMap(file);
      const auto t1 = std::chrono::steady_clock::now();
      ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
      areas = m.areas().size();
      passages = m.passages().size();
      nodes = m.nodes().size();
    }
  }
  catch (const osmag::MapError& e)
  {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
  const long rss1 = maxRssKb();
  std::sort(ms.begin(), ms.end());
  const double median = ms.size() % 2 ? ms[ms.size() / 2] : 0.5 * (ms[ms.size() / 2 - 1] + ms[ms.size() / 2]);
  std::printf("%zu %zu %zu %.3f %.3f %.3f %ld %ld\n", nodes, areas, passages, median, ms.front(), ms.back(), rss1,
              rss0);
  return 0;
}

}  // namespace

int main(int argc, char** argv)
{
  if (argc == 4 && std::strcmp(argv[1], "--child") == 0)
    return child(std::max(1, std::atoi(argv[2])), argv[3]);
  int repeat = 21;
  std::vector<std::string> files;
  for (int i = 1; i < argc; ++i)
  {
    if (std::strcmp(argv[i], "--repeat") == 0 && i + 1 < argc)
      repeat = std::max(1, std::atoi(argv[++i]));
    else if (std::strcmp(argv[i], "-h") == 0 || std::strcmp(argv[i], "--help") == 0)
    {
      std::printf("usage: osmag_bench_map_parse [--repeat N] FILE...\n"
                  "osmag::loadMap (read + parse + build the model) per file: median/min/max ms of N runs (default "
                  "21) and the peak RSS of a fresh process per file.\n");
      return 0;
    }
    else
      files.push_back(argv[i]);
  }
  if (files.empty())
  {
    std::fprintf(stderr, "usage: osmag_bench_map_parse [--repeat N] FILE...\n");
    return 2;
  }
  std::printf("%-34s %8s %6s %6s %8s %9s %8s %8s %11s %12s\n", "map", "size_kB", "nodes", "areas", "passages",
              "median_ms", "min_ms", "max_ms", "maxrss_kB", "(before, kB)");
  int rc = 0;
  for (const std::string& f : files)
  {
    int fds[2];
    if (pipe(fds) != 0)
      return 1;
    const pid_t pid = fork();
    if (pid == 0)
    {
      dup2(fds[1], 1);
      close(fds[0]);
      close(fds[1]);
      const std::string n = std::to_string(repeat);
      execl("/proc/self/exe", argv[0], "--child", n.c_str(), f.c_str(), static_cast<char*>(nullptr));
      _exit(127);
    }
    close(fds[1]);
    std::string out;
    char buf[512];
    ssize_t n;
    while ((n = read(fds[0], buf, sizeof(buf))) > 0)
      out.append(buf, static_cast<size_t>(n));
    close(fds[0]);
    int status = 0;
    waitpid(pid, &status, 0);
    size_t nodes = 0, areas = 0, passages = 0;
    double med = 0, mn = 0, mx = 0;
    long rss = 0, rss0 = 0;
    FILE* fp = std::fopen(f.c_str(), "rb");
    long size = 0;
    if (fp)
    {
      std::fseek(fp, 0, SEEK_END);
      size = std::ftell(fp);
      std::fclose(fp);
    }
    std::string name = f.substr(f.rfind('/') == std::string::npos ? 0 : f.rfind('/') + 1);
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0 ||
        std::sscanf(out.c_str(), "%zu %zu %zu %lf %lf %lf %ld %ld", &nodes, &areas, &passages, &med, &mn, &mx, &rss,
                    &rss0) != 8)
    {
      std::printf("%-34s FAILED\n", name.c_str());
      rc = 1;
      continue;
    }
    std::printf("%-34s %8.1f %6zu %6zu %8zu %9.3f %8.3f %8.3f %11ld %12ld\n", name.c_str(), size / 1024.0, nodes,
                areas, passages, med, mn, mx, rss, rss0);
  }
  return rc;
}
