// The device encoding of intensity tables (docs/lid-encoding.md): the host mirror of the
// kernel's lookup must reproduce the model's bilinear I(C, gamma) to float precision on any
// grid, including irregular ones and the 0.01 degree cells of type A/B conversions.
#include <gtest/gtest.h>

#include <luxgrid/error.hpp>
#include <luxgrid/photometry.hpp>

#include <cmath>
#include <random>

#include "host/direct/lid_atlas.hpp"

namespace luxgrid {
namespace {

Photometry smooth_table(std::vector<double> c, std::vector<double> g) {
  std::vector<double> cd;
  for (double ci : c)
    for (double gi : g) cd.push_back(400.0 + 300.0 * std::cos(gi * 0.0349) + 50.0 * std::sin(ci * 0.0523) + 0.7 * gi);
  return photometry_from_table(std::move(c), std::move(g), std::move(cd), "smooth");
}

void expect_lookup_matches_model(const Photometry& p, const detail::LidAtlas& atlas, int lid) {
  std::mt19937 rng(99);
  std::uniform_real_distribution<double> uc(0.0, 360.0), ug(0.0, 180.0);
  const double tol = 2e-6 * p.max_cd();
  std::vector<std::pair<double, double>> probes;
  for (int i = 0; i < 20000; ++i) probes.emplace_back(uc(rng), ug(rng));
  // Grid nodes and points a hair either side of them, where an off-by-one interval would show.
  for (double c : p.c_deg)
    for (double g : p.gamma_deg) {
      probes.emplace_back(std::min(c, 359.9999), g);
      probes.emplace_back(std::min(c + 1e-4, 359.9999), std::min(g + 1e-4, 180.0));
      probes.emplace_back(std::max(c - 1e-4, 0.0), std::max(g - 1e-4, 0.0));
    }
  for (const auto& [c, g] : probes) {
    const double model = p.intensity_cd(c, g);
    const double device = detail::atlas_intensity(atlas, lid, static_cast<float>(c), static_cast<float>(g));
    // The float angle itself is off by up to 2e-5 degrees; allow the slope times that.
    const double slope_tol = 2e-5 * 400.0;
    ASSERT_NEAR(device, model, tol + slope_tol) << "C " << c << " gamma " << g;
  }
}

TEST(LidAtlas, UniformAndIrregularGridsReproduceTheModel) {
  std::vector<double> uniform_c, uniform_g;
  for (int i = 0; i <= 72; ++i) uniform_c.push_back(5.0 * i);
  for (int i = 0; i <= 72; ++i) uniform_g.push_back(2.5 * i);
  const Photometry uniform = smooth_table(uniform_c, uniform_g);
  const Photometry irregular = smooth_table({0, 7.5, 10, 22.5, 45, 47, 90, 180, 181.5, 270, 359, 360},
                                            {0, 0.5, 1, 2.5, 5, 10, 12, 30, 60, 89.99, 90, 90.01, 120, 179, 180});
  const detail::LidAtlas atlas = detail::build_lid_atlas({&uniform, &irregular}, 4096, 4096);
  ASSERT_EQ(atlas.lids.size(), 2u);
  EXPECT_GT(atlas.lids[0].c_inv_step, 0.0f);  // uniform axes take the direct path
  EXPECT_GT(atlas.lids[0].g_inv_step, 0.0f);
  EXPECT_EQ(atlas.lids[1].c_inv_step, 0.0f);  // irregular ones the LUT
  EXPECT_EQ(atlas.lids[1].g_inv_step, 0.0f);
  expect_lookup_matches_model(uniform, atlas, 0);
  expect_lookup_matches_model(irregular, atlas, 1);
}

TEST(LidAtlas, MeasuredGammaRangeCutsLikeTheModel) {
  // Tables that stop at 90, start at 90, or lie inside the sphere: the device is dark outside
  // the measured range exactly where the model is, with no ramp towards the row of 0.
  std::vector<double> c;
  for (int i = 0; i <= 24; ++i) c.push_back(15.0 * i);
  const Photometry down = smooth_table(c, {0, 5, 10, 20, 30, 45, 60, 75, 85, 90});
  const Photometry up = smooth_table(c, {90, 100, 120, 150, 180});
  const Photometry band = smooth_table({0}, {30, 40, 60, 90, 100, 120});
  const Photometry coarse = smooth_table({0}, {0, 90});  // rows 0, 90, 180: a uniform axis
  const detail::LidAtlas atlas = detail::build_lid_atlas({&down, &up, &band, &coarse}, 4096, 4096);
  EXPECT_EQ(atlas.lids[0].g_inv_step, 0.0f);
  EXPECT_GT(atlas.lids[3].g_inv_step, 0.0f);
  const Photometry* tables[] = {&down, &up, &band, &coarse};
  for (int k = 0; k < 4; ++k) {
    SCOPED_TRACE(k);
    const Photometry& p = *tables[k];
    expect_lookup_matches_model(p, atlas, k);
    for (double c_probe : {0.0, 37.0, 200.0}) {
      for (double edge : p.measured_gamma_deg) {
        if (edge == 0.0 || edge == 180.0) continue;
        const auto f = [&](double g) { return detail::atlas_intensity(atlas, k, static_cast<float>(c_probe), static_cast<float>(g)); };
        // At the measured end the value is the end row's, a hair outside it is 0 on both.
        EXPECT_GT(p.intensity_cd(c_probe, edge), 100.0);
        EXPECT_NEAR(f(edge), p.intensity_cd(c_probe, edge), 2e-6 * p.max_cd());
        const double outside = edge == p.measured_gamma_deg[1] ? edge + 1e-4 : edge - 1e-4;
        EXPECT_EQ(p.intensity_cd(c_probe, outside), 0.0);
        EXPECT_EQ(f(outside), 0.0f);
        const double further = edge == p.measured_gamma_deg[1] ? std::min(edge + 5.0, 180.0) : std::max(edge - 5.0, 0.0);
        EXPECT_EQ(p.intensity_cd(c_probe, further), 0.0);
        EXPECT_EQ(f(further), 0.0f);
      }
    }
  }
  // A table that covers the sphere is never cut, not even where float gamma rounds past 180.
  std::vector<double> g_full;
  for (int i = 0; i <= 36; ++i) g_full.push_back(5.0 * i);
  const Photometry full = smooth_table(c, g_full);
  const detail::LidAtlas full_atlas = detail::build_lid_atlas({&full}, 4096, 4096);
  EXPECT_NEAR(detail::atlas_intensity(full_atlas, 0, 10.0f, std::nextafter(180.0f, 200.0f)), full.intensity_cd(10, 180),
              2e-6 * full.max_cd());
  EXPECT_NEAR(detail::atlas_intensity(full_atlas, 0, 10.0f, -1e-6f), full.intensity_cd(10, 0), 2e-6 * full.max_cd());
}

TEST(LidAtlas, ShelvesPackWithinTheImageLimits) {
  std::vector<double> c, g;
  for (int i = 0; i <= 360; ++i) c.push_back(i);
  for (int i = 0; i <= 180; ++i) g.push_back(i);
  const Photometry big = smooth_table(c, g);  // 361 x 181
  const detail::LidAtlas atlas = detail::build_lid_atlas({&big, &big, &big}, 800, 800);
  EXPECT_LE(atlas.width, 800);
  EXPECT_LE(atlas.height, 800);
  EXPECT_EQ(atlas.lids[2].atlas_x, 0);  // third block starts a new shelf
  EXPECT_EQ(atlas.lids[2].atlas_y, 181);
  for (int k = 0; k < 3; ++k) expect_lookup_matches_model(big, atlas, k);
  EXPECT_THROW(detail::build_lid_atlas({&big, &big, &big, &big, &big}, 800, 400), detail::AtlasTooLarge);  // a device limit: RuntimeError, exit 1
}

TEST(LidAtlas, StepsBelowTheLutResolutionAreRefused) {
  const Photometry fine = smooth_table({0, 360}, {0, 90, 90.0001, 180});
  EXPECT_THROW(detail::build_lid_atlas({&fine}, 4096, 4096), InputError);
}

}  // namespace
}  // namespace luxgrid
