// map_server PGM/YAML and PNG writing of rendered grids (include/osmag_llm/render/grid_io.h).
#include "osmag_llm/render/grid_io.h"

#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

#include <zlib.h>

#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

namespace osmag
{

uint8_t pgmValue(int8_t cell)
{
  if (cell == kCellUnknown || cell < 0)
    return 205;
  if (cell >= 65)
    return 0;
  if (cell == kCellFree)
    return 254;
  // map_saver: 254 for free (<= 25 with its thresholds), 0 for occupied, 205 in between
  return cell <= 19 ? 254 : 205;
}

namespace
{
std::string baseName(const std::string& path)
{
  const std::size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

std::string dirName(const std::string& path)
{
  const std::size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? std::string(".") : path.substr(0, slash);
}

/// Rows north first (image order).
std::vector<uint8_t> imageBytes(const Grid& grid)
{
  const int w = grid.spec.width, h = grid.spec.height;
  std::vector<uint8_t> out(grid.spec.size());
  for (int j = 0; j < h; ++j)
  {
    const int8_t* src = grid.data.data() + static_cast<std::size_t>(j) * w;
    uint8_t* dst = out.data() + static_cast<std::size_t>(h - 1 - j) * w;
    for (int i = 0; i < w; ++i)
      dst[i] = pgmValue(src[i]);
  }
  return out;
}

// ---- atomic files: every output goes through a temp file in the same directory and a rename.
// Temp files are named .<name>.osmag-tmp.<pid>.<n>; those of dead processes are removed after a successful write.
const char* const kTmpTag = ".osmag-tmp.";

// Fault hook of the kill tests (test_render_atomic.py): OSMAG_RENDER_KILL_AT=<step> SIGKILLs the process right
// after that step of writeMapServer.
void faultPoint(int step)
{
  const char* at = std::getenv("OSMAG_RENDER_KILL_AT");
  if (at && std::atoi(at) == step)
    ::raise(SIGKILL);
}

std::string tempName(const std::string& path)
{
  static unsigned counter = 0;
  return dirName(path) + "/." + baseName(path) + kTmpTag + std::to_string(static_cast<long>(::getpid())) + "." +
         std::to_string(++counter);
}

[[noreturn]] void ioFail(const std::string& what, const std::string& path, int err)
{
  throw std::runtime_error("cannot write " + path + ": " + what + std::strerror(err));
}

void writeNew(const std::string& path, const std::string& bytes)
{
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  if (fd < 0)
    ioFail("", path, errno);
  std::size_t done = 0;
  while (done < bytes.size())
  {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR)
      continue;
    if (n <= 0)
    {
      const int e = errno;
      ::close(fd);
      ::unlink(path.c_str());
      ioFail("", path, e);
    }
    done += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0 || ::close(fd) != 0)
  {
    const int e = errno;
    ::unlink(path.c_str());
    ioFail("", path, e);
  }
}

void renameTo(const std::string& from, const std::string& to)
{
  if (::rename(from.c_str(), to.c_str()) != 0)
  {
    const int e = errno;
    ::unlink(from.c_str());
    ioFail("rename failed: ", to, e);
  }
}

void syncDir(const std::string& path)
{
  const int fd = ::open(dirName(path).c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd >= 0)
  {
    ::fsync(fd);
    ::close(fd);
  }
}

// Removes .<name>.osmag-tmp.<pid>.* of processes that no longer run (left by a kill).
void cleanStaleTemps(const std::string& path)
{
  const std::string stem = "." + baseName(path) + kTmpTag;
  DIR* d = ::opendir(dirName(path).c_str());
  if (!d)
    return;
  std::vector<std::string> stale;
  while (const dirent* e = ::readdir(d))
  {
    const std::string name = e->d_name;
    if (name.compare(0, stem.size(), stem) != 0)
      continue;
    const long pid = std::strtol(name.c_str() + stem.size(), nullptr, 10);
    if (pid > 0 && pid != static_cast<long>(::getpid()) && ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH)
      stale.push_back(dirName(path) + "/" + name);
  }
  ::closedir(d);
  for (const std::string& f : stale)
    ::unlink(f.c_str());
}

void writeAtomic(const std::string& path, const std::string& bytes)
{
  const std::string tmp = tempName(path);
  writeNew(tmp, bytes);
  renameTo(tmp, path);
  syncDir(path);
  cleanStaleTemps(path);
}

std::string yamlText(const Grid& grid, const std::string& image)
{
  char yaml[256];
  std::snprintf(yaml, sizeof(yaml),
                "resolution: %.9g\norigin: [%.9g, %.9g, 0.0]\nnegate: 0\noccupied_thresh: 0.65\n"
                "free_thresh: 0.196\nmode: trinary\n",
                grid.spec.resolution, grid.spec.origin_x, grid.spec.origin_y);
  return "image: " + image + "\n" + yaml;
}
}  // namespace

MapServerFiles writeMapServer(const Grid& grid, const std::string& prefix)
{
  // The pair is replaced so that after a kill at any point the YAML names a complete PGM of its own render (the old
  // pair, or the new one). Order: (1) new PGM -> temp T; (2) YAML naming T -> PREFIX.yaml; (3) a second name of T
  // (hard link, else a copy) -> PREFIX.pgm; (4) YAML naming PREFIX.pgm -> PREFIX.yaml; (5) T removed.
  MapServerFiles files;
  files.pgm = prefix + ".pgm";
  files.yaml = prefix + ".yaml";
  const std::vector<uint8_t> img = imageBytes(grid);
  std::string pgm = "P5\n# osmag_render\n" + std::to_string(grid.spec.width) + " " +
                    std::to_string(grid.spec.height) + "\n255\n";
  pgm.append(reinterpret_cast<const char*>(img.data()), img.size());
  const std::string t = tempName(files.pgm);
  writeNew(t, pgm);
  faultPoint(1);
  try
  {
    const std::string y1 = tempName(files.yaml);
    writeNew(y1, yamlText(grid, baseName(t)));
    renameTo(y1, files.yaml);
    syncDir(files.yaml);
    faultPoint(2);
    const std::string p2 = tempName(files.pgm);
    if (::link(t.c_str(), p2.c_str()) != 0)
      writeNew(p2, pgm);
    renameTo(p2, files.pgm);
    syncDir(files.pgm);
    faultPoint(3);
    const std::string y2 = tempName(files.yaml);
    writeNew(y2, yamlText(grid, baseName(files.pgm)));
    renameTo(y2, files.yaml);
    syncDir(files.yaml);
    faultPoint(4);
  }
  catch (...)
  {
    ::unlink(t.c_str());
    throw;
  }
  ::unlink(t.c_str());
  syncDir(files.pgm);
  faultPoint(5);
  cleanStaleTemps(files.pgm);
  cleanStaleTemps(files.yaml);
  return files;
}

namespace
{
void putU32(std::string& out, uint32_t v)
{
  out.push_back(static_cast<char>((v >> 24) & 0xff));
  out.push_back(static_cast<char>((v >> 16) & 0xff));
  out.push_back(static_cast<char>((v >> 8) & 0xff));
  out.push_back(static_cast<char>(v & 0xff));
}

void putChunk(std::string& out, const char* type, const std::string& body)
{
  putU32(out, static_cast<uint32_t>(body.size()));
  std::string tb(type, 4);
  tb += body;
  out += tb;
  putU32(out, static_cast<uint32_t>(crc32(0L, reinterpret_cast<const Bytef*>(tb.data()),
                                          static_cast<uInt>(tb.size()))));
}
}  // namespace

void writePng(const Grid& grid, const std::string& path)
{
  // 8-bit greyscale PNG written with zlib (no OpenCV: linking imgcodecs costs ~40 ms and 50 MB at start-up)
  const std::vector<uint8_t> img = imageBytes(grid);
  const std::size_t w = static_cast<std::size_t>(grid.spec.width), h = static_cast<std::size_t>(grid.spec.height);
  std::vector<uint8_t> raw((w + 1) * h);
  for (std::size_t j = 0; j < h; ++j)
  {
    raw[j * (w + 1)] = 0;  // filter type None
    std::copy(img.begin() + static_cast<std::ptrdiff_t>(j * w), img.begin() + static_cast<std::ptrdiff_t>((j + 1) * w),
              raw.begin() + static_cast<std::ptrdiff_t>(j * (w + 1) + 1));
  }
  uLongf zlen = compressBound(static_cast<uLong>(raw.size()));
  std::vector<uint8_t> z(zlen);
  if (compress2(z.data(), &zlen, raw.data(), static_cast<uLong>(raw.size()), 6) != Z_OK)
    throw std::runtime_error("cannot write " + path + ": zlib compression failed");
  std::string png("\x89PNG\r\n\x1a\n", 8);
  std::string ihdr;
  putU32(ihdr, static_cast<uint32_t>(w));
  putU32(ihdr, static_cast<uint32_t>(h));
  ihdr += std::string("\x08\x00\x00\x00\x00", 5);  // 8 bit, greyscale, deflate, no filter set, no interlace
  putChunk(png, "IHDR", ihdr);
  putChunk(png, "IDAT", std::string(reinterpret_cast<const char*>(z.data()), zlen));
  putChunk(png, "IEND", std::string());
  writeAtomic(path, png);
}

Grid readMapServer(const std::string& yaml_path)
{
  std::ifstream y(yaml_path);
  if (!y)
    throw std::runtime_error("cannot read " + yaml_path);
  std::string line, image;
  Grid g;
  bool have_res = false, have_origin = false;
  while (std::getline(y, line))
  {
    const std::size_t colon = line.find(':');
    if (colon == std::string::npos)
      continue;
    const std::string key = line.substr(0, colon);
    std::string val = line.substr(colon + 1);
    while (!val.empty() && (val[0] == ' ' || val[0] == '\t'))
      val.erase(0, 1);
    if (key == "image")
      image = val;
    else if (key == "resolution")
    {
      g.spec.resolution = std::stod(val);
      have_res = true;
    }
    else if (key == "origin")
    {
      double ox = 0, oy = 0, oz = 0;
      if (std::sscanf(val.c_str(), "[%lf , %lf , %lf]", &ox, &oy, &oz) < 2)
        throw std::runtime_error(yaml_path + ": bad origin: " + val);
      g.spec.origin_x = ox;
      g.spec.origin_y = oy;
      have_origin = true;
    }
  }
  if (image.empty() || !have_res || !have_origin)
    throw std::runtime_error(yaml_path + ": needs image, resolution and origin");
  const std::string pgm_path = image[0] == '/' ? image : dirName(yaml_path) + "/" + image;
  std::ifstream p(pgm_path, std::ios::binary);
  std::string magic;
  p >> magic;
  if (magic != "P5")
    throw std::runtime_error(pgm_path + ": not a binary PGM");
  auto next_int = [&p, &pgm_path]() {
    int v = -1;
    while (p >> std::ws && p.peek() == '#')
    {
      std::string comment;
      std::getline(p, comment);
    }
    if (!(p >> v))
      throw std::runtime_error(pgm_path + ": bad header");
    return v;
  };
  const int w = next_int(), h = next_int(), maxval = next_int();
  if (w <= 0 || h <= 0 || maxval != 255)
    throw std::runtime_error(pgm_path + ": unsupported size or depth");
  p.get();  // the single whitespace after maxval
  std::vector<uint8_t> img(static_cast<std::size_t>(w) * h);
  p.read(reinterpret_cast<char*>(img.data()), static_cast<std::streamsize>(img.size()));
  if (p.gcount() != static_cast<std::streamsize>(img.size()))
    throw std::runtime_error(pgm_path + ": truncated");
  g.spec.width = w;
  g.spec.height = h;
  g.data.resize(g.spec.size());
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i)
    {
      const uint8_t v = img[static_cast<std::size_t>(h - 1 - j) * w + i];
      const double occ = (255.0 - v) / 255.0;
      g.at(i, j) = occ > 0.65 ? kCellLethal : occ < 0.196 ? kCellFree : kCellUnknown;
    }
  return g;
}

}  // namespace osmag
