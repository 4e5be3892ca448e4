// voro++ itself on one packing's generators: volumes only, no Python (bench/voro_floor.py, issue 31).
//   voro_floor POINTS.bin N LX LY ZLO ZHI NX NY NZ THREADS REPEATS > volumes.bin
// POINTS.bin holds N x 3 float64 generators, x and y wrapped into [0, LX) x [0, LY); the container is
// periodic in x and y and walled in z at ZLO and ZHI, with NX x NY x NZ blocks, as dimerviz.voronoi
// builds it. Each thread computes the cells of every THREADS-th block with its own voro_compute (a
// container's cell search keeps scratch memory, so one per thread) and plain voronoicell (no face
// neighbours). Writes the N volumes (float64) to stdout and the median and fastest wall time of
// REPEATS runs (container build included) to stderr.
#include "voro++.hh"
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <thread>
#include <vector>
using namespace voro;

int main(int argc, char** argv) {
  if (argc != 12) { std::fprintf(stderr, "usage: see voro_floor.cc\n"); return 2; }
  const int n = std::atoi(argv[2]);
  const double lx = std::atof(argv[3]), ly = std::atof(argv[4]), lo = std::atof(argv[5]), hi = std::atof(argv[6]);
  const int nx = std::atoi(argv[7]), ny = std::atoi(argv[8]), nz = std::atoi(argv[9]);
  const int threads = std::atoi(argv[10]), repeats = std::atoi(argv[11]);
  std::vector<double> p(3 * size_t(n)), vol(n);
  FILE* f = std::fopen(argv[1], "rb");
  if (!f || std::fread(p.data(), 8, p.size(), f) != p.size()) { std::fprintf(stderr, "cannot read %s\n", argv[1]); return 2; }
  std::fclose(f);
  std::vector<double> times;
  for (int rep = 0; rep < repeats; rep++) {
    auto t0 = std::chrono::steady_clock::now();
    container con(0, lx, 0, ly, lo, hi, nx, ny, nz, true, true, false, 8);
    for (int i = 0; i < n; i++) con.put(i, p[3 * i], p[3 * i + 1], p[3 * i + 2]);
    auto work = [&](int t) {
      voro_compute<container> vc(con, 2 * nx + 1, 2 * ny + 1, nz);  // the search extent container uses
      voronoicell c;
      for (int ijk = t; ijk < nx * ny * nz; ijk += threads) {
        int k = ijk / (nx * ny), r = ijk - nx * ny * k, j = r / nx, i = r - j * nx;
        for (int q = 0; q < con.co[ijk]; q++)
          if (vc.compute_cell(c, ijk, q, i, j, k)) vol[con.id[ijk][q]] = c.volume();
      }
    };
    std::vector<std::thread> pool;
    for (int t = 0; t < threads; t++) pool.emplace_back(work, t);
    for (auto& t : pool) t.join();
    times.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  std::sort(times.begin(), times.end());
  std::fwrite(vol.data(), 8, n, stdout);
  std::fprintf(stderr, "%.6f %.6f\n", times[times.size() / 2], times[0]);
}
