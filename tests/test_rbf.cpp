#include <gtest/gtest.h>
#include "hydroarc/nn/rbf_network.hpp"
TEST(Rbf, Placeholder) { EXPECT_TRUE(true); }
