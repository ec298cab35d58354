#include "test_support.h"

#include <qmp/generators.h>

using namespace qmp_test;

TEST(MotorcycleGraph, SubdividedCubeHasSixPatches) {
  Mesh m;
  qmp::make_polycube(m, {{0, 0, 0}}, 4);
  const qmp::Partition_statistics s = run_mcg(m);
  EXPECT_EQ(s.patches, 6u);
  EXPECT_EQ(s.t_junctions, 0u);
  EXPECT_EQ(s.extraordinary_vertices, 8u);
}
