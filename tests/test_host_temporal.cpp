// The host API's temporal adapter as a host links it (the ocio_tonemap library alone).
#include <ocio_tonemap/ocio_tonemap.h>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace {
constexpr double kTol = 1e-12;  // a few roundings of the formula
}

TEST(HostTemporal, UpdateGivesTheStopsToSet)
{
    // Defaults: up 1 s, down 1/3 s, cut above 1.5 stops
    otm::ExposureAdapter a;
    EXPECT_EQ(a.update(2.0, 1.0 / 24), 2.0);  // the first frame: its own
    EXPECT_TRUE(a.last_was_cut());
    EXPECT_NEAR(a.update(3.0, 1.0 / 24), 2.0 + (1 - std::exp(-1.0 / 24)), kTol);
    const double s = 2.0 + (1 - std::exp(-1.0 / 24));
    EXPECT_NEAR(a.update(2.0, 0.5), s + (2.0 - s) * (1 - std::exp(-1.5)), kTol);  // falls: 1/3 s
    EXPECT_FALSE(a.last_was_cut());
    EXPECT_EQ(a.update(-3.0, 1.0 / 24), -3.0);  // 5 stops below the last frame's: a cut
    EXPECT_TRUE(a.last_was_cut());
    EXPECT_EQ(a.update(std::numeric_limits<double>::quiet_NaN(), 1.0 / 24), -3.0);  // holds
    EXPECT_EQ(a.update(0.5, 1.0 / 24, true), 0.5);  // an explicit cut
    otm::TemporalOptions bad;
    bad.adapt_down = -1;
    try {
        otm::ExposureAdapter b(bad);
        FAIL();
    } catch (const std::runtime_error& e) {
        // the API's name of the setting, not the CLI's flag
        EXPECT_EQ(std::string(e.what()), "adapt_down: -1 is out of range; expected 0 <= seconds <= 3600");
    }
}
