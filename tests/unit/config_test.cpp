#include <gtest/gtest.h>
#include "swarm/config.hpp"
TEST(Config, DefaultsValidate) { swarm::MissionConfig c; EXPECT_NO_THROW(c.validate()); }
