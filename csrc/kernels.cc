// dimerviz's two compiled kernels, loaded with ctypes by dimerviz/native.py (which documents them).
//
//   voro_volumes: voro++'s cell volumes of points in a box periodic in x and y, on threads.
//   shell_sums:   g(r)'s shell counts and S2(r)'s P2 sums over every pair within r_max, by a cell list.
//   pairs_within: every pair of points closer than r (contacts, overlaps), by a cell list.
//
// Both are plain functions on arrays with C linkage: ctypes releases the GIL around a call, so a
// Python thread can run one beside other work. Errors never end the process: voro++'s fatal errors
// throw (csrc/voro++/README.md) and come back as a non-zero return and a message in `err`.
//
// Built with -ffp-contract=off (setup.py): no fused multiply-adds, so each distance is rounded as
// numpy and cKDTree round it and a pair falls in the same shell.
#include "voro++.hh"

#include <Python.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <string>
#include <thread>
#include <vector>

using namespace voro;

// The library is built with hidden symbols (setup.py): these are the only ones exported.
#define VISIBLE __attribute__((visibility("default")))

namespace {

void set_error(char* err, int errlen, const std::string& what) {
  if (err && errlen > 0) std::snprintf(err, size_t(errlen), "%s", what.c_str());
}

// A lateral difference wrapped once into the periodic box of side l (h = l / 2), as cKDTree wraps it.
inline double wrapped(double d, double l, double h) {
  if (d > h) return d - l;
  if (d < -h) return d + l;
  return d;
}

// A cell list of n points, x in [0, lx) and y in [0, ly) periodic, z in [0, zspan] open: cells at least
// `width` wide; cell[a] is point a's cell, and order[start[c]] .. order[start[c + 1] - 1] are the points
// of cell c, in their index order.
struct CellList {
  int bx, by, bz;
  std::vector<int> cell, start, order;

  CellList(const double* x, const double* y, const double* z, int n, double lx, double ly, double zspan,
           double width)
      : bx(std::max(1, int(lx / width))), by(std::max(1, int(ly / width))), bz(std::max(1, int(zspan / width))),
        cell(static_cast<size_t>(n)), start(static_cast<size_t>(bx) * by * bz + 1, 0), order(static_cast<size_t>(n)) {
    const double sx = bx / lx, sy = by / ly, sz = bz / (zspan > 0 ? zspan : 1.0);
    for (int a = 0; a < n; a++) {
      int i = std::min(bx - 1, int(x[a] * sx)), j = std::min(by - 1, int(y[a] * sy));
      int k = std::min(bz - 1, std::max(0, int(z[a] * sz)));
      cell[a] = (k * by + j) * bx + i;
      start[cell[a] + 1]++;
    }
    for (size_t c = 0; c + 1 < start.size(); c++) start[c + 1] += start[c];
    std::vector<int> fill(start.begin(), start.end() - 1);
    for (int a = 0; a < n; a++) order[fill[cell[a]]++] = a;
  }

  // The cells within `reach` (1 or 2) cells of cell c along each axis, each once (a periodic axis of
  // at most 2 reach + 1 cells: all of them), z outermost and x innermost.
  void near(int c, int reach, std::vector<int>& out) const {
    auto along = [reach](int q0, int nb, bool periodic, int* qs) {
      int m = 0;
      if (periodic && nb <= 2 * reach + 1) {
        for (int q = 0; q < nb; q++) qs[m++] = q;
        return m;
      }
      for (int d = -reach; d <= reach; d++) {
        int q = q0 + d;
        if (periodic) q = (q + nb) % nb;
        else if (q < 0 || q >= nb) continue;
        qs[m++] = q;
      }
      return m;
    };
    int qx[5], qy[5], qz[5];
    const int mx = along(c % bx, bx, true, qx), my = along((c / bx) % by, by, true, qy);
    const int mz = along(c / (bx * by), bz, false, qz);
    out.clear();
    for (int k = 0; k < mz; k++)
      for (int j = 0; j < my; j++)
        for (int i = 0; i < mx; i++) out.push_back((qz[k] * by + qy[j]) * bx + qx[i]);
  }
};

}  // namespace

extern "C" {

// The volume of every point's Voronoi cell, written to vol[i] (points whose cell voro++ cannot
// build, and points with skip[i] != 0 when skip is given, keep what vol held: the caller fills NaN;
// a skipped point still bounds its neighbours' cells). The container is [0, lx) x [0, ly) x [lo, hi],
// periodic in x and y, and in z when periodic_z; nx x ny x nz blocks; plain voronoicell (no face
// neighbours). Each thread computes the cells of every threads-th block with its own voro_compute
// (its cell search keeps scratch memory); the container is only read meanwhile. Returns 0, or 1 with
// a message in err.
VISIBLE int voro_volumes(const double* p, int n, double lx, double ly, double lo, double hi, int nx, int ny, int nz,
                 int periodic_z, const unsigned char* skip, int threads, double* vol, char* err,
                         int errlen) {
  try {
    container con(0, lx, 0, ly, lo, hi, nx, ny, nz, true, true, periodic_z != 0, 8);
    for (int i = 0; i < n; i++) con.put(i, p[3 * i], p[3 * i + 1], p[3 * i + 2]);
    if (threads < 1) threads = 1;
    std::vector<std::string> failed(static_cast<size_t>(threads));
    auto work = [&](int t) {
      try {
        // the search extent the container gives its own voro_compute (container.cc)
        voro_compute<container> vc(con, 2 * nx + 1, 2 * ny + 1, periodic_z ? 2 * nz + 1 : nz);
        voronoicell c;
        for (int ijk = t; ijk < nx * ny * nz; ijk += threads) {
          int k = ijk / (nx * ny), r = ijk - nx * ny * k, j = r / nx, i = r - j * nx;
          for (int q = 0; q < con.co[ijk]; q++) {
            const int id = con.id[ijk][q];
            if (skip && skip[id]) continue;
            if (vc.compute_cell(c, ijk, q, i, j, k)) vol[id] = c.volume();
          }
        }
      } catch (const std::exception& e) {
        failed[size_t(t)] = e.what();
      }
    };
    if (threads == 1) {
      work(0);
    } else {
      std::vector<std::thread> pool;
      for (int t = 0; t < threads; t++) pool.emplace_back(work, t);
      for (auto& th : pool) th.join();
    }
    for (const auto& f : failed)
      if (!f.empty()) {
        set_error(err, errlen, "voro++: " + f);
        return 1;
      }
    return 0;
  } catch (const std::exception& e) {
    set_error(err, errlen, std::string("voro++: ") + e.what());
    return 1;
  }
}

// Shell sums of every pair (a < b) of the n points within r_max: with w = ref[a] + ref[b] (the
// pair's ordered pairs from a reference point) and k = floor(r / dr), counts[k] += w and, when u is
// given (n x 3 unit axes), p2[k] += w * (1.5 (u_a . u_b)^2 - 0.5), for k < K. Points x in [0, lx),
// y in [0, ly) periodic (each lateral difference wrapped once, as cKDTree does; r_max <= half the box),
// z in [0, zspan] open. r = sqrt(dx dx + dy dy + dz dz), summed in that order. Returns 0.
VISIBLE int shell_sums(const double* x, const double* y, const double* z, int n, double lx, double ly, double zspan,
               const unsigned char* ref, const double* u, double dr, double r_max, int K, double* counts,
               double* p2) {
  // Cells at least r_max / 2 wide: a pair within r_max is at most two cells apart. The points are
  // copied in the cells' order, so each cell's points lie together in memory.
  const CellList cl(x, y, z, n, lx, ly, zspan, 0.5 * r_max);
  std::vector<double> X(static_cast<size_t>(n)), Y(X), Z(X), R(X), U(u ? 3 * static_cast<size_t>(n) : 0);
  for (int s = 0; s < n; s++) {
    const int a = cl.order[s];
    X[s] = x[a], Y[s] = y[a], Z[s] = z[a], R[s] = ref[a];
    if (u) U[3 * s] = u[3 * a], U[3 * s + 1] = u[3 * a + 1], U[3 * s + 2] = u[3 * a + 2];
  }
  const double hx = 0.5 * lx, hy = 0.5 * ly, rr = r_max * r_max;
  std::vector<int> near;
  for (int c = 0; c + 1 < int(cl.start.size()); c++) {
    if (cl.start[c] == cl.start[c + 1]) continue;
    cl.near(c, 2, near);
    for (int a = cl.start[c]; a < cl.start[c + 1]; a++) {
      const double xa = X[a], ya = Y[a], za = Z[a], wa = R[a];
      for (int c2 : near) {
        for (int b = std::max(a + 1, cl.start[c2]); b < cl.start[c2 + 1]; b++) {
          const double w = wa + R[b];
          if (w == 0) continue;
          const double dx = wrapped(xa - X[b], lx, hx), dy = wrapped(ya - Y[b], ly, hy), dz = za - Z[b];
          const double d2 = dx * dx + dy * dy + dz * dz;
          if (d2 > rr) continue;
          const double kf = std::floor(std::sqrt(d2) / dr);
          if (!(kf < K)) continue;
          const int k = int(kf);
          counts[k] += w;
          if (u) {
            const double dot = U[3 * a] * U[3 * b] + U[3 * a + 1] * U[3 * b + 1] + U[3 * a + 2] * U[3 * b + 2];
            p2[k] += w * (1.5 * dot * dot - 0.5);
          }
        }
      }
    }
  }
  return 0;
}

// Every pair (a < b) of the n points closer than r (d^2 <= r^2), once, at its minimum image (the
// lateral difference wrapped once, as in shell_sums), by a cell list of cells at least r wide:
// (i[k], j[k]) for k < the count returned, in the cell list's order. Writes at most cap pairs; a count
// above cap means the caller's arrays were too short (call again with cap >= count).
VISIBLE long pairs_within(const double* x, const double* y, const double* z, int n, double lx, double ly,
                          double zspan, double r, long cap, int* out_i, int* out_j) {
  const CellList cl(x, y, z, n, lx, ly, zspan, r);
  const double hx = 0.5 * lx, hy = 0.5 * ly, rr = r * r;
  long count = 0;
  std::vector<int> near;
  for (int a = 0; a < n; a++) {
    cl.near(cl.cell[a], 1, near);
    for (int c : near)
      for (int e = cl.start[c]; e < cl.start[c + 1]; e++) {
        const int b = cl.order[e];
        if (b <= a) continue;
        const double dx = wrapped(x[a] - x[b], lx, hx), dy = wrapped(y[a] - y[b], ly, hy), dz = z[a] - z[b];
        if (dx * dx + dy * dy + dz * dz > rr) continue;
        if (count < cap) out_i[count] = a, out_j[count] = b;
        count++;
      }
  }
  return count;
}

}  // extern "C"

// An importable module, so that the package finds this library where Python finds extensions.
static struct PyModuleDef kernels_module = {PyModuleDef_HEAD_INIT, "_kernels",
                                            "dimerviz's compiled kernels; loaded with ctypes by dimerviz.native",
                                            -1, nullptr};
PyMODINIT_FUNC PyInit__kernels(void) { return PyModule_Create(&kernels_module); }
