#include "bench_pack.hpp"

#include "protocol/contact_stage.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "pack/random_pack.hpp"
#include "protocol/compress_protocol.hpp"
#include "protocol/scene_setup.hpp"

namespace dem::bench {

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

double scene_density(const Scene& scene) {
  return scene.material.density * scene.material.density_scale;
}

PreparedPack prepare_pack(const Scene& scene) {
  const auto t0 = std::chrono::steady_clock::now();
  const Backend backend = parse_backend(scene.run.backend);
  PreparedPack out;
  out.engine = std::make_unique<Engine>(engine_settings(scene, backend),
                                        random_pack(pack_request(scene)), scene_walls(scene));
  out.report = grow_and_settle(*out.engine, scene);
  out.seconds = seconds_since(t0);
  return out;
}

PreparedPack prepare_replicated(const Scene& scene, int nx, int ny, int nz) {
  const auto t0 = std::chrono::steady_clock::now();
  Scene base = scene;
  base.pack.tile = {1, 1, 1};
  PreparedPack out = prepare_pack(base);
  if (nx * ny * nz > 1) out.engine->replicate(nx, ny, nz);
  out.seconds = seconds_since(t0);
  return out;
}

void write_lammps_data(const Engine& engine, double density, const std::string& path,
                       const std::string& comment) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) throw std::runtime_error("cannot write " + path);
  const Vec3 lo = engine.box_lo(), len = engine.box_length();
  const auto x = engine.positions();
  const auto v = engine.velocities();
  const auto w = engine.angular_velocities();
  const auto r = engine.radii();
  const int n = engine.ball_count();
  std::fprintf(f, "LAMMPS data file (atom_style sphere): %s\n\n", comment.c_str());
  std::fprintf(f, "%d atoms\n1 atom types\n\n", n);
  const char* axis[3] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a)
    std::fprintf(f, "%.17g %.17g %slo %shi\n", lo[a], lo[a] + len[a], axis[a], axis[a]);
  std::fprintf(f, "\nAtoms # sphere\n\n");
  for (int i = 0; i < n; ++i)
    std::fprintf(f, "%d 1 %.17g %.17g %.17g %.17g %.17g\n", i + 1, 2.0 * r[i], density, x[i][0],
                 x[i][1], x[i][2]);
  std::fprintf(f, "\nVelocities\n\n");
  for (int i = 0; i < n; ++i)
    std::fprintf(f, "%d %.17g %.17g %.17g %.17g %.17g %.17g\n", i + 1, v[i][0], v[i][1], v[i][2],
                 w[i][0], w[i][1], w[i][2]);
  if (std::fclose(f) != 0) throw std::runtime_error("error writing " + path);
}

std::unique_ptr<Engine> read_lammps_data(const Scene& scene, const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  auto fail = [&](const std::string& what) {
    throw std::runtime_error(path + ": " + what +
                             " (expected a file of dem_bench --write-lammps-data)");
  };
  std::string line;
  std::getline(in, line);  // title
  long n = -1;
  Vec3 lo{0, 0, 0}, hi{0, 0, 0};
  int bounds = 0;
  std::string section;
  while (std::getline(in, line)) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    std::istringstream s(line);
    if (line.find("atoms") != std::string::npos && line.find("Atoms") == std::string::npos) {
      s >> n;
    } else if (line.find("lo ") != std::string::npos && line.find("hi") != std::string::npos) {
      double a = 0, b = 0;
      std::string tag;
      s >> a >> b >> tag;
      const int axis = tag[0] - 'x';
      if (axis < 0 || axis > 2) fail("bad box line '" + line + "'");
      lo[axis] = a, hi[axis] = b, ++bounds;
    } else if (line.rfind("Atoms", 0) == 0) {
      section = "Atoms";
      break;
    }
  }
  if (n <= 0 || bounds != 3 || section != "Atoms") fail("header incomplete");
  BallInput balls;
  balls.x.resize(n);
  balls.r.resize(n);
  balls.v.assign(n, Vec3{0, 0, 0});
  std::vector<Vec3> spin(n, Vec3{0, 0, 0});
  long read = 0;
  while (read < n && std::getline(in, line)) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    std::istringstream s(line);
    long id = 0;
    int type = 0;
    double diameter = 0, rho = 0;
    Vec3 x;
    if (!(s >> id >> type >> diameter >> rho >> x[0] >> x[1] >> x[2]) || id < 1 || id > n)
      fail("bad Atoms line '" + line + "'");
    balls.x[id - 1] = x;
    balls.r[id - 1] = 0.5 * diameter;
    ++read;
  }
  if (read != n) fail("fewer Atoms lines than atoms");
  while (std::getline(in, line))
    if (line.rfind("Velocities", 0) == 0) break;
  read = 0;
  while (read < n && std::getline(in, line)) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    std::istringstream s(line);
    long id = 0;
    Vec3 v, w;
    if (!(s >> id >> v[0] >> v[1] >> v[2] >> w[0] >> w[1] >> w[2]) || id < 1 || id > n)
      fail("bad Velocities line '" + line + "'");
    balls.v[id - 1] = v;
    spin[id - 1] = w;
    ++read;
  }
  if (read != 0 && read != n) fail("fewer Velocities lines than atoms");
  EngineSettings settings = engine_settings(scene, parse_backend(scene.run.backend));
  settings.box_lo = lo;
  settings.box_hi = hi;
  auto engine = std::make_unique<Engine>(settings, balls, scene_walls(scene));
  engine->set_angular_velocities(spin);
  return engine;
}

TimestepChoice start_main_stage(Engine& engine, const Scene& scene) {
  install_contact_model(engine, scene, scene_ball_law(scene));
  // The boundaries as the "compress" protocol sets them going at a fresh stage.
  CompressProtocol protocol(scene, engine);
  protocol.begin(engine);
  return choose_timestep(engine, scene.timestep, false);
}

}  // namespace dem::bench
