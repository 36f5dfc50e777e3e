// dem.h5's rotation-state columns (dem/flyby/fragments.cpp write_fragment_table): principal
// axes as a proper rotation matrix and the angular momentum, consistent with the
// fragment's spin vector, so the light-curve stage recovers the body-frame state.
#include <gtest/gtest.h>

#include <filesystem>

#include "core/artifact.hpp"
#include "core/rigid_body.hpp"
#include "dem/flyby/fragments.hpp"

using namespace tidalfrag;

TEST(DemRotationColumns, AxesAndAngularMomentumRoundTrip) {
  // A rigidly rotating, tilted 4 x 2 x 1 block of spheres.
  std::vector<SphereSample> spheres;
  const Eigen::Matrix3d tilt =
      Eigen::AngleAxisd(0.6, Eigen::Vector3d(1, -2, 0.5).normalized()).toRotationMatrix();
  const Eigen::Vector3d w(1e-4, -3e-5, 2e-4);
  for (int i = 0; i < 8; ++i)
    for (int j = 0; j < 4; ++j)
      for (int k = 0; k < 2; ++k) {
        SphereSample s;
        s.mass = 1000.0;
        s.radius = 0.5;
        s.position = tilt * Eigen::Vector3d(i - 3.5, j - 1.5, k - 0.5);
        s.velocity = w.cross(s.position);
        s.spin = w;
        spheres.push_back(s);
      }
  dem::Fragment f;
  f.body = analyse_rigid_body(spheres);
  const auto dir = std::filesystem::path(TIDALFRAG_BINARY_DIR) / "test_scratch" / "lightcurve" / "demcols";
  std::filesystem::create_directories(dir);
  {
    Provenance p;
    p.schema_name = "tidalfrag.dem";
    ArtifactWriter out(dir / "dem.h5", p);
    dem::write_fragment_table(out, {f});
    out.commit();
  }
  ArtifactReader r(dir / "dem.h5");
  const Matrix axes = r.read_matrix("fragments/principal_axes");
  const Matrix L = r.read_matrix("fragments/angular_momentum");
  const Matrix I = r.read_matrix("fragments/principal_moments");
  const Matrix spin = r.read_matrix("fragments/spin");
  ASSERT_EQ(axes.cols, 9u);
  EXPECT_EQ(r.units("fragments/angular_momentum"), "kg m^2/s");
  Eigen::Matrix3d R;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) R(a, b) = axes(0, 3 * a + b);
  EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
  EXPECT_LT((R.transpose() * R - Eigen::Matrix3d::Identity()).norm(), 1e-12);
  // Body-frame angular velocity R^T L / I, back in the dem frame, is the spin vector.
  const Eigen::Vector3d Lw(L(0, 0), L(0, 1), L(0, 2));
  const Eigen::Vector3d wb = (R.transpose() * Lw).cwiseQuotient(Eigen::Vector3d(I(0, 0), I(0, 1), I(0, 2)));
  const Eigen::Vector3d ws(spin(0, 0), spin(0, 1), spin(0, 2));
  EXPECT_LT((R * wb - ws).norm(), 1e-10 * ws.norm());
  EXPECT_LT((R * wb - w).norm(), 1e-8 * w.norm());  // a rigid rotation: the spin is w
  // The long axis (smallest moment) lies along the block's long edge.
  EXPECT_NEAR(std::fabs(R.col(0).dot(tilt.col(0))), 1.0, 1e-9);
}
