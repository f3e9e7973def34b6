// glTF 2.0 animation sampling (Appendix C of the specification) and posing a Scene's node
// hierarchy at a time t; see irad/animation.h.
#include "irad/animation.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>

namespace irad {
namespace {

const char* pathName(AnimationPath path) {
    switch (path) {
        case AnimationPath::Translation: return "translation";
        case AnimationPath::Rotation: return "rotation";
        case AnimationPath::Scale: return "scale";
    }
    return "?";
}

std::string describeChannel(const Scene& scene, size_t animation, size_t channel) {
    const std::string& name = scene.animations[animation].name;
    return scene.source + ": animation " + std::to_string(animation) + (name.empty() ? "" : " ('" + name + "')") +
           " channel " + std::to_string(channel);
}

glm::dvec4 load(const AnimationChannel& c, size_t group) {
    const size_t n = c.components();
    glm::dvec4 v(0.0);
    for (size_t k = 0; k < n; ++k) v[int(k)] = double(c.values[group * n + k]);
    return v;
}

// glTF's slerp: the shorter arc, lerp where the keys are (nearly) parallel.
glm::dvec4 slerp(glm::dvec4 a, glm::dvec4 b, double s) {
    double d = glm::dot(a, b);
    if (d < 0) {
        b = -b;
        d = -d;
    }
    if (d > 1.0 - 1e-9) return glm::normalize(a + s * (b - a));
    double angle = std::acos(std::min(d, 1.0));
    double sa = std::sin(angle);
    return (std::sin((1 - s) * angle) / sa) * a + (std::sin(s * angle) / sa) * b;
}

glm::dmat4 trsMatrix(glm::dvec3 t, glm::dvec4 r, glm::dvec3 s) {
    glm::dmat4 m = glm::translate(glm::dmat4(1.0), t);
    m *= glm::mat4_cast(glm::dquat(r.w, r.x, r.y, r.z));
    return glm::scale(m, s);
}

// The camera's frame without scale or shear: -Z (the view direction) kept, +Y made
// orthogonal to it, +X completing a right-handed frame (as the glTF loader places cameras).
bool orthonormalFrame(const glm::dmat4& world, glm::dmat4& frame) {
    glm::dvec3 z(world[2]), y(world[1]);
    if (!(glm::length(z) > 0.0)) return false;
    z = glm::normalize(z);
    y -= glm::dot(y, z) * z;
    if (!(glm::length(y) > 0.0)) return false;
    y = glm::normalize(y);
    frame = glm::dmat4(1.0);
    frame[0] = glm::dvec4(glm::cross(y, z), 0.0);
    frame[1] = glm::dvec4(y, 0.0);
    frame[2] = glm::dvec4(z, 0.0);
    frame[3] = world[3];
    return true;
}

Mat4 toMat4(const glm::dmat4& m) {
    Mat4 out;
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r) out.m[size_t(c * 4 + r)] = float(m[c][r]);
    return out;
}

glm::dmat4 toDmat4(const Mat4& m) {
    glm::dmat4 out;
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r) out[c][r] = double(m.m[size_t(c * 4 + r)]);
    return out;
}

bool finite(float v) { return std::isfinite(v); }

// World transforms in double, parents first (validateAnimation has ruled out cycles).
std::vector<glm::dmat4> worldTransforms(const Scene& scene, double t) {
    const size_t n = scene.nodes.size();
    struct Local {
        glm::dvec3 t;
        glm::dvec4 r;
        glm::dvec3 s;
    };
    std::vector<Local> local(n);
    for (size_t i = 0; i < n; ++i) {
        const SceneNode& node = scene.nodes[i];
        local[i] = {glm::dvec3(node.translation.x, node.translation.y, node.translation.z),
                    glm::dvec4(node.rotation.x, node.rotation.y, node.rotation.z, node.rotation.w),
                    glm::dvec3(node.scale.x, node.scale.y, node.scale.z)};
    }
    // Later animations and channels override earlier ones on the same node and path.
    for (const Animation& animation : scene.animations)
        for (const AnimationChannel& channel : animation.channels) {
            std::array<float, 4> v = sampleChannel(channel, t);
            Local& l = local[size_t(channel.node)];
            switch (channel.path) {
                case AnimationPath::Translation: l.t = glm::dvec3(v[0], v[1], v[2]); break;
                case AnimationPath::Rotation: l.r = glm::dvec4(v[0], v[1], v[2], v[3]); break;
                case AnimationPath::Scale: l.s = glm::dvec3(v[0], v[1], v[2]); break;
            }
        }
    std::vector<glm::dmat4> world(n);
    std::vector<uint8_t> done(n, 0);
    std::vector<size_t> chain;
    for (size_t i = 0; i < n; ++i) {
        // Climb to the first node whose world transform is known, then come back down.
        for (size_t k = i; !done[k];) {
            chain.push_back(k);
            int parent = scene.nodes[k].parent;
            if (parent < 0) break;
            k = size_t(parent);
        }
        while (!chain.empty()) {
            size_t k = chain.back();
            chain.pop_back();
            const SceneNode& node = scene.nodes[k];
            glm::dvec4 r = local[k].r;
            double length = glm::length(r);
            glm::dmat4 m = node.hasMatrix ? toDmat4(node.matrix)
                                          : trsMatrix(local[k].t, length > 0 ? r / length : glm::dvec4(0, 0, 0, 1),
                                                      local[k].s);
            world[k] = node.parent < 0 ? m : world[size_t(node.parent)] * m;
            done[k] = 1;
        }
    }
    return world;
}

}  // namespace

const char* interpolationName(Interpolation interpolation) {
    switch (interpolation) {
        case Interpolation::Step: return "STEP";
        case Interpolation::Linear: return "LINEAR";
        case Interpolation::CubicSpline: return "CUBICSPLINE";
    }
    return "?";
}

std::array<float, 4> sampleChannel(const AnimationChannel& c, double t) {
    std::array<float, 4> out{0, 0, 0, 0};
    const size_t keys = c.times.size();
    const size_t n = c.components();
    const bool cubic = c.interpolation == Interpolation::CubicSpline;
    // Key k's value is group k (or 3k + 1 for a cubic spline, between its tangents).
    auto valueGroup = [&](size_t k) { return cubic ? 3 * k + 1 : k; };
    if (keys == 0 || c.values.size() < (cubic ? 3 : 1) * keys * n) {
        // No usable keys (validateAnimation refuses these): the identity of the path.
        if (c.path == AnimationPath::Scale) out = {1, 1, 1, 0};
        if (c.path == AnimationPath::Rotation) out = {0, 0, 0, 1};
        return out;
    }
    glm::dvec4 v;
    if (!(t > double(c.times.front()))) {
        v = load(c, valueGroup(0));
    } else if (t >= double(c.times.back())) {
        v = load(c, valueGroup(keys - 1));
    } else {
        // The interval [t_k, t_k+1) holding t.
        size_t k = size_t(std::upper_bound(c.times.begin(), c.times.end(), t,
                                           [](double a, float b) { return a < double(b); }) -
                          c.times.begin()) -
                   1;
        const double t0 = c.times[k], t1 = c.times[k + 1], td = t1 - t0;
        const double s = (t - t0) / td;
        switch (c.interpolation) {
            case Interpolation::Step: v = load(c, k); break;
            case Interpolation::Linear: {
                glm::dvec4 a = load(c, k), b = load(c, k + 1);
                v = c.path == AnimationPath::Rotation ? slerp(glm::normalize(a), glm::normalize(b), s) : a + s * (b - a);
                break;
            }
            case Interpolation::CubicSpline: {
                // p(s) = (2s^3 - 3s^2 + 1) v_k + td (s^3 - 2s^2 + s) b_k + (-2s^3 + 3s^2) v_k+1
                //        + td (s^3 - s^2) a_k+1, with b_k the out-tangent of key k and a_k+1 the
                //        in-tangent of key k + 1.
                const double s2 = s * s, s3 = s2 * s;
                glm::dvec4 vk = load(c, 3 * k + 1), bk = load(c, 3 * k + 2);
                glm::dvec4 vk1 = load(c, 3 * (k + 1) + 1), ak1 = load(c, 3 * (k + 1));
                v = (2 * s3 - 3 * s2 + 1) * vk + td * (s3 - 2 * s2 + s) * bk + (-2 * s3 + 3 * s2) * vk1 +
                    td * (s3 - s2) * ak1;
                break;
            }
        }
    }
    if (c.path == AnimationPath::Rotation) {
        double length = glm::length(v);
        v = length > 0 ? v / length : glm::dvec4(0, 0, 0, 1);
    }
    for (size_t k = 0; k < n; ++k) out[k] = float(v[int(k)]);
    return out;
}

bool isAnimated(const Scene& scene) {
    for (const Animation& a : scene.animations)
        if (!a.channels.empty()) return true;
    return false;
}

double animationDuration(const Scene& scene) {
    double duration = 0;
    for (const Animation& a : scene.animations)
        for (const AnimationChannel& c : a.channels)
            if (!c.times.empty()) duration = std::max(duration, double(c.times.back()));
    return duration;
}

Status validateAnimation(const Scene& scene) {
    const size_t n = scene.nodes.size();
    auto nodeName = [&](size_t i) {
        return "node " + std::to_string(i) + (scene.nodes[i].name.empty() ? "" : " ('" + scene.nodes[i].name + "')");
    };
    for (size_t i = 0; i < n; ++i) {
        const SceneNode& node = scene.nodes[i];
        if (node.parent < -1 || node.parent >= int(n))
            return Status::failure(ErrorCode::InvalidScene, scene.source + ": " + nodeName(i) + " has parent " + std::to_string(node.parent) +
                                   ", out of range (nodes: " + std::to_string(n) + ")");
        auto check = [&](const std::vector<int>& items, size_t count, const char* what) -> Status {
            for (int item : items)
                if (item < 0 || size_t(item) >= count)
                    return Status::failure(ErrorCode::InvalidScene, scene.source + ": " + nodeName(i) + " places " + what + " " +
                                           std::to_string(item) + ", out of range (" + what + "s: " +
                                           std::to_string(count) + ")");
            return {};
        };
        if (Status s = check(node.instances, scene.instances.size(), "instance"); !s) return s;
        if (Status s = check(node.lights, scene.lights.size(), "light"); !s) return s;
        if (Status s = check(node.cameras, scene.cameras.size(), "camera"); !s) return s;
        for (float v : {node.translation.x, node.translation.y, node.translation.z, node.rotation.x, node.rotation.y,
                        node.rotation.z, node.rotation.w, node.scale.x, node.scale.y, node.scale.z})
            if (!finite(v)) return Status::failure(ErrorCode::InvalidScene, scene.source + ": " + nodeName(i) + " has a non-finite rest pose");
    }
    // Cycles: from every node, a climb of more than n steps has met some node twice.
    for (size_t i = 0; i < n; ++i) {
        size_t steps = 0;
        for (int k = scene.nodes[i].parent; k >= 0; k = scene.nodes[size_t(k)].parent)
            if (++steps > n) return Status::failure(ErrorCode::InvalidScene, scene.source + ": the node hierarchy has a cycle through " + nodeName(i));
    }
    for (size_t a = 0; a < scene.animations.size(); ++a)
        for (size_t ci = 0; ci < scene.animations[a].channels.size(); ++ci) {
            const AnimationChannel& c = scene.animations[a].channels[ci];
            const std::string who = describeChannel(scene, a, ci);
            if (c.node < 0 || size_t(c.node) >= n)
                return Status::failure(ErrorCode::InvalidScene, who + " targets node " + std::to_string(c.node) + ", out of range (nodes: " +
                                       std::to_string(n) + ")");
            if (scene.nodes[size_t(c.node)].hasMatrix)
                return Status::failure(ErrorCode::InvalidScene, who + " targets " + nodeName(size_t(c.node)) +
                                       ", which has a matrix (glTF: animated nodes must use TRS)");
            if (c.times.empty()) return Status::failure(ErrorCode::InvalidScene, who + " has no keys");
            for (size_t k = 0; k < c.times.size(); ++k) {
                if (!finite(c.times[k]))
                    return Status::failure(ErrorCode::InvalidScene, who + " has a non-finite key time at key " + std::to_string(k));
                if (k > 0 && !(c.times[k] > c.times[k - 1]))
                    return Status::failure(ErrorCode::InvalidScene, who + " has key times that do not increase strictly (key " +
                                           std::to_string(k) + ": " + std::to_string(c.times[k]) + " after " +
                                           std::to_string(c.times[k - 1]) + ")");
            }
            const size_t groups = (c.interpolation == Interpolation::CubicSpline ? 3 : 1) * c.times.size();
            if (c.values.size() != groups * c.components())
                return Status::failure(ErrorCode::InvalidScene, who + " (" + pathName(c.path) + ", " + interpolationName(c.interpolation) +
                                       ") has " + std::to_string(c.values.size()) + " values for " +
                                       std::to_string(c.times.size()) + " keys; expected " +
                                       std::to_string(groups * c.components()));
            for (float v : c.values)
                if (!finite(v)) return Status::failure(ErrorCode::InvalidScene, who + " has a non-finite value");
            if (c.path == AnimationPath::Rotation)
                for (size_t k = 0; k < c.times.size(); ++k) {
                    size_t g = c.interpolation == Interpolation::CubicSpline ? 3 * k + 1 : k;
                    double len2 = 0;
                    for (size_t j = 0; j < 4; ++j) len2 += double(c.values[4 * g + j]) * c.values[4 * g + j];
                    if (!(len2 > 0)) return Status::failure(ErrorCode::InvalidScene, who + " has a zero rotation quaternion at key " + std::to_string(k));
                }
        }
    return {};
}

std::vector<Mat4> nodeWorldTransforms(const Scene& scene, double t) {
    std::vector<Mat4> out;
    for (const glm::dmat4& m : worldTransforms(scene, t)) out.push_back(toMat4(m));
    return out;
}

Status poseScene(Scene& scene, double t) {
    if (scene.nodes.empty()) return {};
    if (Status s = validateAnimation(scene); !s) return s;
    std::vector<glm::dmat4> world = worldTransforms(scene, t);
    for (size_t i = 0; i < scene.nodes.size(); ++i) {
        const SceneNode& node = scene.nodes[i];
        const glm::dmat4& m = world[i];
        for (int inst : node.instances) scene.instances[size_t(inst)].transform = toMat4(m);
        for (int li : node.lights) {
            Light& light = scene.lights[size_t(li)];
            glm::dvec3 p(m * glm::dvec4(0, 0, 0, 1));
            glm::dvec3 d = glm::dmat3(m) * glm::dvec3(0, 0, -1);
            light.position = {float(p.x), float(p.y), float(p.z)};
            if (glm::length(d) > 0) {
                d = glm::normalize(d);
                light.direction = {float(d.x), float(d.y), float(d.z)};
            } else if (light.type != LightType::Point) {
                return Status::failure(ErrorCode::InvalidScene, scene.source + ": at t = " + std::to_string(t) + " node " + std::to_string(i) +
                                       " collapses the direction of light " + std::to_string(li));
            }
        }
        for (int ci : node.cameras) {
            glm::dmat4 frame;
            if (!orthonormalFrame(m, frame))
                return Status::failure(ErrorCode::InvalidScene, scene.source + ": at t = " + std::to_string(t) + " node " + std::to_string(i) +
                                       " gives camera " + std::to_string(ci) + " a degenerate transform");
            scene.cameras[size_t(ci)].cameraToWorld = toMat4(frame);
        }
    }
    return {};
}

}  // namespace irad
