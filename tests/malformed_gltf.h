// A malformed file of the glTF corpus (tests/gltf/malformed/) and the one check each must pass:
// loading or validating it fails with one line that starts with the file's path and contains
// the phrase. Shared by test_gltf.cpp (the main corpus) and test_gltf_extremes.cpp.
#pragma once

#include <gtest/gtest.h>

#include <cctype>
#include <ostream>
#include <string>

#include "irad/scene.h"
#include "test_support.h"

namespace irad::test {

enum class FailsIn { Load, Validate };

struct MalformedCase {
    const char* file;
    FailsIn stage;
    const char* phrase;  // the message must contain it
};

inline std::ostream& operator<<(std::ostream& out, const MalformedCase& c) { return out << c.file; }

inline void expectMalformed(const MalformedCase& c) {
    const std::string path = dataPath(std::string("gltf/malformed/") + c.file);
    auto scene = loadGltf(path);
    std::string message;
    if (c.stage == FailsIn::Load) {
        ASSERT_FALSE(scene.ok()) << "loaded without complaint";
        message = scene.message();
    } else {
        ASSERT_TRUE(scene.ok()) << "expected the loader to accept it, got: " << scene.message();
        Status valid = validateScene(*scene);
        ASSERT_FALSE(valid.ok()) << "validated without complaint";
        message = valid.message();
    }
    EXPECT_EQ(message.rfind(path + ": ", 0), 0u) << message;
    EXPECT_NE(message.find(c.phrase), std::string::npos) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << "not one line: " << message;
}

// The file name as a test name: every non-alphanumeric character becomes '_'.
inline std::string malformedTestName(const ::testing::TestParamInfo<MalformedCase>& info) {
    std::string name = info.param.file;
    for (char& ch : name)
        if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
    return name;
}

}  // namespace irad::test
