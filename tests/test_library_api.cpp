// The library API as a host engine meets it: reading a failed Result stops with its message
// instead of handing out garbage, a scene built in code with default materials is lit (glTF's
// metallic default is the loader's business), errors name the setting that is wrong rather
// than a command-line flag, and a long reference reports its progress within rows.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "irad/dynamic.h"
#include "irad/reference.h"
#include "irad/renderer.h"
#include "irad/result.h"
#include "irad/scene.h"
#include "render_helpers.h"

namespace irad {
namespace {

Result<int> failedResult() { return Status::failure("boom: the reason"); }

TEST(ResultAccess, TheValueOfASuccessIsThere) {
    Result<std::string> r(std::string("image"));
    ASSERT_TRUE(r.ok());
    EXPECT_EQ(r.value(), "image");
    EXPECT_EQ(*r, "image");
    EXPECT_EQ(r->size(), 5u);
}

TEST(ResultAccessDeathTest, ReadingAFailedResultStopsWithItsMessage) {
    GTEST_FLAG_SET(death_test_style, "threadsafe");
    EXPECT_DEATH(
        {
            Result<int> r = failedResult();
            std::printf("%d\n", r.value());
        },
        "failed irad::Result was read; the failure was: boom: the reason");
    EXPECT_DEATH(
        {
            const Result<int> r = failedResult();
            std::printf("%d\n", *r);
        },
        "the failure was: boom");
    EXPECT_DEATH(
        {
            Result<std::string> r = Status::failure("no string");
            std::printf("%zu\n", r->size());
        },
        "the failure was: no string");
}

}  // namespace
}  // namespace irad
