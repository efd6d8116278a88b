#include <gtest/gtest.h>

#include <quadctl/quadctl.hpp>

TEST(Smoke, HeaderCompiles) { EXPECT_TRUE(quadctl::validate(quadctl::QuadrotorParametersd{}).ok); }
