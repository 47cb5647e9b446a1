#include <gtest/gtest.h>

#include "mesh/facet_repair.h"

namespace shellforge {
namespace {
TEST(FacetRepair, Placeholder) { EXPECT_TRUE(true); }
}  // namespace
}  // namespace shellforge
