// Tests of the formula and pair-loop headers alone (sphlsm_physics.h, sphlsm_row.h, sphlsm_dispatch.h):
// closed-form values, symmetries, clamps, the loop against its pair terms.
// Exit status 0 when every check passes; each failure prints one line.

#include "sphlsm_dispatch.h"
#include "sphlsm_physics.h"
#include "sphlsm_row.h"

#include <cmath>
#include <cstdio>
#include <type_traits>

using namespace SPHLSM_NS;
using namespace SPHLSM_NS::phys;

static int failures = 0, checks = 0;

static void close(const char *what, double got, double want, double rtol = 1e-14)
{
  checks++;
  const double scale = std::fabs(want) > 1e-300 ? std::fabs(want) : 1.0;
  if (!(std::fabs(got - want) <= rtol * scale)) {
    std::printf("FAIL %s: got %.17g, want %.17g\n", what, got, want);
    failures++;
  }
}

int main()
{
  // Eq. 12: an infinite Cubic-II lattice has 6 diagonal connections per particle: x = 1/2
  close("epsilon, infinite lattice", lsm_epsilon(6.0, 1.0), std::sqrt(2.0));
  close("epsilon, 2x2x2 cube", lsm_epsilon(12.0, 8.0), 1.0 / (12.0 / 96.0 * std::sqrt(2.0)));

  // Eqs. 11, 13: k = lambda 3 E eps V / (sum l^2 (1 - 2 nu))
  close("k_initial", lsm_k_initial(1.0, 0.25, 2.0, 1.0, 1.0, 1.0), 3.0);
  close("k_initial lambda", lsm_k_initial(2.0e7, 0.3, 5.0, 1.5, 0.25, 0.5),
        0.5 * 3.0 * 2.0e7 * 1.5 * 0.25 / (5.0 * 0.4), 1e-13);

  // Eqs. 14-16 for a 5 x 1 x 1 bounding box
  const auto kg = lsm_k_global(1.0, Vec3<double>{5.0, 1.0, 1.0});
  close("k_global x", kg.x, 5.0);
  close("k_global y", kg.y, 0.6);
  close("k_global z", kg.z, 0.6);
  const auto kc = lsm_k_global(2.0, Vec3<double>{3.0, 3.0, 3.0});
  close("k_global cube", kc.x + kc.y + kc.z, 6.0);

  // damping of one connection: b = zeta 2 sqrt(k m / 2)
  close("b_initial", lsm_b_initial(1.0, 2.0, 1.0), 2.0);
  close("b_initial zero", lsm_b_initial(0.0, 2.0, 1.0), 0.0);

  // Eqs. 8-10 summands, and the clamp against rounding
  const auto c = lsm_abs_cosines(1.0, -2.0, 2.0, 3.0);
  close("cos x", c.x, 1.0 / 3.0);
  close("cos y", c.y, 2.0 / 3.0);
  close("cos z", c.z, 2.0 / 3.0);
  const auto cc = lsm_abs_cosines(1.0 + 1e-15, 0.0, 0.0, 1.0);
  close("cos clamped", cc.x, 1.0, 0.0);
  const auto c0 = lsm_abs_cosines(0.0, 0.0, 0.0, 0.0);
  close("cos of coincident", c0.x + c0.y + c0.z, 0.0, 0.0);

  // connection constants: average of the two corrected constants, weighted
  const auto K = lsm_connection_constants(0.5, Vec3<double>{1.0, 2.0, 3.0}, Vec3<double>{2.0, 2.0, 2.0},
                                          Vec3<double>{3.0, 2.0, 1.0}, Vec3<double>{1.0, 1.0, 1.0});
  close("K x", K.x, 0.25 * (2.0 + 3.0));
  close("K y", K.y, 0.25 * (4.0 + 2.0));
  close("K z", K.z, 0.25 * (6.0 + 1.0));

  // Eq. 5 with isotropic K is a central Hookean spring: F = -k (r - r0) n - b (dv.n) n
  const Vec3<double> Ki = {4.0, 4.0, 4.0}, Bi = {0.5, 0.5, 0.5};
  const double dx = 0.6, dy = 0.8, dz = 0.0, r = 1.0, r0 = 0.9;
  const auto s = lsm_spring_force(Ki, Bi, dx, dy, dz, r, r0, 1.0, 0.0, 0.0);
  const double vn = 0.6, mag = -(4.0 * 0.1 + 0.5 * vn);
  close("central fx", s.f.x, mag * 0.6);
  close("central fy", s.f.y, mag * 0.8);
  close("central fz", s.f.z, 0.0);
  close("energy", s.energy, 0.5 * 4.0 * 0.01);

  // action = reaction: swapping the ends flips del and dv, and the force
  const Vec3<double> Ka = {1.0, 7.0, 3.0}, Ba = {0.1, 0.2, 0.3};
  const auto fa = lsm_spring_force(Ka, Ba, 0.3, -0.4, 1.2, std::sqrt(0.09 + 0.16 + 1.44), 1.1, 0.5, -0.2, 0.1);
  const auto fb = lsm_spring_force(Ka, Ba, -0.3, 0.4, -1.2, std::sqrt(0.09 + 0.16 + 1.44), 1.1, -0.5, 0.2, -0.1);
  close("antisymmetry x", fa.f.x, -fb.f.x);
  close("antisymmetry y", fa.f.y, -fb.f.y);
  close("antisymmetry z", fa.f.z, -fb.f.z);
  close("energy symmetric", fa.energy, fb.energy);

  // a connection at rest carries no force; coincident particles none either
  const auto rest = lsm_spring_force(Ka, Ba, 0.0, 0.0, 2.0, 2.0, 2.0, 0.0, 0.0, 0.0);
  close("at rest", std::fabs(rest.f.x) + std::fabs(rest.f.y) + std::fabs(rest.f.z), 0.0, 0.0);
  const auto coinc = lsm_spring_force(Ka, Ba, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0);
  close("coincident", std::fabs(coinc.f.x) + std::fabs(coinc.f.y) + std::fabs(coinc.f.z), 0.0, 0.0);

  // Eq. 25 argument: reduced mass over the largest directional constant
  close("dt squared", lsm_dt_squared(2.0, 2.0, Vec3<double>{1.0, 4.0, 2.0}), 0.25);
  close("dt squared unequal", lsm_dt_squared(1.0, 3.0, Vec3<double>{6.0, 1.0, 2.0}), 0.75 / 6.0);

  // cell model: Lame-consistent constants
  const auto cellk = lsm_cell_constants(1.0e7, 0.3, 0.01, 3);
  close("cell k_axial", cellk.k_axial, 1.0e7 / 2.6 * 0.01 / 4, 1e-14);
  close("cell k_diag", cellk.k_diag, 1.0e7 / 2.6 * 0.01 / 2, 1e-14);
  close("cell K_v", cellk.k_vol, 1.0e7 * 0.2 / (2 * 1.3 * 0.4), 1e-14);
  close("cell K_v at nu = 1/4", lsm_cell_constants(1.0, 0.25, 1.0, 3).k_vol, 0.0, 0.0);
  const auto c2 = lsm_cell_constants(1.0e7, 0.45, 0.01, 2);
  close("square k", c2.k_axial + c2.k_diag, 2.0 * 1.0e7 / 2.9, 1e-14);

  // a cube dilated by (1 + e): closed form per corner and axis
  {
    const double L = 0.01, e = 1e-3;
    Vec3<double> xc[8], vc[8], fc[8];
    for (int c = 0; c < 8; c++) {
      xc[c] = {(c & 1) * L * (1 + e), ((c >> 1) & 1) * L * (1 + e), ((c >> 2) & 1) * L * (1 + e)};
      vc[c] = {0.0, 0.0, 0.0};
    }
    const auto out = lsm_cell_forces<double, 3>(xc, vc, cellk, 0.0, 0.0, L, fc);
    const double theta = 3 * e;
    const double per_axis = cellk.k_axial * L * e + cellk.k_vol * L * L * theta / 4 + 2 * cellk.k_diag * L * e;
    close("dilated cube f0x", fc[0].x, per_axis, 1e-9);
    close("dilated cube f7z", fc[7].z, -per_axis, 1e-9);
    const double energy = 12 * 0.5 * cellk.k_axial * std::pow(L * e, 2) + 12 * 0.5 * cellk.k_diag * std::pow(std::sqrt(2.0) * L * e, 2)
        + 0.5 * cellk.k_vol * L * L * L * theta * theta;
    close("dilated cube energy", out.energy, energy, 1e-9);
  }

  // damage: the cube stretched by 1.5 % along x breaks its four x edges (failure 1 %), only those (the
  // x-y and x-z face diagonals stretch by about 0.75 %), loses its volumetric term, and its energy is
  // that of the remaining springs; the bits are lsm_cell_pair_bit's
  {
    const double L = 0.01, e = 0.015;
    Vec3<double> xc[8], vc[8], fc[8];
    for (int c = 0; c < 8; c++) {
      xc[c] = {(c & 1) * L * (1 + e), ((c >> 1) & 1) * L, ((c >> 2) & 1) * L};
      vc[c] = {0.0, 0.0, 0.0};
    }
    unsigned broken = 0u;
    const auto out = lsm_cell_forces<double, 3>(xc, vc, cellk, 0.0, 0.0, L, fc, broken, 0.01);
    unsigned want = 0u;
    for (int a = 0; a < 8; a++)
      if (!(a & 1)) want |= 1u << lsm_cell_pair_bit(a, a | 1, 8);
    close("broken x edges", double(broken), double(want), 0.0);
    const double dl = L * (std::sqrt((1 + e) * (1 + e) + 1.0) - std::sqrt(2.0));
    close("broken cube energy: its 8 stretched face diagonals", out.energy, 8 * 0.5 * cellk.k_diag * dl * dl, 1e-12);
    unsigned again = broken;
    lsm_cell_forces<double, 3>(xc, vc, cellk, 0.0, 0.0, L, fc, again, 0.01);
    close("a mask is kept", double(again), double(broken), 0.0);
    for (int c = 0; c < 8; c++) xc[c].x = (c & 1) * L;    // back to rest: the edges stay broken
    lsm_cell_forces<double, 3>(xc, vc, cellk, 0.0, 0.0, L, fc, again, 0.01);
    close("no healing", double(again), double(broken), 0.0);
    // stretched by 20 %: the x edges and the face diagonals across x break, the cell is torn in two and
    // loses every spring (no energy, no force)
    for (int c = 0; c < 8; c++) xc[c].x = (c & 1) * L * 1.2;
    unsigned torn = 0u;
    const auto out2 = lsm_cell_forces<double, 3>(xc, vc, cellk, 0.0, 0.0, L, fc, torn, 0.01);
    close("a torn cell loses every spring", double(torn), double(lsm_cell_all_springs(8)), 0.0);
    close("a torn cell has no energy", out2.energy, 0.0, 0.0);
    close("a torn cell: no force", fc[3].x, 0.0, 0.0);
    close("the stretched cube is not split", double(lsm_cell_split(broken, 8)), 0.0, 0.0);
    close("every corner of a torn cell is torn off", double(lsm_cell_corner_torn(torn, 5, 8)), 1.0, 0.0);
    int bit = 0, order = 1;
    for (int a = 0; a < 8; a++)
      for (int b = a + 1; b < 8; b++, bit++) order = order && lsm_cell_pair_bit(a, b, 8) == bit;
    close("pair bits in loop order", double(order), 1.0, 0.0);
    // the axial table: the pairs one bit apart, in loop order; the extension of a cube stretched along x
    constexpr CellAxialPairs<3> ax3{};
    constexpr CellAxialPairs<2> ax2{};
    int listed = 0, q = 0;
    for (int a = 0, p = 0; a < 8; a++)
      for (int b = a + 1; b < 8; b++, p++)
        if (lsm_cell_pair_kind(a, b) == 1) listed += q < 12 && ax3.p[q++] == p;
    close("axial table of a cube", double(listed), 12.0, 0.0);
    close("axial table of a square", double(ax2.p[0] + 10 * ax2.p[1] + 100 * ax2.p[2] + 1000 * ax2.p[3]), 5410.0, 0.0);
    double len3[28];
    for (int a = 0, p = 0; a < 8; a++)
      for (int b = a + 1; b < 8; b++, p++) len3[p] = (a ^ b) == 1 ? 1.1 * L : L;
    close("axial extension of a cube stretched along x",
          lsm_cell_axial_extension<double, 3>([&](int p) { return len3[p]; }, L), 4 * 0.1 * L, 1e-12);
  }

  // the cell forces are minus the gradient of its energy (central differences)
  for (int dim = 2; dim <= 3; dim++) {
    const double L = 0.01, h = 1e-9;
    const int nc = 1 << dim;
    Vec3<double> xc[8], vc[8], fc[8], tmp[8];
    for (int c = 0; c < nc; c++) {
      xc[c] = {(c & 1) * L + 1e-4 * std::sin(3.0 * c + 1), ((c >> 1) & 1) * L + 1e-4 * std::cos(2.0 * c),
               dim == 3 ? ((c >> 2) & 1) * L + 1e-4 * std::sin(5.0 * c) : 0.0};
      vc[c] = {0.0, 0.0, 0.0};
    }
    const auto k = lsm_cell_constants(1.0e7, 0.45, L, dim);
    auto energy = [&](Vec3<double> *x) {
      return dim == 3 ? lsm_cell_forces<double, 3>(x, vc, k, 0.0, 0.0, L, tmp).energy
                      : lsm_cell_forces<double, 2>(x, vc, k, 0.0, 0.0, L, tmp).energy;
    };
    if (dim == 3) lsm_cell_forces<double, 3>(xc, vc, k, 0.0, 0.0, L, fc);
    else lsm_cell_forces<double, 2>(xc, vc, k, 0.0, 0.0, L, fc);
    double maxf = 0.0, maxerr = 0.0, sumx = 0.0;
    for (int c = 0; c < nc; c++) {
      double *comp[3] = {&xc[c].x, &xc[c].y, &xc[c].z};
      const double fcomp[3] = {fc[c].x, fc[c].y, fc[c].z};
      for (int d = 0; d < dim; d++) {
        const double x0 = *comp[d];
        *comp[d] = x0 + h;
        const double ep = energy(xc);
        *comp[d] = x0 - h;
        const double em = energy(xc);
        *comp[d] = x0;
        maxerr = std::fmax(maxerr, std::fabs(-(ep - em) / (2 * h) - fcomp[d]));
        maxf = std::fmax(maxf, std::fabs(fcomp[d]));
      }
      sumx += fc[c].x;
    }
    close(dim == 3 ? "cube force = -grad E" : "square force = -grad E", maxerr / maxf, 0.0, 1e-5);
    close(dim == 3 ? "cube net force" : "square net force", sumx / maxf, 0.0, 1e-13);
  }

  // VOL = false is the same cell with K_v = 0
  {
    const double L = 0.01;
    Vec3<double> xc[8], vc[8], fa[8], fb[8];
    for (int c = 0; c < 8; c++) {
      xc[c] = {(c & 1) * L + 2e-5 * c, ((c >> 1) & 1) * L, ((c >> 2) & 1) * L - 1e-5 * c};
      vc[c] = {0.01 * c, 0.0, -0.02};
    }
    const CellConstants<double> k0 = {3.0, 2.0, 0.0};
    const auto oa = lsm_cell_forces<double, 3, true>(xc, vc, k0, 0.5, 0.25, L, fa);
    const auto ob = lsm_cell_forces<double, 3, false>(xc, vc, k0, 0.5, 0.25, L, fb);
    close("VOL off energy", ob.energy, oa.energy, 1e-15);
    close("VOL off force", fb[5].y, fa[5].y, 1e-15);
  }

  // compensated summation keeps what plain float summation loses
  {
    Sum<float, false> plain;
    Sum<float, true> comp;
    plain.add(1.0e8f);
    comp.add(1.0e8f);
    for (int n = 0; n < 1000; n++) {
      plain.add(1.0f);
      comp.add(1.0f);
    }
    plain.add(-1.0e8f);
    comp.add(-1.0e8f);
    close("float sum loses the ones", plain.value(), 0.0, 0.0);
    close("kahan sum keeps them", comp.value(), 1000.0, 0.0);
  }

  // SPH kernels: normalised (midpoint rule over the support), (dW/dr)/r by differences
  for (int kernel = 0; kernel < 2; kernel++)
    for (int dim = 2; dim <= 3; dim++) {
      const double h = 0.7;
      const int n = 4000;
      double integral = 0.0, maxerr = 0.0;
      for (int k = 0; k < n; k++) {
        const double r = (k + 0.5) * 2.0 * h / n;
        const double shell = dim == 3 ? 4.0 * M_PI * r * r : 2.0 * M_PI * r;
        integral += sph_kernel(kernel, dim, r, h).w * shell * 2.0 * h / n;
        const double d = 1e-6;
        const double dwdr = (sph_kernel(kernel, dim, r + d, h).w - sph_kernel(kernel, dim, r - d, h).w) / (2 * d);
        if (r > 2e-6 && r < 2 * h - 2e-6)
          maxerr = std::fmax(maxerr, std::fabs(dwdr - sph_kernel(kernel, dim, r, h).fac * r) /
                                         std::fabs(sph_kernel(kernel, dim, 0.5 * h, h).fac * h));
      }
      char name[64];
      std::snprintf(name, sizeof(name), "kernel %d %d-D normalised", kernel, dim);
      close(name, integral, 1.0, 1e-6);
      std::snprintf(name, sizeof(name), "kernel %d %d-D gradient", kernel, dim);
      close(name, maxerr, 0.0, 1e-6);
      close("kernel zero outside support", sph_kernel(kernel, dim, 2.0 * h, h).w, 0.0, 0.0);
    }

  // the interaction matrix of the roles (seed III-D, DualSPHysics' DBC)
  {
    const int want[4][4] = {{0, 0, 0, 0}, {0, 1, 1, 1}, {0, 1, 0, 1}, {0, 1, 1, 0}};    // none fluid boundary solid
    const int diffuse[4][4] = {{1, 1, 1, 0}, {1, 1, 1, 0}, {1, 1, 1, 0}, {0, 0, 0, 0}};  // none with solid
    for (int a = 0; a < 4; a++)
      for (int b = 0; b < 4; b++) {
        char name[64];
        std::snprintf(name, sizeof(name), "sph_interacts %d %d", a, b);
        close(name, sph_interacts(a, b) ? 1.0 : 0.0, want[a][b], 0.0);
        std::snprintf(name, sizeof(name), "sph_diffuses %d %d", a, b);
        close(name, sph_diffuses(a, b) ? 1.0 : 0.0, diffuse[a][b], 0.0);
      }
    // the tables the pair loop picks from (sph_role_pick, a role held as a float) say the same
    for (int w = 0; w < 2; w++) {
      const SPHPairTable<float> t = sph_pair_table<float>(w == 1);
      for (int a = 0; a < 4; a++)
        for (int b = 0; b < 4; b++) {
          char name[64];
          std::snprintf(name, sizeof(name), "sph_role_pick %d %d walls %d", a, b, w);
          const float rb = float(b);
          const bool got[3] = {sph_role_pick(sph_role_row(t.interacts, a), rb) > 0.5f,
                               sph_role_pick(sph_role_row(t.diffuses, a), rb) > 0.5f,
                               sph_role_pick(sph_role_row(t.repels, a), rb) > 0.5f};
          const bool ok = got[0] == sph_interacts(a, b) && got[1] == sph_diffuses(a, b) &&
                          got[2] == sph_repels(a, b, w == 1);
          close(name, ok ? 1.0 : 0.0, 1.0, 0.0);
        }
    }
  }

  // Tait EOS: the gamma = 7 fast path is the general formula
  close("tait p at rho0", tait_pressure(1000.0, 1000.0, 20.0, 7.0), 0.0, 0.0);
  close("tait p gamma 7", tait_pressure(1010.0, 1000.0, 20.0, 7.0), 400.0 * 1000.0 / 7.0 * (std::pow(1.01, 7) - 1), 1e-13);
  close("tait p gamma 1.4", tait_pressure(1.2, 1.0, 340.0, 1.4), 340.0 * 340.0 / 1.4 * (std::pow(1.2, 1.4) - 1), 1e-13);
  close("tait c gamma 7", tait_sound_speed(1010.0, 1000.0, 20.0, 7.0), 20.0 * std::pow(1.01, 3.0), 1e-14);
  close("tait c gamma 1.4", tait_sound_speed(1.2, 1.0, 340.0, 1.4), 340.0 * std::pow(1.2, 0.2), 1e-14);
  // cavitation: at the floor density the Tait pressure is minus the ambient pressure
  close("cavitation p = -Pa", tait_pressure(sph_cavitation_density(1000.0, 130.0, 7.0, 4.0e5), 1000.0, 130.0, 7.0),
        -4.0e5, 1e-12);
  close("cavitation gamma 1.4", tait_pressure(sph_cavitation_density(1.2, 340.0, 1.4, 5.0e4), 1.2, 340.0, 1.4), -5.0e4,
        1e-12);
  close("floor below", sph_density_floor(990.0, 995.0), 995.0, 0.0);
  close("floor above", sph_density_floor(1001.0, 995.0), 1001.0, 0.0);
  close("no floor", sph_density_floor(990.0, 0.0), 990.0, 0.0);

  // fluid pair: equal and opposite forces, continuity symmetric, every variant
  {
    FluidParams<double> prm = {KERNEL_WENDLAND, 3, VISC_LAMINAR, DIFF_MOLTENI, 1, 0.012, 1e-3, 0.1, 0.1,
                               0.01 * 0.012 * 0.012, 1.0 / 0.012, 0.0, 0, 30.0, 0.01 * 0.01};
    const FluidParticle<double> a = {1010.0, tait_pressure(1010.0, 1000.0, 20.0, 7.0) / (1010.0 * 1010.0), 20.0,
                                     0.001, 0.3, -0.1, 0.2};
    const FluidParticle<double> b = {995.0, tait_pressure(995.0, 1000.0, 20.0, 7.0) / (995.0 * 995.0), 20.0,
                                     0.002, -0.2, 0.05, 0.1};
    int variants = 0;
    for (int kernel = 0; kernel < 2; kernel++)
      for (int visc = 0; visc < 3; visc++)
        for (int diff = 0; diff < 2; diff++)
          for (int xsph = 0; xsph < 2; xsph++)
          for (int rep = 0; rep < 2; rep++) {
            prm.kernel = kernel;
            prm.viscosity = visc;
            prm.diffusion = diff;
            prm.xsph = xsph;
            prm.repulsion = rep;
            prm.norm = sph_kernel_norm(kernel, 3, prm.h);
            sph_dispatch<SPH_HOST_TERMS>(prm, [&](auto var) {
              using Var = decltype(var);
              constexpr int K = Var::kernel, V = Var::visc, D = Var::diff, X = Var::xsph, R = Var::repel;
              close("dispatch picks double", std::is_same_v<typename Var::real, double> && !Var::comp, 1.0, 0.0);
              close("dispatch picks the variant", K * 10000 + V * 1000 + D * 100 + X * 10 + R,
                    kernel * 10000 + visc * 1000 + diff * 100 + xsph * 10 + rep, 0.0);
              const auto ab = sph_fluid_pair<double, K, V, D, X, R>(prm, a, b, 0.006, 0.004, -0.003, 0.000061);
              const auto ba = sph_fluid_pair<double, K, V, D, X, R>(prm, b, a, -0.006, -0.004, 0.003, 0.000061);
              // a repelling pair (fluid and wall) gains the repulsion exactly, equal and opposite
              const auto rab = sph_fluid_pair<double, K, V, D, X, R>(prm, a, b, 0.006, 0.004, -0.003, 0.000061,
                                                                      true, true);
              const auto rba = sph_fluid_pair<double, K, V, D, X, R>(prm, b, a, -0.006, -0.004, 0.003, 0.000061,
                                                                      true, true);
              const double crep = R ? sph_repulsion(0.000061, prm.rep_d, prm.rep_r0sq, a.mass, b.mass) : 0.0;
              close("repulsion added", rab.fx - ab.fx, crep * 0.006, 1e-10);
              close("repulsion antisymmetric", rab.fz, -rba.fz, 1e-13);
              close("repulsion off: nothing", R ? 0.0 : rab.fy - ab.fy, 0.0, 0.0);
              // coincident particles (two fluid particles merged in a film): no force, nothing non-finite
              for (int rp = 0; rp < 2; rp++) {
                const auto cc = sph_fluid_pair<double, K, V, D, X, R>(prm, a, b, 0.0, 0.0, 0.0, 0.0, true, rp == 1);
                const double all = cc.fx + cc.fy + cc.fz + cc.drho_a + cc.drho_b + cc.xw_a + cc.xw_b + cc.visc_rate;
                close("coincident: finite", std::isfinite(all) ? 1.0 : 0.0, 1.0, 0.0);
                close("coincident: no force", std::fabs(cc.fx) + std::fabs(cc.fy) + std::fabs(cc.fz), 0.0, 0.0);
              }
              close("pair fx antisymmetric", ab.fx, -ba.fx, 1e-13);
              close("pair fz antisymmetric", ab.fz, -ba.fz, 1e-13);
              close("pair drho symmetric", ab.drho_a, ba.drho_b, 1e-13);
              close("xsph weights", ab.xw_a, ba.xw_b, 1e-13);
              // diffuse = false (a pair with an SPH-LSM particle): continuity alone, m_b v_ab . grad W
              const auto nd = sph_fluid_pair<double, K, V, D, X>(prm, a, b, 0.006, 0.004, -0.003, 0.000061, false);
              const double vr = (a.vx - b.vx) * 0.006 + (a.vy - b.vy) * 0.004 - (a.vz - b.vz) * 0.003;
              const double fac = sph_kernel_q<double, K>(std::sqrt(0.000061) / prm.h, prm.norm, 1.0 / prm.h).fac;
              close("no diffusion: continuity only", nd.drho_a, b.mass * vr * fac, 1e-12);
              close("diffusion changes the rate", D && nd.drho_a == ab.drho_a ? 1.0 : 0.0, 0.0, 0.0);
              variants++;
            });
          }
    close("48 variants", variants, 48.0, 0.0);
  }

  // Monaghan's (1994) repulsion: mu D ((r0/r)^12 - (r0/r)^4)/r^2, zero from r0 on
  close("repulsion at r0/2", sph_repulsion(0.25e-4, 30.0, 1e-4, 0.002, 0.002), 0.002 * 30.0 * (4096.0 - 16.0) / 0.25e-4,
        1e-12);
  close("repulsion, unequal masses", sph_repulsion(0.25e-4, 30.0, 1e-4, 0.001, 0.003),
        2 * 0.003 * 0.001 / 0.004 * 30.0 * 4080.0 / 0.25e-4, 1e-12);
  close("repulsion zero at r0", sph_repulsion(1e-4, 30.0, 1e-4, 0.002, 0.002), 0.0, 0.0);
  close("repulsion zero beyond r0", sph_repulsion(2e-4, 30.0, 1e-4, 0.002, 0.002), 0.0, 0.0);
  close("repulsion bounded below r0/10", sph_repulsion(1e-8, 30.0, 1e-4, 0.002, 0.002),
        sph_repulsion(1e-6, 30.0, 1e-4, 0.002, 0.002), 0.0);
  close("repulsion finite at r = 0", std::isfinite(sph_repulsion(0.0, 30.0, 1e-4, 0.002, 0.002)) ? 1.0 : 0.0, 1.0,
        0.0);
  close("repulsion finite at r = 0, float",
        std::isfinite(sph_repulsion(0.0f, 30.0f, 1e-4f, 0.002f, 0.002f)) ? 1.0 : 0.0, 1.0, 0.0);
  for (int sw = 0; sw < 2; sw++) {
    const bool w = sw == 1;    // interface extrapolate: SPH-LSM particles are walls to the fluid
    close(w ? "repulsion pairs, solid walls" : "repulsion pairs",
          (sph_repels(ROLE_FLUID, ROLE_BOUNDARY, w) && sph_repels(ROLE_BOUNDARY, ROLE_FLUID, w) &&
           !sph_repels(ROLE_FLUID, ROLE_FLUID, w) && sph_repels(ROLE_FLUID, ROLE_SOLID, w) == w &&
           sph_repels(ROLE_SOLID, ROLE_FLUID, w) == w && sph_repels(ROLE_SOLID, ROLE_BOUNDARY, w) == w &&
           sph_repels(ROLE_BOUNDARY, ROLE_SOLID, w) == w && !sph_repels(ROLE_SOLID, ROLE_SOLID, w) &&
           !sph_repels(ROLE_BOUNDARY, ROLE_BOUNDARY, w) && !sph_repels(ROLE_NONE, ROLE_BOUNDARY, w))
              ? 1.0 : 0.0, 1.0, 0.0);
  }

  // symplectic density corrector: exact for drho = 0, second order otherwise
  close("density corrector at rest", sph_density_corrector(1000.0, 0.0, 1000.0, 1e-3), 1000.0, 0.0);
  close("density corrector", sph_density_corrector(1000.0, -50.0, 1000.0, 1e-3),
        1000.0 * (2 - 5e-5) / (2 + 5e-5), 1e-15);

  // the pair loop of both forms (sph_fluid_row) against a plain sum of sph_fluid_pair: 37 neighbours (not a
  // whole number of SIMD lanes), some out of reach, a boundary and an atom without SPH among them
  {
    const int n = 40, jnum = n - 3;
    const double h = 0.012;
    FluidParams<double> prm = {KERNEL_WENDLAND, 3, VISC_ARTIFICIAL, DIFF_MOLTENI, 1, h, 1e-6, 0.1, 0.1,
                               0.01 * h * h, 1.0 / h, sph_kernel_norm(KERNEL_WENDLAND, 3, h), 1, 30.0, 1e-4,
                               PREC_DOUBLE};
    double pk[SPH_NPACK * n];
    float pkf[SPH_NPACK * n];
    unsigned seed = 12345;
    auto rnd = [&seed]() { seed = seed * 1103515245u + 12345u; return double((seed >> 8) & 0xffff) / 65536.0; };
    for (int j = 0; j < n; j++) {
      const double x[3] = {0.05 * rnd(), 0.05 * rnd(), 0.05 * rnd()}, v[3] = {rnd() - 0.5, rnd() - 0.5, rnd() - 0.5};
      const double rho = 1000.0 + 10.0 * rnd();
      const int role = j == 5 ? ROLE_BOUNDARY : j == 7 ? ROLE_NONE : ROLE_FLUID;
      double row[SPH_NPACK];
      sph_pack(row, x, v, rho, role, 1000.0, 20.0, 7.0, role == ROLE_NONE ? 0.0 : 1e-6 * (1.0 + rnd()), 1.0, 0.0);
      for (int k = 0; k < SPH_NPACK; k++) {
        pk[sph_packed_index(n, j, k)] = row[k];
        pkf[sph_packed_index(n, j, k)] = float(row[k]);
      }
    }
    int neigh[jnum];
    for (int jj = 0; jj < jnum; jj++) neigh[jj] = jj + 1;    // atom 0's neighbours: 1 .. 37
    const SPHPackedView<double> P = {pk, long(n)};
    double want[8] = {0, 0, 0, 0, 0, 0, 0, 0};
    int inreach = 0;
    const FluidParticle<double> a = {P(0, PK_RHO), P(0, PK_PRHO2), P(0, PK_CS), P(0, PK_MASS), P(0, PK_V), P(0, PK_V + 1),
                                     P(0, PK_V + 2)};
    for (int jj = 0; jj < jnum; jj++) {
      const int j = neigh[jj];
      const double d[3] = {P(0, 0) - P(j, 0), P(0, 1) - P(j, 1), P(0, 2) - P(j, 2)};
      const double rsq = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
      const int rj = int(P(j, PK_ROLE));
      if (rsq >= 4 * h * h || !sph_interacts(ROLE_FLUID, rj)) continue;
      inreach++;
      const FluidParticle<double> b = {P(j, PK_RHO), P(j, PK_PRHO2), P(j, PK_CS), P(j, PK_MASS), P(j, PK_V),
                                       P(j, PK_V + 1), P(j, PK_V + 2)};
      const auto o = sph_fluid_pair<double, KERNEL_WENDLAND, VISC_ARTIFICIAL, DIFF_MOLTENI, 1, 1>(
          prm, a, b, d[0], d[1], d[2], rsq, sph_diffuses(ROLE_FLUID, rj), sph_repels(ROLE_FLUID, rj, false));
      want[0] += o.fx;
      want[1] += o.fy;
      want[2] += o.fz;
      want[3] += o.drho_a;
      want[4] += o.xw_a * (b.vx - a.vx);
      want[5] += o.xw_a * (b.vy - a.vy);
      want[6] += o.xw_a * (b.vz - a.vz);
      want[7] = o.visc_rate > want[7] ? o.visc_rate : want[7];
    }
    close("row: some neighbours in reach", inreach > 3 && inreach < jnum - 3 ? 1.0 : 0.0, 1.0, 0.0);
    auto nb = [&neigh](int jj) { return neigh[jj]; };
    const SPHPairTable<double> td = sph_pair_table<double>(false);
    const SPHPairTable<float> tf = sph_pair_table<float>(false);
    const FluidParams<float> prmf = fluid_params_as<float>(prm);
    const SPHPackedView<float> Pf = {pkf, int(n)};
    const FluidRowSums rd = sph_fluid_row<SPHVariant<double, false, KERNEL_WENDLAND, VISC_ARTIFICIAL, DIFF_MOLTENI, 1, 1>, 1>(
        prm, td, 0, jnum, nb, P);
    const FluidRowSums rf = sph_fluid_row<SPHVariant<float, false, KERNEL_WENDLAND, VISC_ARTIFICIAL, DIFF_MOLTENI, 1, 1>, 0>(
        prmf, tf, 0, jnum, nb, Pf);
    const FluidRowSums rk = sph_fluid_row<SPHVariant<float, true, KERNEL_WENDLAND, VISC_ARTIFICIAL, DIFF_MOLTENI, 1, 1>, 0>(
        prmf, tf, 0, jnum, nb, Pf);
    const double fscale = std::sqrt(want[0] * want[0] + want[1] * want[1] + want[2] * want[2]);
    const char *names[3] = {"row double", "row float", "row kahan"};
    const FluidRowSums *rows[3] = {&rd, &rf, &rk};
    for (int m = 0; m < 3; m++) {
      const double tol = m == 0 ? 1e-12 : 1e-4;
      char what[64];
      for (int d = 0; d < 3; d++) {
        std::snprintf(what, sizeof(what), "%s f[%d]", names[m], d);
        close(what, rows[m]->f[d] / fscale, want[d] / fscale, tol / (std::fabs(want[d] / fscale) + 1e-300));
        std::snprintf(what, sizeof(what), "%s xsph[%d]", names[m], d);
        close(what, rows[m]->xsph[d], want[4 + d], tol);
      }
      std::snprintf(what, sizeof(what), "%s drho", names[m]);
      close(what, rows[m]->drho, want[3], tol);
      std::snprintf(what, sizeof(what), "%s viscmax", names[m]);
      close(what, rows[m]->viscmax, want[7], tol);
    }

    // a half list (each pair once, j's share scattered: the plain form) gives every atom what the full list
    // (every pair from both ends: the /kk form) gives it: all 40 atoms, all pairs, double with the virial and kahan
    auto half_vs_full = [&](auto var, auto P_, const auto &prm_, const auto &table_, const char *name, double tol) {
      using Var = decltype(var);
      constexpr long stride = n + SPHLSM_LANES(float);    // a row and its COMP padding
      double acc[SPH_NACC * n] = {}, vh[6 * n] = {}, stage[SPH_NSTAGE * stride];
      float stage_f[SPH_NSTAGE * stride];    // a staged row of floats' (AVX)
      const SPHScatter sc = {acc, vh, stage, stride, stage_f};
      int all[n], above[n + SPHLSM_VLEN(float)];
      double err = 0.0, scale[5] = {0, 0, 0, 0, 0}, vfull[6] = {0, 0, 0, 0, 0, 0}, vhalf[6] = {0, 0, 0, 0, 0, 0};
      FluidRowSums full[n];
      for (int i = 0; i < n; i++) {
        int m = 0, k = 0;
        for (int j = 0; j < n; j++)
          if (j != i) all[m++] = j;
        for (int j = i + 1; j < n; j++) above[k++] = j;
        for (int jj = k; jj < sph_row_end<typename Var::real>(k); jj++) above[jj] = i;    // the padding a half row reads
        full[i] = sph_fluid_row<Var, 1>(prm_, table_, i, m, [&all](int jj) { return all[jj]; }, P_);
        const FluidRowSums r = sph_fluid_row<Var, 1>(prm_, table_, i, k, [&above](int jj) { return above[jj]; }, P_, sc);
        sc.add_own<1>(i, r);
        for (int q = 0; q < 6; q++) vfull[q] += 0.5 * full[i].virial[q];
      }
      for (int i = 0; i < n; i++) {
        for (int d = 0; d < 3; d++) {
          scale[0] = std::fmax(scale[0], std::fabs(full[i].f[d]));
          scale[2] = std::fmax(scale[2], std::fabs(full[i].xsph[d]));
        }
        scale[1] = std::fmax(scale[1], std::fabs(full[i].drho));
        scale[3] = std::fmax(scale[3], full[i].viscmax);
        for (int q = 0; q < 6; q++) vhalf[q] += vh[6 * i + q];
      }
      for (int q = 0; q < 6; q++) scale[4] = std::fmax(scale[4], std::fabs(vfull[q]));
      for (int i = 0; i < n; i++) {
        const double *const a = acc + SPH_NACC * i;
        for (int d = 0; d < 3; d++) {
          err = std::fmax(err, std::fabs(a[d] - full[i].f[d]) / scale[0]);
          err = std::fmax(err, std::fabs(a[4 + d] - full[i].xsph[d]) / (Var::xsph ? scale[2] : 1.0));
        }
        err = std::fmax(err, std::fabs(a[3] - full[i].drho) / scale[1]);
        err = std::fmax(err, std::fabs(a[7] - full[i].viscmax) / scale[3]);
      }
      for (int q = 0; q < 6; q++) err = std::fmax(err, std::fabs(vhalf[q] - vfull[q]) / scale[4]);
      checks++;
      if (!(err <= tol)) {
        std::printf("FAIL %s: largest difference %.3g of the largest value, want <= %.3g\n", name, err, tol);
        failures++;
      }
      close("half vs full: something to compare", scale[0] > 0 && scale[1] > 0 && (scale[2] > 0) == (Var::xsph == 1) &&
                                                       scale[3] > 0 && scale[4] > 0 ? 1.0 : 0.0, 1.0, 0.0);
    };
    half_vs_full(SPHVariant<double, false, KERNEL_WENDLAND, VISC_ARTIFICIAL, DIFF_MOLTENI, 1, 1>(), P, prm, td,
                 "half vs full list, double", 1e-12);
    half_vs_full(SPHVariant<double, false, KERNEL_CUBIC, VISC_LAMINAR, DIFF_NONE, 0, 0>(), P, prm, td,
                 "half vs full list, double laminar", 1e-12);
    half_vs_full(SPHVariant<float, true, KERNEL_WENDLAND, VISC_ARTIFICIAL, DIFF_MOLTENI, 1, 1>(), Pf, prmf, tf,
                 "half vs full list, kahan", 1e-5);
    half_vs_full(SPHVariant<float, false, KERNEL_WENDLAND, VISC_ARTIFICIAL, DIFF_MOLTENI, 1, 1>(), Pf, prmf, tf,
                 "half vs full list, float", 1e-5);
    half_vs_full(SPHVariant<float, false, KERNEL_WENDLAND, VISC_LAMINAR, DIFF_NONE, 1, 0>(), Pf, prmf, tf,
                 "half vs full list, float laminar", 1e-5);

    // the GPU's variants (every optional term decided at run time, SPH_DEVICE_TERMS) sum what the compiled
    // variant of the same settings sums, to rounding (the compiler contracts and orders the two loops'
    // arithmetic differently), every setting, every precision (full list, as on a GPU)
    int compared = 0;
    for (int prec = 0; prec < 3; prec++)
      for (int kernel = 0; kernel < 2; kernel++)
        for (int visc = 0; visc < 3; visc++)
          for (int diff = 0; diff < 2; diff++)
            for (int xsph = 0; xsph < 2; xsph++)
              for (int rep = 0; rep < 2; rep++) {
                FluidParams<double> p = prm;
                p.precision = prec;
                p.kernel = kernel;
                p.viscosity = visc;
                p.diffusion = diff;
                p.xsph = xsph;
                p.repulsion = rep;
                p.norm = sph_kernel_norm(kernel, 3, h);
                FluidRowSums r[2];
                int variants = 0;
                const auto row = [&](auto var) {
                  using Var = decltype(var);
                  using T = typename Var::real;
                  const FluidParams<T> pt = fluid_params_as<T>(p);
                  if constexpr (std::is_same_v<T, double>) r[variants++] = sph_fluid_row<Var, 1>(pt, td, 0, jnum, nb, P);
                  else r[variants++] = sph_fluid_row<Var, 1>(pt, tf, 0, jnum, nb, Pf);
                };
                sph_dispatch<SPH_HOST_TERMS>(p, row);
                sph_dispatch<SPH_DEVICE_TERMS>(p, row);
                const double tol = prec == PREC_DOUBLE ? 1e-13 : 1e-5;
                const double fs = std::sqrt(r[0].f[0] * r[0].f[0] + r[0].f[1] * r[0].f[1] + r[0].f[2] * r[0].f[2]);
                const double xs = std::fabs(r[0].xsph[0]) + std::fabs(r[0].xsph[1]) + std::fabs(r[0].xsph[2]) + 1e-300;
                double err = std::fabs(r[0].drho - r[1].drho) / std::fabs(r[0].drho) +
                             std::fabs(r[0].viscmax - r[1].viscmax) / r[0].viscmax;
                for (int d = 0; d < 3; d++)
                  err += std::fabs(r[0].f[d] - r[1].f[d]) / fs + std::fabs(r[0].xsph[d] - r[1].xsph[d]) / xs;
                char what[96];
                std::snprintf(what, sizeof(what), "run-time terms = compiled, prec %d kernel %d visc %d diff %d xsph %d rep %d",
                              prec, kernel, visc, diff, xsph, rep);
                checks++;
                if (!(err <= tol)) {
                  std::printf("FAIL %s: relative difference %.3g, want <= %.3g\n", what, err, tol);
                  failures++;
                }
                compared += variants == 2 && fs > 0.0 && (xsph == 0) == (r[0].xsph[0] == 0.0);
              }
    close("run-time terms: every setting compared", compared, 144, 0.0);
  }

  // float instantiation compiles and agrees to float precision
  close("float k_global", lsm_k_global(1.0f, Vec3<float>{5.0f, 1.0f, 1.0f}).y, 0.6, 1e-6);

  std::printf("%d checks, %d failures\n", checks, failures);
  return failures ? 1 : 0;
}
